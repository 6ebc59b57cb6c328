"""The beam model: immutable values, no solvers."""

from .beam import THEORIES, Beam, PointMass, Segment, Spring, Theory
from .material import STEEL, Material
from .plausibility import beam_warnings, mode_warnings
from .section import Circle, GenericSection, Rectangle, Section, Tube, shear_factor
from .support import CLAMPED, FREE, PINNED, SLIDING, Support, SupportKind, SupportName

__all__ = [
    "CLAMPED",
    "FREE",
    "PINNED",
    "SLIDING",
    "STEEL",
    "THEORIES",
    "Beam",
    "Circle",
    "GenericSection",
    "Material",
    "PointMass",
    "Rectangle",
    "Section",
    "Segment",
    "Spring",
    "Support",
    "SupportKind",
    "SupportName",
    "Theory",
    "Tube",
    "beam_warnings",
    "mode_warnings",
    "shear_factor",
]
