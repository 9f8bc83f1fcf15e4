"""The limiting Hs of one (Tp, heading, controller) column of an operability grid.

The limiting Hs is the largest Hs of the grid up to which every case passes (the first
failure ends the column: a sea state above a failed one is taken as failing too, which is
what an operational limit means). ``grid`` runs every Hs; ``bisect`` relies on the column
passing below its limit and failing above it, and runs about log2(n) cases.
"""
from dataclasses import dataclass, field

SEARCHES = ("bisect", "grid")


@dataclass
class ColumnSearch:
    """The outcome of one column: the limit, and which Hs values were run and passed."""

    limiting_hs_m: float | None                  # None: even the lowest Hs failed
    results: dict = field(default_factory=dict)  # hs -> passed, for the cases that ran


def limiting_hs(hs_values, passes, search="bisect"):
    """The limiting Hs over ascending ``hs_values``, ``passes(hs) -> bool`` running a case."""
    if search not in SEARCHES:
        raise ValueError(f"search {search!r}: expected one of {', '.join(SEARCHES)}")
    hs = sorted(float(h) for h in hs_values)
    if not hs:
        raise ValueError("search: no Hs values")
    out = ColumnSearch(None)

    def run(i):
        if hs[i] not in out.results:
            out.results[hs[i]] = bool(passes(hs[i]))
        return out.results[hs[i]]

    if search == "grid":
        first_fail = next((i for i in range(len(hs)) if not run(i)), len(hs))
        for i in range(first_fail + 1, len(hs)):
            run(i)                                  # the grid runs them all, for the table
    else:
        lo, hi = -1, len(hs)                        # hs[lo] passes (or none), hs[hi] fails (or none)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if run(mid):
                lo = mid
            else:
                hi = mid
        first_fail = hi
    out.limiting_hs_m = hs[first_fail - 1] if first_fail > 0 else None
    return out
