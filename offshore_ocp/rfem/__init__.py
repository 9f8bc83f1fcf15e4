"""Rigid finite element method (RFEM), section 10.2.1: flexible beams as chains of rigid
finite elements (RFEs) joined by spring-damping elements (SDEs), linear small-displacement
form (numpy). Used for full-model verification of the simplified models."""
from .beam import DOF_NAMES, GRAVITY, RIGID_SHEAR_FACTOR, RfeChain, section_axes, skew
from .section import BoxSection, GenericSection, Material, Section

__all__ = ["RfeChain", "BoxSection", "GenericSection", "Material", "Section",
           "section_axes", "skew", "DOF_NAMES", "GRAVITY", "RIGID_SHEAR_FACTOR"]
