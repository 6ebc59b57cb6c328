"""stepbeam: natural frequencies, mode shapes and buckling loads of stepped beams.

Three methods behind one front door, `modal_analysis`:

- ``"rmb"``   the rigid multibody method of Salinic & Nikolic (2013): Routh's
  equimomental particles on rigid massless beams with spring-loaded joints;
- ``"exact"`` the transcendental solution (exact dynamic stiffness, Wittrick-Williams);
- ``"fem"``   cubic Hermite finite elements.

>>> from stepbeam import modal_analysis, paper_beam
>>> modal_analysis(paper_beam(), "rmb", n_modes=3, divisions=3).lam.round(5).tolist()
[2.51005, 4.44468, 5.81793]
"""

from .analysis import METHODS, buckling_analysis, method_options, modal_analysis
from .beamfile import (
    beam_from_dict,
    beam_to_dict,
    beam_to_toml,
    load_beam,
    load_beam_file,
    paper_beam,
)
from .errors import AccuracyWarning, BeamError, PlausibilityWarning, SolverError, UnstableError
from .model import (
    CLAMPED,
    FREE,
    PINNED,
    SLIDING,
    STEEL,
    Beam,
    Circle,
    GenericSection,
    Material,
    PointMass,
    Rectangle,
    Segment,
    Spring,
    Support,
    Tube,
)
from .results import BucklingResult, ModalResult, ModeShape, SolverInfo

__version__ = "0.1.0"

__all__ = [
    "CLAMPED",
    "FREE",
    "METHODS",
    "PINNED",
    "SLIDING",
    "STEEL",
    "AccuracyWarning",
    "Beam",
    "BeamError",
    "BucklingResult",
    "PlausibilityWarning",
    "Circle",
    "GenericSection",
    "Material",
    "ModalResult",
    "ModeShape",
    "PointMass",
    "Rectangle",
    "Segment",
    "SolverError",
    "SolverInfo",
    "Spring",
    "Support",
    "Tube",
    "UnstableError",
    "__version__",
    "beam_from_dict",
    "beam_to_dict",
    "beam_to_toml",
    "buckling_analysis",
    "load_beam_file",
    "load_beam",
    "method_options",
    "modal_analysis",
    "paper_beam",
]
