"""The ``windows:`` block: the operation of ``ocp windows`` (its duration, contingency, alpha
and heading), the limit (a study's or a fixed Hs), the hindcast and the campaign."""
from typing import Literal

from pydantic import Field, field_validator, model_validator

from .base import Strict
from .numbers import Count, Finite, bounded

Hours = bounded(gt=0, le=8760)
TableHs = bounded(gt=0, le=30)
AlphaValue = bounded(gt=0, le=1)


class AlphaTable(Strict):
    """alpha by T_POP (rows) and the limiting Hs (columns), as the user reads it from
    DNV-ST-N001 for their forecast level: the row is the first whose t_pop_h is at least the
    operation's T_POP; within the row alpha is linear in the limiting Hs, held at the ends."""

    t_pop_h: list[Hours] = Field(min_length=1, description="the rows' T_POP upper bounds, ascending, h")
    hs_m: list[TableHs] = Field(min_length=1, description="the columns' limiting Hs, ascending, m")
    values: list[list[AlphaValue]] = Field(min_length=1, description="alpha per row and column, each in (0, 1], -")

    @model_validator(mode="after")
    def _shape(self):
        for name in ("t_pop_h", "hs_m"):
            v = getattr(self, name)
            if any(b <= a for a, b in zip(v, v[1:])):
                raise ValueError(f"{name}: values must be strictly ascending")
        if len(self.values) != len(self.t_pop_h):
            raise ValueError(f"values: {len(self.values)} rows, t_pop_h has {len(self.t_pop_h)}")
        for i, row in enumerate(self.values):
            if len(row) != len(self.hs_m):
                raise ValueError(f"values: row {i + 1} has {len(row)} values, hs_m has {len(self.hs_m)}")
        return self


class FixedLimit(Strict):
    """A fixed operational limit instead of a study's (to compare with other tools)."""

    hs_m: Finite = Field(gt=0, le=30, description="workable when Hs <= alpha x this, m")
    tp_s: tuple[bounded(ge=1, le=40), bounded(ge=1, le=40)] | None = Field(
        None, description="and Tp within [low, high], s; null: any Tp")

    @field_validator("tp_s")
    @classmethod
    def _range(cls, v):
        if v is not None and v[0] > v[1]:
            raise ValueError(f"low {v[0]} is above high {v[1]}")
        return v


class HindcastConfig(Strict):
    """The wave series the windows are counted on (analysis/hindcast.py reads it)."""

    file: str | None = Field(None, description="a series (relative to the problem file): CSV (time or year, month, "
                                               "day, hour; hs_m; tp_s; dirp_deg), netCDF (xarray) or the NORA10 "
                                               "text; null: the shipped NORA10 hindcast 1958-1979, every 3 h")


class CampaignConfig(Strict):
    """N operations in a row, started on every day of every year of the series."""

    operations: Count = Field(10, ge=1, le=1000, description="operations in a row, each T_R once a window opens, -")
    baseline: str | None = Field(None, description="the controller the others' days saved are counted against; "
                                                   "null: the study's first controller with a finished campaign")


class WindowsConfig(Strict):
    """The weather-restricted operation (DNV-ST-N001): T_POP, T_C, alpha and heading, the limit
    and the hindcast of ``ocp windows``."""

    duration_h: Hours = Field(description="planned operation period T_POP, h")
    contingency_h: Finite = Field(0.0, ge=0, le=8760, description="contingency time T_C, h (T_R = T_POP + T_C)")
    alpha: AlphaValue | None = Field(
        None, description="operational limit = alpha x limiting Hs, in (0, 1], -; null: alpha_table if given, "
                          "else operability.alpha_factor (1 for a fixed limit)")
    alpha_table: AlphaTable | None = Field(None, description="alpha by T_POP and the limiting Hs instead of one "
                                                             "alpha; null: alpha")
    heading: Literal["best", "relative", "geographic"] = Field(
        "best", description="best: the vessel turns to the study's best heading for each sea; relative: heading_deg "
                            "relative to the waves (180: head seas); geographic: the vessel's heading heading_deg "
                            "(nautical), the relative one following the hindcast's wave direction")
    heading_deg: bounded(ge=-360, le=360) | None = Field(None, description="the relative or geographic heading, deg")
    limit: FixedLimit | None = Field(None, description="a fixed limit instead of the operability study's; "
                                                       "null: the study")
    hindcast: HindcastConfig = Field(HindcastConfig(), description="the wave series")
    campaign: CampaignConfig = Field(CampaignConfig(), description="a campaign of operations in a row")

    @model_validator(mode="after")
    def _heading(self):
        if self.heading == "best" and self.heading_deg is not None:
            raise ValueError("heading_deg: only with heading relative or geographic")
        if self.heading != "best" and self.heading_deg is None:
            raise ValueError(f"heading_deg: required with heading {self.heading}")
        if self.limit is not None and self.heading != "best":
            raise ValueError("heading: a fixed limit has no heading (leave heading out)")
        if self.alpha is not None and self.alpha_table is not None:
            raise ValueError("alpha: give alpha or alpha_table, not both")
        table = self.alpha_table
        if table is not None and self.duration_h > table.t_pop_h[-1] + 1e-9:
            raise ValueError(f"alpha_table.t_pop_h: the last row ({table.t_pop_h[-1]:g} h) is shorter than "
                             f"duration_h ({self.duration_h:g} h)")
        return self

    @property
    def reference_h(self):
        """T_R = T_POP + T_C."""
        return self.duration_h + self.contingency_h


class WindowsFile(Strict):
    """A file of a fixed limit and no device: ``name`` and ``windows`` only."""

    name: str = Field("", description="one-line title")
    windows: WindowsConfig = Field(description="the operation and its fixed limit")

    @model_validator(mode="after")
    def _fixed(self):
        if self.windows.limit is None:
            raise ValueError("windows.limit: required in a file without a device (no study to read)")
        return self
