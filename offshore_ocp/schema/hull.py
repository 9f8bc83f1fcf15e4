"""Schema of a hull whose RAOs Capytaine computes (``vessel.hull``, the reel's
``vessel_swaying.sea.hull``), and of the RAO file keys every sea shares.

The hull's frame is Capytaine's and a mesh file's own: x forward, y port, z up, z = 0 at the
mean free surface, the origin on the waterline above the centre of the hull's motions. The
RAOs are about that origin, which is the vessel origin the devices' points refer to.
"""
from typing import Literal

from pydantic import Field, model_validator

from .base import Strict
from .numbers import Count, Finite, bounded

# a point in the hull frame: no hull reaches 500 m from its origin
HullCoordinate = bounded(ge=-500, le=500)
HullPoint = tuple[HullCoordinate, HullCoordinate, HullCoordinate]
Radius = bounded(gt=0, le=500)
# frequencies of a hull's response: 0.01 rad/s is a 10 min period, 20 rad/s a 0.3 s ripple
Frequency = bounded(ge=0.01, le=20)

RAO_FORMATS = ("csv", "wamit", "capytaine")


class BoxHullConfig(Strict):
    """A rectangular barge, meshed by Capytaine (its panels about panel_size on a side)."""

    length: Finite = Field(gt=0, le=500, description="length at the waterline, m")
    beam: Finite = Field(gt=0, le=200, description="beam, m")
    draft: Finite = Field(gt=0, le=50, description="draft, m")


class HullConfig(Strict):
    """A hull whose motion RAOs Capytaine computes (``pip install ".[bem]"``): radiation,
    diffraction, hydrostatics and the equation of motion, once per hull, cached on disk."""

    box: BoxHullConfig | None = Field(None, description="a box barge; null: mesh instead")
    mesh: str | None = Field(None, description="a hull mesh file Capytaine reads (.gdf, .mar, .pnl, .hst; "
                                               ".stl, .msh, .dat... with meshio installed; relative to the "
                                               "problem file), the wetted or the whole hull in the hull frame, "
                                               "normals out of the hull; null: box instead")
    mass: Finite | None = Field(None, ge=1e3, le=1e9, description="the vessel's mass, kg; null: the displaced mass "
                                                                  "(rho x displaced volume), a hull in equilibrium")
    centre_of_gravity: HullPoint = Field(
        (0.0, 0.0, 0.0), description="centre of gravity in the hull frame (x forward, y port, z up from the "
                                     "waterline), m")
    radii_of_gyration: tuple[Radius, Radius, Radius] | None = Field(
        None, description="radii of gyration about the centre of gravity for roll, pitch and yaw, m; null: "
                          "0.35 B, 0.25 L, 0.25 L (L and B of a mesh: the extent of its wetted part)")
    roll_damping_ratio: Finite = Field(0.05, ge=0, lt=1, description="viscous roll damping added to the "
                                                                     "radiation damping, a fraction of critical "
                                                                     "damping at the roll natural frequency "
                                                                     "(a constant coefficient), -")
    water_depth_m: Finite | None = Field(None, ge=1, le=11000, description="water depth, m; null: infinitely deep")
    water_density: Finite = Field(1025.0, ge=900, le=1100, description="density of the sea water rho, kg/m^3")
    panel_size: Finite | None = Field(None, ge=0.1, le=50, description="box only: side of the mesh panels, m; null: "
                                                                       "the smallest of L/20, B/8, T/3")
    omega_range_rad_s: tuple[Frequency, Frequency] = Field((0.2, 2.0), description="[low, high] frequencies the RAOs "
                                                                                   "are computed at, rad/s")
    n_omegas: Count = Field(40, ge=2, le=400, description="frequencies, equally spaced over omega_range_rad_s, -")
    heading_step_deg: Finite = Field(15.0, ge=1, le=90, description="step of the wave headings computed, over "
                                                                    "0..180 deg (the other side by port/"
                                                                    "starboard symmetry; all round for a hull "
                                                                    "that is not symmetric); must divide 180, "
                                                                    "deg")

    @model_validator(mode="after")
    def _one_shape(self):
        if (self.box is None) == (self.mesh is None):
            raise ValueError("give exactly one of box, mesh")
        low, high = self.omega_range_rad_s
        if not 0 < low < high:
            raise ValueError("omega_range_rad_s: needs 0 < low < high")
        if abs(180.0 / self.heading_step_deg - round(180.0 / self.heading_step_deg)) > 1e-9:
            raise ValueError("heading_step_deg: must divide 180")
        return self


class RaoFileKeys(Strict):
    """The keys that pick a sea's RAO table from a file: CSV, WAMIT .4 or Capytaine netCDF."""

    rao_file: str | None = Field(None, description="RAO table (relative to the problem file): a CSV with the "
                                                   "shipped table's columns, a WAMIT .4 file or a Capytaine "
                                                   "netCDF dataset; null: the hull's (if given), else the "
                                                   "shipped 83 m supply vessel's")
    rao_format: Literal["csv", "wamit", "capytaine"] | None = Field(
        None, description="format of rao_file: csv, wamit (.4 motion RAOs) or capytaine (netCDF); null: from "
                          "the extension (.csv, .4, .nc)")
    rao_axes: Literal["mss", "fwd-port-up"] = Field(
        "mss", description="csv only: axes of rao_file, mss (x forward, y starboard, z down) or fwd-port-up "
                           "(x forward, y port, z up)")
    wamit_ulen: Finite | None = Field(None, gt=0, le=1000, description="wamit only: WAMIT's length scale ULEN, m; "
                                                                       "null: from the companion .out file, else 1")
    rao_reference_point: HullPoint | None = Field(
        None, description="wamit and capytaine: the point the file's RAOs are about, in the hull frame (x "
                          "forward, y port, z up from the waterline), m; the RAOs are moved to the origin; "
                          "null: from the companion .out file (WAMIT's XBODY, YBODY, ZBODY), else the origin")
