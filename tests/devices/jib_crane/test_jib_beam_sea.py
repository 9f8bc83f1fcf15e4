"""The jib crane's MPC holds the load in beam seas (waves from 90 deg, Hs 2.5 m, Tp 9 s),
where the roll swings the jib tip radially by about a metre: the real-time iteration,
compiled as a law of the loop engine, against the feedforward + PID on the same MRU record.

With a horizon shorter than the load's slow swing (the rope's pendulum, overdamped by the
drag: a time constant of about 4 s) the MPC pushed the element's radial tilt theta from
rate limit to rate limit (+-29 deg) and lost the load radially (ratio to idle 0.97 over
this 30 s, the PID 0.15); the test holds the MPC to the PID's figure and to a bound of
its own."""
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.devices.jib_crane.limiter import drive_limits
from offshore_ocp.devices.jib_crane.simulate import parameters, record, simulate
from offshore_ocp.io.config import parse_config

BEAM_SEA = {"hs": 2.5, "tp": 9.0, "heading_deg": 90.0, "seed": 2}


@pytest.fixture(scope="module")
def beam_sea_runs():
    data = problem_data("jib_crane_mpc.yaml", **{"closed_loop.duration_s": 30.0, "closed_loop.settle_s": 10.0,
                                                 "closed_loop.mpc.solver": "sqp-rti"})
    data["vessel"]["sea_state"] = BEAM_SEA
    cfg = parse_config(data)
    rec = record(cfg)
    return cfg, {c: simulate(cfg, c, rec=rec, loop="compiled") for c in ("mpc", "pid")}


def test_the_mpc_holds_the_load_in_beam_seas_as_well_as_the_pid(beam_sea_runs):
    _, runs = beam_sea_runs
    mpc, pid = runs["mpc"][1], runs["pid"][1]
    assert mpc["idle"]["rms_load_error_m"]["3d"] > 0.3          # the sea moves the load
    assert mpc["error_ratio_to_idle"] <= pid["error_ratio_to_idle"]
    assert mpc["error_ratio_to_idle"] < 0.05
    assert mpc["rms_load_error_m"]["y"] < 0.02                  # radial: the direction the roll drives
    assert not mpc["limits_violated"] and mpc["min_rope_tension_kN"] > 0


def test_the_mpc_keeps_the_radial_tilt_off_its_rate_limit(beam_sea_runs):
    """The PID needs theta within about +-22 deg at a fraction of its rate limit here; an
    MPC that sits on the rate limit is oscillating, not compensating the roll."""
    cfg, runs = beam_sea_runs
    result = runs["mpc"][0]
    late = result.t >= cfg.closed_loop.settle_s
    (_, _), (theta_rate_max, _), _ = drive_limits(cfg, parameters(cfg))[0]
    at_limit = np.abs(result.y["theta_rate"][late]) >= 0.999 * theta_rate_max
    assert at_limit.mean() < 0.05
