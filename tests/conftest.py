import os
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"

# one thread per map: the tests run on small CI machines, and timings are not asserted here
os.environ.setdefault("OMP_NUM_THREADS", "1")


def problem_data(name, **changes):
    """A shipped problem file as a dict, with dotted keys changed ("pipeline.segments": 4)."""
    data = yaml.safe_load((PROBLEMS / name).read_text())
    for key, value in changes.items():
        node = data
        *path, last = key.split(".")
        for p in path:
            node = node.setdefault(p, {})
        node[last] = value
    return data


def run_cli(argv, capsys):
    """(exit code, stdout, stderr) of ``ocp argv``."""
    from offshore_ocp.cli import main
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def write_problem(tmp_path):
    """Write a (modified) problem dict to a YAML file and return its path."""
    def write(data, name="problem.yaml"):
        path = tmp_path / name
        path.write_text(yaml.safe_dump(data))
        return path
    return write
