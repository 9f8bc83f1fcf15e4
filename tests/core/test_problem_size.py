"""A problem too large for the machine is refused when it is validated, naming the keys and
the estimate; the estimate itself is checked against a measured solve."""
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import problem_data

from offshore_ocp.devices import build_problem
from offshore_ocp.io.config import ConfigError, parse_config
from offshore_ocp.ocp import size


def test_an_ocp_larger_than_the_machine_is_refused_with_the_estimate(monkeypatch):
    cfg = parse_config(problem_data("aframe_heave.yaml", horizon_s=2000.0, interval_s=0.02))
    monkeypatch.setattr(size, "machine_memory_bytes", lambda: 4e9)
    with pytest.raises(ValueError, match=r"^horizon_s / interval_s x steps_per_interval: 100000 intervals x 2 "
                                         r"RK4 steps of 8 states need about 5\.0 GB, this machine has 4\.0 GB"):
        build_problem(cfg)
    monkeypatch.setattr(size, "machine_memory_bytes", lambda: 64e9)
    assert build_problem(cfg).intervals == 100_000


# The peak is the process's own memory's high-water mark (VmHWM): getrusage's ru_maxrss keeps
# the parent's across fork and exec, which in a test run is the whole pytest process's.
MEASURE = """
import resource, sys
from conftest import problem_data
from offshore_ocp.devices import build_problem
from offshore_ocp.io.config import parse_config
from offshore_ocp.ocp import size


def peak_bytes():
    try:
        with open("/proc/self/status") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak if sys.platform == "darwin" else peak * 1024


ocp = build_problem(parse_config(problem_data("aframe_heave.yaml", horizon_s=float(sys.argv[1]))))
ocp.solve("ipopt")
print(peak_bytes(), size.ocp_memory_bytes(ocp.intervals, ocp.steps, ocp.model.nx, ocp.model.nu))
"""


def _peak_and_estimate(horizon_s, tmp_path):
    tests = Path(__file__).resolve().parents[1]
    out = subprocess.run([sys.executable, "-c", MEASURE, str(horizon_s)], capture_output=True, text=True,
                         check=True, env={**os.environ, "PYTHONPATH": str(tests)}, cwd=tmp_path).stdout
    return [float(v) for v in out.split()[-2:]]


@pytest.mark.slow
def test_the_estimate_grows_as_a_measured_solve(tmp_path):
    """The peak memory of A-frame solves of 600 and 3000 intervals, each in a fresh process:
    what the larger adds over the smaller against what the estimate adds, the same within a
    factor of two either way (another malloc or linear solver ordering moves it, not the law
    intervals x steps x (nx + nu)^2)."""
    small, large = _peak_and_estimate(60.0, tmp_path), _peak_and_estimate(300.0, tmp_path)
    assert 0.5 < (large[0] - small[0]) / (large[1] - small[1]) < 2.0


def test_a_closed_loop_too_long_is_refused():
    data = problem_data("aframe_mpc.yaml")
    data["closed_loop"].update(duration_s=36000.0, period_s=0.01)
    with pytest.raises(ConfigError, match=r"closed_loop\.duration_s: .* = 36,120,000 plant steps, more than "
                                          r"10,000,000"):
        parse_config(data)
