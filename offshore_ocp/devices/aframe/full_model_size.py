"""How much memory ``ocp verify`` needs for the full A-frame, estimated before it is built,
against what this process may use (``ocp/size.py``).

The frame's matrices are dense in its n = 6 (3 e + 1) + 3 coordinates (e elements per
beam): mass, stiffness, damping, the full eigen-decomposition that sets the damping, the
Newmark step's matrix and its factors, about a dozen n x n arrays at the peak. The replay
computes the body forces of every RFE at every time step at once. The coefficients are the
measured peaks of the two (benchmarks/results/full_aframe_memory.md) with a margin.
"""
from ...ocp import size

BYTES_PER_COORDINATE_PAIR = 130.0
BYTES_PER_STEP_AND_ELEMENT = 150.0
#: the replay's work: each Newmark step multiplies and solves with dense n x n matrices, in
#: two runs (driven and idle); past this many step x n^2 the replay takes hours on one core
#: (the measured times per simulated second: benchmarks/results/full_aframe_memory.md)
MOST_REPLAY_WORK = 1e11


def _sizes(elements_per_beam, horizon_s, time_step_s):
    rfes = 3 * elements_per_beam + 1
    return rfes, 6 * rfes + 3, round(horizon_s / time_step_s) + 1


def replay_work(elements_per_beam, horizon_s, time_step_s):
    """2 runs x steps x n^2: the dense work of the two replays."""
    _, coordinates, steps = _sizes(elements_per_beam, horizon_s, time_step_s)
    return 2.0 * steps * coordinates**2


def full_model_memory_bytes(elements_per_beam, horizon_s, time_step_s):
    rfes, coordinates, steps = _sizes(elements_per_beam, horizon_s, time_step_s)
    return size.BASE_BYTES + BYTES_PER_COORDINATE_PAIR * coordinates**2 + BYTES_PER_STEP_AND_ELEMENT * steps * rfes


def check_full_model_size(cfg):
    """ValueError naming the keys when the replay on the full frame would not fit in memory,
    or would take hours (:data:`MOST_REPLAY_WORK`)."""
    fm = cfg.full_model
    keys = (f"full_model.elements_per_beam / time_step_s: {fm.elements_per_beam} elements per beam over "
            f"{cfg.horizon_s:g} s in steps of {fm.time_step_s:g} s")
    work = replay_work(fm.elements_per_beam, cfg.horizon_s, fm.time_step_s)
    if work > MOST_REPLAY_WORK:
        _, n, steps = _sizes(fm.elements_per_beam, cfg.horizon_s, fm.time_step_s)
        raise ValueError(f"{keys} are {work:.2g} steps x coordinates^2 of replay (2 runs x {steps} steps x {n}^2), "
                         f"past {MOST_REPLAY_WORK:.0e}, hours on one core: fewer elements per beam or a longer "
                         "time step")
    need = full_model_memory_bytes(fm.elements_per_beam, cfg.horizon_s, fm.time_step_s)
    have = size.machine_memory_bytes()
    if have is not None and need > size.SHARE * have:
        raise ValueError(f"{keys} need about {need / 1e9:.1f} GB, "
                         f"{size.memory_phrase(have)}: fewer elements per beam or a longer time step")
