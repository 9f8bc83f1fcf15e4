"""With the drum idle the load hangs on a linear spring-damper under the pulley: the case
statistics agree with the spectral prediction (RAO x JONSWAP, integrated) within the
sampling error of a realisation of the case's length."""
import math

import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.analysis.cases import Case
from offshore_ocp.devices.aframe import operability
from offshore_ocp.devices.aframe.problem import parameters
from offshore_ocp.io.config import parse_config
from offshore_ocp.motion import spectrum
from offshore_ocp.motion.irregular import default_omega_range
from offshore_ocp.motion.rao import load_rao

HS, TP, DURATION, SEEDS = 2.0, 9.0, 1200.0, (1, 2, 3)


def pulley_rao(omega, heading_deg, pulley):
    """Vertical RAO of a ship-fixed point, small angles: z = heave + roll y - pitch x (project frame)."""
    h = load_rao(None)(omega, heading_deg, "project")
    return h[2] + h[3] * pulley[1] - h[4] * pulley[0]


def load_transfer(omega, params):
    """Load heave / pulley heave of the plant: mass on the rope's spring-damper, k = EA / l0."""
    k, c, m = params.rope_EA / params.unstretched_length, params.rope_damping, params.load_mass
    return (k + 1j * c * omega) / (k - m * omega**2 + 1j * c * omega)


def prediction(heading_deg, plant):
    """(pulley std, load std, the load std's sampling std over the case's statistics window)."""
    lo, hi = default_omega_range(TP)
    w = np.linspace(lo, hi, 20001)
    s = spectrum.jonswap(w, HS, TP)
    pz = np.abs(pulley_rao(w, heading_deg, plant.pulley)) ** 2 * s
    load = np.abs(load_transfer(w, plant)) ** 2 * pz
    var = np.trapezoid(load, w)
    # Var of the sample variance over T: (2 / T) int R^2 dtau = (2 pi / T) int S^2 dw (one-sided S)
    window = DURATION - 20.0
    var_of_var = 2.0 * math.pi / window * np.trapezoid(load**2, w)
    return math.sqrt(np.trapezoid(pz, w)), math.sqrt(var), math.sqrt(var_of_var) / (2.0 * math.sqrt(var))


@pytest.mark.parametrize("heading", [180.0, 135.0])
def test_idle_load_heave_std_is_the_spectral_one(heading):
    data = problem_data("aframe_mpc.yaml", operability={
        "hs_m": [HS], "tp_s": [TP], "controllers": ["idle"], "duration_s": DURATION,
        "criteria": {"load_heave_std_m": {"max": 1.0}}})
    cfg = parse_config(data)
    nominal = parameters(cfg)
    plant = type(nominal)(**{**nominal.__dict__, "rope_EA": nominal.rope_EA * 0.8,
                             "load_mass": nominal.load_mass * 1.1})
    cases = [Case("idle", heading, TP, HS, s) for s in SEEDS]
    stats = operability.run_cases(cfg, cases)
    pulley_std, load_std, sampling = prediction(heading, plant)
    load = np.array([s["load_heave_std_m"] for s in stats])
    pulley = np.array([s["pulley_heave_std_m"] for s in stats])
    # each realisation within 3.5 sampling sigmas; their mean within 3.5 / sqrt(3)
    assert np.all(np.abs(load - load_std) < 3.5 * sampling), (load, load_std, sampling)
    assert abs(load.mean() - load_std) < 3.5 * sampling / math.sqrt(len(SEEDS))
    assert np.all(np.abs(pulley - pulley_std) < 3.5 * sampling * pulley_std / load_std)
    # the load's response to the pulley, seed by seed: the rope's resonance lifts it by ~5 %,
    # which the ratio resolves far finer than the sampling error of either std
    assert load_std / pulley_std > 1.03
    assert np.all(np.abs(load / pulley / (load_std / pulley_std) - 1.0) < 0.005), load / pulley
