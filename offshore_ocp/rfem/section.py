"""Cross-sections and material of a beam discretised by the rigid finite element method.

Section axes: a section lies in the plane of the local axes (e2, e3) of the beam, e1 is
the beam tangent (see :mod:`offshore_ocp.rfem.beam` for how e2, e3 follow from ``up``).

    I_y  second moment of area about e2 (bending in the e1-e3 plane, stiffness E I_y),
    I_z  second moment of area about e3 (bending in the e1-e2 plane, stiffness E I_z),
    J_t  Saint-Venant torsion constant (torsional stiffness G J_t),
    I_p  polar moment of area about e1, I_p = I_y + I_z (rotary inertia density * I_p).

SI units throughout.
"""
from dataclasses import dataclass
from typing import Protocol, runtime_checkable


@runtime_checkable
class Section(Protocol):
    """What the beam needs of a cross-section (all in m^2 or m^4)."""

    @property
    def A(self) -> float: ...

    @property
    def I_y(self) -> float: ...

    @property
    def I_z(self) -> float: ...

    @property
    def J_t(self) -> float: ...

    @property
    def I_p(self) -> float: ...


@dataclass(frozen=True)
class BoxSection:
    """Rectangular tube: outer ``width`` along e2, outer ``height`` along e3, uniform ``wall``.

    Area and second moments are exact (outer minus inner rectangle), valid for thin and
    thick walls. The torsion constant is Bredt's thin-walled closed-section formula

        J_t = 4 A_m^2 t / p_m,   A_m = (b - t)(h - t),   p_m = 2 [(b - t) + (h - t)],

    with A_m the area enclosed by the wall's mid-line and p_m its length. It is the
    standard engineering value for closed thin-walled tubes, accurate for t << b, h
    (the 0.8 m x 0.8 m x 20 mm reference box has t/b = 0.025).
    """

    width: float
    height: float
    wall: float

    def __post_init__(self):
        if min(self.width, self.height, self.wall) <= 0.0:
            raise ValueError("BoxSection: width, height and wall must be positive")
        if 2.0 * self.wall >= min(self.width, self.height):
            raise ValueError("BoxSection: wall must be less than half the smaller outer side "
                             "(use a solid section otherwise)")

    @property
    def _inner(self):
        return self.width - 2.0 * self.wall, self.height - 2.0 * self.wall

    @property
    def A(self):
        bi, hi = self._inner
        return self.width * self.height - bi * hi

    @property
    def I_y(self):
        """About e2 (height measured along e3): (b h^3 - b_i h_i^3) / 12."""
        bi, hi = self._inner
        return (self.width * self.height ** 3 - bi * hi ** 3) / 12.0

    @property
    def I_z(self):
        """About e3 (width measured along e2): (h b^3 - h_i b_i^3) / 12."""
        bi, hi = self._inner
        return (self.height * self.width ** 3 - hi * bi ** 3) / 12.0

    @property
    def J_t(self):
        """Bredt: 4 A_m^2 t / p_m (mid-line enclosed area A_m, mid-line perimeter p_m)."""
        t = self.wall
        a_m = (self.width - t) * (self.height - t)
        p_m = 2.0 * ((self.width - t) + (self.height - t))
        return 4.0 * a_m ** 2 * t / p_m

    @property
    def I_p(self):
        """Polar moment about the centroid, I_y + I_z (exact for any section)."""
        return self.I_y + self.I_z


@dataclass(frozen=True)
class GenericSection:
    """A section given by its constants directly (e.g. from a handbook or a FE section tool)."""

    A: float
    I_y: float
    I_z: float
    J_t: float
    I_p: float = None

    def __post_init__(self):
        if self.I_p is None:
            object.__setattr__(self, "I_p", self.I_y + self.I_z)
        if min(self.A, self.I_y, self.I_z, self.J_t, self.I_p) <= 0.0:
            raise ValueError("GenericSection: all constants must be positive")


@dataclass(frozen=True)
class Material:
    """Linear elastic isotropic material: Young's modulus E, shear modulus G (Pa),
    density (kg/m^3) and the modal damping ratio used to set the stiffness-proportional
    damping of the beam (see ``RfeChain.set_rayleigh_damping``)."""

    E: float
    G: float
    density: float
    damping_ratio: float = 0.0

    def __post_init__(self):
        if min(self.E, self.G, self.density) <= 0.0:
            raise ValueError("Material: E, G and density must be positive")
        if self.damping_ratio < 0.0:
            raise ValueError("Material: damping_ratio must be >= 0")
