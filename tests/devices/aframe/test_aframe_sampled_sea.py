"""The A-frame's OCP in an irregular sea with the pulley's motion sampled per interval
(motion/sampled_pulley.py) against the same OCP with the sea's sines carried symbolically."""
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.devices.aframe.problem import build
from offshore_ocp.io.config import parse_config


def sea_problem(horizon_s):
    data = problem_data("aframe_heave.yaml", horizon_s=horizon_s)
    data["vessel"] = {"sea_state": {"hs": 2.5, "tp": 9.0, "seed": 1}}
    return parse_config(data)


def test_the_idle_drum_sees_the_same_sea():
    """The drum idle over 20 s: the load depth and the objective of the sampled model
    equal the symbolic one's to the Hermite curve's error (relative 1e-6)."""
    cfg = sea_problem(20.0)
    symbolic, sampled = (build(cfg, "ipopt", sampled=s).simulate() for s in (False, True))
    scale = np.abs(symbolic.y["pulley_z"] - symbolic.y["pulley_z"].mean()).max()
    assert np.abs(sampled.y["pulley_z"] - symbolic.y["pulley_z"]).max() < 1e-6 * scale
    assert sampled.objective == pytest.approx(symbolic.objective, rel=1e-6)


@pytest.mark.slow
def test_the_optimal_drive_reaches_the_symbolic_objective():
    """IPOPT on 10 s in the sea: the same objective to 1e-6 relative, both converged."""
    cfg = sea_problem(10.0)
    symbolic, sampled = (build(cfg, "ipopt", sampled=s).solve("ipopt") for s in (False, True))
    assert symbolic.success and sampled.success
    assert sampled.objective == pytest.approx(symbolic.objective, rel=1e-6)
