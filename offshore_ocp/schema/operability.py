"""The ``operability:`` block: the sea states, controllers and criteria of ``ocp operability``.

Each device's schema adds the block and checks it against its own controllers and the
statistics its cases give (:func:`check_operability`), so a misspelt name is refused when
the file is read, before anything runs.
"""
import math
from typing import Literal

from pydantic import Field, field_validator, model_validator

from .common import Heading, PeakPeriod, Seed, Strict, WaveHeight
from .numbers import Finite

# a criterion past a million in its unit (m, s, kN, kW, deg, %) is a typo
CRITERION_LIMIT = 1e6


class CriterionConfig(Strict):
    """Bounds on one statistic of a case; at least one of min and max."""

    min: Finite | None = Field(None, ge=-CRITERION_LIMIT, le=CRITERION_LIMIT,
                               description="the statistic must be at least this, in the unit its name "
                                           "ends in: m, s, kN, kW, deg, % or -")
    max: Finite | None = Field(None, ge=-CRITERION_LIMIT, le=CRITERION_LIMIT,
                               description="the statistic must be at most this, in the unit its name "
                                           "ends in: m, s, kN, kW, deg, % or -")

    @model_validator(mode="before")
    @classmethod
    def _numbers(cls, data):
        return _no_booleans(data, ("min", "max"))

    @model_validator(mode="after")
    def _bounds(self):
        for key in ("min", "max"):
            value = getattr(self, key)
            if value is not None and not math.isfinite(value):
                raise ValueError(f"{key}: must be a finite number")
        if self.min is None and self.max is None:
            raise ValueError("needs min or max")
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(f"min: {self.min} is above max {self.max}")
        return self


class ScatterConfig(Strict):
    """The site's wave scatter diagram (the share of time per Hs-Tp cell)."""

    file: str | None = Field(None, description="a CSV scatter table (relative to the problem file): the "
                                               "metocean-stats format or the long format hs_m, tp_s, probability "
                                               "[, heading_deg]; null: the shipped MET Norway hindcast example")


def _no_booleans(data, keys):
    """YAML's true/false are not numbers here (pydantic would read them as 1 and 0)."""
    if isinstance(data, dict):
        for key in keys:
            value = data.get(key)
            if isinstance(value, bool) or (isinstance(value, list) and any(isinstance(v, bool) for v in value)):
                raise ValueError(f"{key}: a number, not true/false")
    return data


def _ascending(name, values, low, high):
    if any(not math.isfinite(v) for v in values):
        raise ValueError(f"{name}: every value must be a finite number")
    if any(not low <= v <= high for v in values):
        raise ValueError(f"{name}: every value must be in [{low:g}, {high:g}]")
    if any(b <= a for a, b in zip(values, values[1:])):
        raise ValueError(f"{name}: values must be strictly ascending")
    return values


class OperabilityConfig(Strict):
    """The grid of sea states (Hs x Tp x heading x seed) run with each controller, the
    criteria a case must keep, the search for the limiting Hs and the scatter diagram."""

    hs_m: list[WaveHeight] = Field(min_length=1, description="significant wave heights Hs, ascending, each in "
                                                             "(0, 20], m")
    tp_s: list[PeakPeriod] = Field(min_length=1, description="spectral peak periods Tp, ascending, each in [2, 30], s")
    headings_deg: list[Heading] = Field([180.0], min_length=1, description="relative wave headings, as "
                                                                           "vessel.sea_state.heading_deg, deg")
    seeds: list[Seed] = Field([1], min_length=1, description="realisations per sea state (a cell passes when "
                                                             "all pass), each >= 0, -")
    duration_s: Finite = Field(1200.0, gt=0, le=36000, description="simulated time per realisation, s")
    controllers: list[str] = Field(min_length=1, description="controllers to compare, names as ocp simulate "
                                                             "--controller (the reel lay: passive, active)")
    search: Literal["bisect", "grid"] = Field(
        "bisect", description="bisect: per (controller, heading, Tp) find the limiting Hs in about log2(n) "
                              "cells; grid: run every cell")
    criteria: dict[str, CriterionConfig] = Field(min_length=1, description="statistic name -> {min, max}; a "
                                                                           "case passes when all hold")
    scatter: ScatterConfig = Field(ScatterConfig(), description="the site's Hs-Tp scatter diagram")
    alpha_factor: Finite = Field(1.0, gt=0, le=1, description="operational limit = alpha x limiting Hs "
                                                              "(DNV-ST-N001 weather-restricted operations), -")
    mpm_duration_s: Finite = Field(10800.0, ge=600, le=604800, description="reference duration of the most probable "
                                                                           "maximum (Rayleigh), s")

    @model_validator(mode="before")
    @classmethod
    def _numbers(cls, data):
        return _no_booleans(data, ("hs_m", "tp_s", "headings_deg", "seeds", "duration_s", "alpha_factor",
                                   "mpm_duration_s"))

    @field_validator("hs_m")
    @classmethod
    def _hs(cls, v):
        if any(h <= 0 for h in v):
            raise ValueError("every value must be in (0, 20]")
        return _ascending("hs_m", v, 0.0, 20.0)

    @field_validator("tp_s")
    @classmethod
    def _tp(cls, v):
        return _ascending("tp_s", v, 2.0, 30.0)

    @field_validator("headings_deg")
    @classmethod
    def _headings(cls, v):
        if len(set(v)) != len(v):
            raise ValueError("headings must differ")
        _ascending("headings_deg", sorted(v), -360.0, 360.0)
        return v

    @field_validator("seeds")
    @classmethod
    def _seeds(cls, v):
        if any(s < 0 for s in v) or len(set(v)) != len(v):
            raise ValueError("seeds must be distinct and >= 0")
        return v

    @field_validator("controllers")
    @classmethod
    def _controllers(cls, v):
        if len(set(v)) != len(v):
            raise ValueError("a controller is named twice")
        return v


def check_operability(block, controllers, statistics):
    """A device schema's check of its ``operability`` block (None passes): every controller
    one of ``controllers``, every criterion one of ``statistics``."""
    if block is None:
        return
    for name in block.controllers:
        if name not in controllers:
            raise ValueError(f"operability.controllers: {name!r} is not one of {', '.join(controllers)}")
    for name in block.criteria:
        if name not in statistics:
            raise ValueError(f"operability.criteria.{name}: not a statistic of a case (one of "
                             f"{', '.join(statistics)})")


def check_closed_loop_duration(block, closed_loop):
    """A device run in closed loop: the realisations hold whole controller periods and last
    longer than the start-up the statistics leave out."""
    if block is None:
        return
    duration, period = block.duration_s, closed_loop.period_s
    n = duration / period
    if abs(n - round(n)) > 1e-6 * max(n, 1):
        raise ValueError(f"operability.duration_s: {duration} s is not a whole number of periods "
                         f"(closed_loop.period_s = {period} s)")
    if duration <= closed_loop.settle_s:
        raise ValueError(f"operability.duration_s: must be longer than closed_loop.settle_s "
                         f"({closed_loop.settle_s} s)")
