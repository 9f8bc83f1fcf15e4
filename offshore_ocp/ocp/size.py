"""How much memory an OCP's solve needs, estimated before it is built, against the machine's.

The multiple-shooting NLP holds, per RK4 step of every interval, the derivatives of a step
in the states and controls: its memory grows as intervals x steps x (nx + nu)^2. The
coefficient is the peak memory of IPOPT solves of the A-frame and the jib crane (170 to 230
bytes per unit), with a margin; the base is the interpreter with CasADi loaded.
"""
import os

BASE_BYTES = 150e6
BYTES_PER_UNIT = 300.0
#: share of the machine's memory a solve may take
SHARE = 0.8


def ocp_memory_bytes(intervals, steps, nx, nu):
    return BASE_BYTES + BYTES_PER_UNIT * intervals * steps * (nx + nu) ** 2


def machine_memory_bytes():
    """Physical memory (None where the platform does not tell)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None


def check_ocp_size(ocp):
    """ValueError naming the keys when the solve would not fit in this machine's memory."""
    need = ocp_memory_bytes(ocp.intervals, ocp.steps, ocp.model.nx, ocp.model.nu)
    have = machine_memory_bytes()
    if have is not None and need > SHARE * have:
        raise ValueError(f"horizon_s / interval_s x steps_per_interval: {ocp.intervals} intervals x {ocp.steps} "
                         f"RK4 steps of {ocp.model.nx} states need about {need / 1e9:.1f} GB, this machine has "
                         f"{have / 1e9:.1f} GB: shorten the horizon or lengthen the intervals")
