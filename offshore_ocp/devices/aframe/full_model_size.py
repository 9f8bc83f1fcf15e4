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


def full_model_memory_bytes(elements_per_beam, horizon_s, time_step_s):
    rfes = 3 * elements_per_beam + 1
    coordinates = 6 * rfes + 3
    steps = round(horizon_s / time_step_s) + 1
    return size.BASE_BYTES + BYTES_PER_COORDINATE_PAIR * coordinates**2 + BYTES_PER_STEP_AND_ELEMENT * steps * rfes


def check_full_model_size(cfg):
    """ValueError naming the keys when the replay on the full frame would not fit in memory."""
    fm = cfg.full_model
    need = full_model_memory_bytes(fm.elements_per_beam, cfg.horizon_s, fm.time_step_s)
    have = size.machine_memory_bytes()
    if have is not None and need > size.SHARE * have:
        raise ValueError(f"full_model.elements_per_beam / time_step_s: {fm.elements_per_beam} elements per beam "
                         f"over {cfg.horizon_s:g} s in steps of {fm.time_step_s:g} s need about {need / 1e9:.1f} GB, "
                         f"{size.memory_phrase(have)}: fewer elements per beam or a longer time step")
