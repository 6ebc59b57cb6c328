"""The beam model: immutable values, no solvers."""

from .beam import Beam, PointMass, Segment, Spring
from .material import STEEL, Material
from .plausibility import beam_warnings, mode_warnings
from .section import Circle, GenericSection, Rectangle, Section, Tube
from .support import CLAMPED, FREE, PINNED, SLIDING, Support, SupportKind, SupportName

__all__ = [
    "CLAMPED",
    "FREE",
    "PINNED",
    "SLIDING",
    "STEEL",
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
    "Tube",
    "beam_warnings",
    "mode_warnings",
]
