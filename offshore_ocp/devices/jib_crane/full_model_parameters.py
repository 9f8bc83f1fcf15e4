"""Data of the jib crane's full model (Table 10.1) beyond the simplified model's, and its
problem-file form (the ``full_model:`` block)."""
from dataclasses import dataclass, replace

import numpy as np

from ...rfem.section import BoxSection, Material

DRIVE_NAMES = ("slewing", "luffing", "drum", "gamma", "theta")     # coordinate order (10.44)


@dataclass(frozen=True)
class DriveSpring:
    """A drive's parallel spring (N m/rad) and damper (N m s/rad)."""

    stiffness: float
    damping: float

    def scaled(self, factor):
        """Stiffness x factor, damping x sqrt(factor) (the damping ratio kept)."""
        return DriveSpring(self.stiffness * factor, self.damping * np.sqrt(factor))


@dataclass(frozen=True)
class FlexibleJibParameters:
    """Data of the full model beyond the simplified model's :class:`JibCraneParameters`.

    SI units; the field names map onto the problem file's ``full_model:`` block (see
    :meth:`from_dict`). Drive springs: 2e9 N m/rad for slewing, luffing and the element's
    two angles, 2e8 N m/rad for the drum; the dampers are critical for the inertia each
    drive moves (slewing 1.9e5 kg m^2 and luffing 3.7e5 kg m^2 about the jib foot, the
    element 4.2e3 kg m^2 about G, the drum J_B + m_L r_B^2 = 2.7e3 kg m^2). On the
    optimised drive functions the errors stay below 0.1 % of the commanded angles (theta, gamma
    3.2e-4, the binding ones; tests and benchmark measure them).
    """

    modes: int = 4                                   # m: m/2 per bending plane
    section: BoxSection = BoxSection(0.6, 0.6, 0.016)  # width along e2, height along e3
    material: Material = Material(2.1e11, 8.1e10, 7850.0, 0.02)  # damping_ratio: jib modes
    element_mass: float = 500.0                      # m_E, kg
    element_inertia: float = None                    # about its centre, transverse; None: m L_D^2/12
    element_com: float = 0.5                         # centre of mass from G, fraction of L_D
    drum_inertia: float = 200.0                      # J_B, kg m^2
    pedestal_mass: float = 0.0                       # rigid on the deck (reactions only), kg
    pedestal_com: tuple = None                       # deck axes, m; None: half the foot height
    slewing: DriveSpring = DriveSpring(2.0e9, 3.9e7)
    luffing: DriveSpring = DriveSpring(2.0e9, 5.4e7)
    drum: DriveSpring = DriveSpring(2.0e8, 1.5e6)
    theta: DriveSpring = DriveSpring(2.0e9, 5.8e6)
    gamma: DriveSpring = DriveSpring(2.0e9, 5.8e6)
    time_step: float = 0.0025                        # Newmark step, s

    def __post_init__(self):
        if self.modes < 2 or self.modes % 2:
            raise ValueError("FlexibleJibParameters.modes: an even number >= 2 (m/2 per plane)")
        if self.element_mass <= 0 or self.drum_inertia <= 0:
            raise ValueError("FlexibleJibParameters: element_mass and drum_inertia must be positive")

    def stiffened(self, factor):
        """Jib E and every drive stiffness x factor (dampers keep their damping ratios)."""
        m = self.material
        return replace(self, material=Material(m.E * factor, m.G * factor, m.density, m.damping_ratio),
                       **{n: getattr(self, n).scaled(factor) for n in DRIVE_NAMES})

    @classmethod
    def from_dict(cls, d):
        """From a ``full_model:`` mapping (or a pydantic model / namespace of one):

            modes: 4
            section: {width: 0.6, height: 0.6, wall: 0.016}             # m
            material: {E: 2.1e11, G: 8.1e10, density: 7850.0, damping_ratio: 0.02}
            element: {mass: 500.0, inertia: null, com_fraction: 0.5}   # kg, kg m^2, -
            drum_inertia: 200.0                                         # kg m^2
            pedestal: {mass: 0.0, com: null}                            # kg, m (deck axes)
            drives:                                                     # N m/rad, N m s/rad
              slewing: {stiffness: 2.0e9, damping: 3.9e7}
              luffing: {stiffness: 2.0e9, damping: 5.4e7}
              drum:    {stiffness: 2.0e8, damping: 1.5e6}
              theta:   {stiffness: 2.0e9, damping: 5.8e6}
              gamma:   {stiffness: 2.0e9, damping: 5.8e6}
            time_step_s: 0.0025

        Every key is optional (defaults above)."""
        d = _plain(d)
        unknown = set(d) - {"modes", "section", "material", "element", "drum_inertia", "pedestal",
                            "drives", "time_step_s"}
        if unknown:
            raise ValueError(f"full_model: unknown key(s) {sorted(unknown)}")
        base = cls()
        kw = {}
        if "modes" in d:
            kw["modes"] = int(d["modes"])
        if "section" in d:
            s = d["section"]
            kw["section"] = BoxSection(s["width"], s["height"], s["wall"])
        if "material" in d:
            m = d["material"]
            dm = base.material
            kw["material"] = Material(m.get("E", dm.E), m.get("G", dm.G), m.get("density", dm.density),
                                      m.get("damping_ratio", dm.damping_ratio))
        e = d.get("element", {}) or {}
        if "mass" in e:
            kw["element_mass"] = float(e["mass"])
        if e.get("inertia") is not None:
            kw["element_inertia"] = float(e["inertia"])
        if "com_fraction" in e:
            kw["element_com"] = float(e["com_fraction"])
        if "drum_inertia" in d:
            kw["drum_inertia"] = float(d["drum_inertia"])
        p = d.get("pedestal", {}) or {}
        if "mass" in p:
            kw["pedestal_mass"] = float(p["mass"])
        if p.get("com") is not None:
            kw["pedestal_com"] = tuple(p["com"])
        for name, spec in (d.get("drives", {}) or {}).items():
            if name not in DRIVE_NAMES:
                raise ValueError(f"full_model.drives: unknown drive {name!r} (expected {DRIVE_NAMES})")
            old = getattr(base, name)
            kw[name] = DriveSpring(float(spec.get("stiffness", old.stiffness)),
                                   float(spec.get("damping", old.damping)))
        if "time_step_s" in d:
            kw["time_step"] = float(d["time_step_s"])
        return cls(**kw)

    def to_dict(self):
        s, m = self.section, self.material
        return {"modes": self.modes,
                "section": {"width": s.width, "height": s.height, "wall": s.wall},
                "material": {"E": m.E, "G": m.G, "density": m.density, "damping_ratio": m.damping_ratio},
                "element": {"mass": self.element_mass, "inertia": self.element_inertia,
                            "com_fraction": self.element_com},
                "drum_inertia": self.drum_inertia,
                "pedestal": {"mass": self.pedestal_mass,
                             "com": None if self.pedestal_com is None else list(self.pedestal_com)},
                "drives": {n: {"stiffness": getattr(self, n).stiffness, "damping": getattr(self, n).damping}
                           for n in DRIVE_NAMES},
                "time_step_s": self.time_step}


def _plain(d):
    """A plain dict from a mapping, a pydantic model or a namespace (nested too)."""
    if hasattr(d, "model_dump"):
        d = d.model_dump()
    elif not isinstance(d, dict):
        if not hasattr(d, "__dict__"):
            raise TypeError(f"full_model: expected a mapping, got {type(d).__name__}")
        d = vars(d)
    return {k: (_plain(v) if isinstance(v, dict) or hasattr(v, "model_dump")
                or type(v).__name__ == "SimpleNamespace" else v) for k, v in d.items()}


