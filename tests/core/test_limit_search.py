"""The limiting-Hs search of an operability column: bisect against the full grid."""
import math

import pytest

from offshore_ocp.operability.search import limiting_hs

HS = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]


@pytest.mark.parametrize("limit", [0.2, 0.5, 1.7, 2.0, 3.99, 4.0, 9.0])
def test_bisect_finds_the_grid_limit_with_fewer_cases(limit):
    calls = []

    def passes(hs):
        calls.append(hs)
        return hs <= limit

    grid = limiting_hs(HS, passes, "grid")
    grid_calls, calls[:] = len(calls), []
    fast = limiting_hs(HS, passes, "bisect")
    expected = max((h for h in HS if h <= limit), default=None)
    assert grid.limiting_hs_m == fast.limiting_hs_m == expected
    assert grid_calls == len(HS)
    assert len(calls) <= math.ceil(math.log2(len(HS) + 1))        # 4 for 8 values
    assert len(calls) == len(set(calls))                           # no case runs twice
    assert all(fast.results[h] == grid.results[h] for h in fast.results)


def test_the_first_failure_ends_the_grid_column():
    # a pass above a failure (a lucky realisation) does not raise the limit
    result = limiting_hs(HS, lambda hs: hs != 2.0, "grid")
    assert result.limiting_hs_m == 1.5 and result.results[3.0] is True


def test_bad_searches_are_refused():
    with pytest.raises(ValueError, match="expected one of bisect, grid"):
        limiting_hs(HS, lambda hs: True, "golden")
    with pytest.raises(ValueError, match="no Hs values"):
        limiting_hs([], lambda hs: True)
