import os
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"

# one thread per map: the tests run on small CI machines, and timings are not asserted here
os.environ.setdefault("OMP_NUM_THREADS", "1")


def problem_data(name):
    return yaml.safe_load((PROBLEMS / name).read_text())


@pytest.fixture
def write_problem(tmp_path):
    """Write a (modified) problem dict to a YAML file and return its path."""
    def write(data, name="problem.yaml"):
        path = tmp_path / name
        path.write_text(yaml.safe_dump(data))
        return path
    return write
