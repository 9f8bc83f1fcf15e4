"""Operability criteria: bounds on a case's statistics, and whether a case keeps them."""
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Criterion:
    """``statistic`` must stay within [minimum, maximum]; None leaves a side open."""

    statistic: str
    minimum: float | None = None
    maximum: float | None = None

    def __post_init__(self):
        if self.minimum is None and self.maximum is None:
            raise ValueError(f"{self.statistic}: a criterion needs min or max")
        if self.minimum is not None and self.maximum is not None and self.minimum > self.maximum:
            raise ValueError(f"{self.statistic}: min {self.minimum} is above max {self.maximum}")

    def holds(self, value):
        """False for a non-finite value: a case whose statistic could not be had fails."""
        if value is None or not math.isfinite(value):
            return False
        return ((self.minimum is None or value >= self.minimum)
                and (self.maximum is None or value <= self.maximum))


def check(statistics, criteria):
    """(passed, the names of the criteria that failed) of one case's ``statistics`` dict;
    a criterion naming a statistic the case does not have is a ValueError naming it."""
    missing = [c.statistic for c in criteria if c.statistic not in statistics]
    if missing:
        raise ValueError(f"criteria: {missing[0]}: not a statistic of this case "
                         f"(one of {', '.join(sorted(statistics))})")
    failed = [c.statistic for c in criteria if not c.holds(statistics[c.statistic])]
    return not failed, failed
