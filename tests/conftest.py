import os
import shutil
import tempfile
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"

# one thread per map: the tests run on small CI machines, and timings are not asserted here
os.environ.setdefault("OMP_NUM_THREADS", "1")


def pytest_configure(config):
    """Each test process (each xdist worker) compiles into and caches hulls in a folder of its
    own ($OFFSHORE_OCP_CACHE, inherited by the subprocesses its tests start), never the user's
    cache or another worker's: a test's result cannot depend on what another process left. The
    tests of one process share it, as they share the process's in-memory caches; a test that
    needs an empty cache sets its own."""
    folder = tempfile.mkdtemp(prefix="offshore_ocp_test_cache_")
    config.add_cleanup(lambda: shutil.rmtree(folder, ignore_errors=True))
    os.environ["OFFSHORE_OCP_CACHE"] = folder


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
