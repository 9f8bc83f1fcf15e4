"""How much memory an OCP's solve needs, estimated before it is built, against what this
process may use: the smaller of the machine's physical memory, the process's address-space
and data limits (``ulimit -v``, ``ulimit -d``) and its control group's memory limit (cgroup
v2 ``memory.max``, v1 ``memory.limit_in_bytes``; a container's or a systemd unit's).

The multiple-shooting NLP holds, per RK4 step of every interval, the derivatives of a step
in the states and controls: its memory grows as intervals x steps x (nx + nu)^2. The
coefficient is the peak memory of IPOPT solves of the A-frame and the jib crane (170 to 230
bytes per unit), with a margin; the base is the interpreter with CasADi loaded.
"""
import os
import resource
from pathlib import Path

BASE_BYTES = 150e6
BYTES_PER_UNIT = 300.0
#: share of the machine's memory a solve may take
SHARE = 0.8


def ocp_memory_bytes(intervals, steps, nx, nu):
    return BASE_BYTES + BYTES_PER_UNIT * intervals * steps * (nx + nu) ** 2


def physical_memory_bytes():
    """Physical memory (None where the platform does not tell)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None


def rlimit_bytes():
    """The smaller soft limit of RLIMIT_AS and RLIMIT_DATA, or None when both are unlimited."""
    limits = []
    for name in ("RLIMIT_AS", "RLIMIT_DATA"):
        try:
            soft = resource.getrlimit(getattr(resource, name))[0]
        except (AttributeError, ValueError, OSError):
            continue
        if soft != resource.RLIM_INFINITY and soft > 0:
            limits.append(soft)
    return min(limits) if limits else None


CGROUP_ROOT = Path("/sys/fs/cgroup")
CGROUP_FILES = ("memory.max", "memory.limit_in_bytes")
#: cgroup v1 writes "no limit" as a huge number (2^63 rounded down to a page)
NO_LIMIT = 2**60


def cgroup_memory_bytes(cgroup_file=Path("/proc/self/cgroup"), root=CGROUP_ROOT):
    """The tightest memory limit of this process's control group and its parents, or None."""
    try:
        lines = Path(cgroup_file).read_text().splitlines()
    except OSError:
        return None
    limits = []
    for line in lines:
        parts = line.split(":", 2)
        if len(parts) != 3 or (parts[1] and "memory" not in parts[1].split(",")):
            continue
        mount = root if not parts[1] else root / "memory"
        group = Path(parts[2].lstrip("/"))
        for folder in [group, *group.parents]:
            for where in {mount / folder, root / folder}:
                limits += [v for v in map(_limit_in, (where / name for name in CGROUP_FILES)) if v is not None]
    return min(limits) if limits else None


def _limit_in(path):
    try:
        text = path.read_text().strip()
    except OSError:
        return None
    if not text.isdigit() or int(text) >= NO_LIMIT or int(text) == 0:
        return None                         # "max", or no limit
    return int(text)


def memory_limit():
    """(bytes this process may use, what sets it) or (None, None) where nothing tells."""
    candidates = [(physical_memory_bytes(), "this machine has"), (rlimit_bytes(), "the process's ulimit allows"),
                  (cgroup_memory_bytes(), "its control group (memory.max) allows")]
    known = [c for c in candidates if c[0] is not None]
    return min(known, key=lambda c: c[0]) if known else (None, None)


def machine_memory_bytes():
    """The memory this process may use (:func:`memory_limit`), None where nothing tells."""
    return memory_limit()[0]


def memory_phrase(have):
    """"this machine has 8.0 GB" (or the limit that is smaller) for ``have`` bytes."""
    what = memory_limit()[1] if have == machine_memory_bytes() else None
    return f"{what or 'this process may use'} {have / 1e9:.1f} GB"


def check_ocp_size(ocp):
    """ValueError naming the keys when the solve would not fit in this machine's memory."""
    need = ocp_memory_bytes(ocp.intervals, ocp.steps, ocp.model.nx, ocp.model.nu)
    have = machine_memory_bytes()
    if have is not None and need > SHARE * have:
        raise ValueError(f"horizon_s / interval_s x steps_per_interval: {ocp.intervals} intervals x {ocp.steps} "
                         f"RK4 steps of {ocp.model.nx} states need about {need / 1e9:.1f} GB, {memory_phrase(have)}: "
                         "shorten the horizon or lengthen the intervals")
