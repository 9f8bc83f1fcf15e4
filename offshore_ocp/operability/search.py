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


def column_search(hs_values, search="bisect"):
    """The search of one column as a generator: it yields lists of Hs values to run and is
    sent back {hs: passed} for them; it returns the :class:`ColumnSearch`. ``grid`` asks for
    every Hs at once, ``bisect`` for one at a time (a runner advances many columns together)."""
    if search not in SEARCHES:
        raise ValueError(f"search {search!r}: expected one of {', '.join(SEARCHES)}")
    hs = sorted(float(h) for h in hs_values)
    if not hs:
        raise ValueError("search: no Hs values")
    out = ColumnSearch(None)
    if search == "grid":
        out.results.update((yield list(hs)))
        first_fail = next((i for i in range(len(hs)) if not out.results[hs[i]]), len(hs))
    else:
        lo, hi = -1, len(hs)                        # hs[lo] passes (or none), hs[hi] fails (or none)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            out.results.update((yield [hs[mid]]))
            if out.results[hs[mid]]:
                lo = mid
            else:
                hi = mid
        first_fail = hi
    out.limiting_hs_m = hs[first_fail - 1] if first_fail > 0 else None
    return out


def limiting_hs(hs_values, passes, search="bisect"):
    """The limiting Hs over ascending ``hs_values``, ``passes(hs) -> bool`` running a case."""
    gen = column_search(hs_values, search)
    try:
        request = next(gen)
        while True:
            request = gen.send({h: bool(passes(h)) for h in request})
    except StopIteration as stop:
        return stop.value
