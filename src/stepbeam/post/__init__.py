"""Pictures and reports of results: matplotlib figures, HTML and Markdown reports.

Nothing here computes physics: the figures draw `stepbeam.results` and
`stepbeam.study` objects, and the report runs the methods through the front
door. matplotlib is an optional extra (``pip install 'stepbeam[plot]'``),
imported only when a figure is drawn.
"""

from .plots import beam_plot, convergence_plot, mode_shapes_plot

__all__ = ["beam_plot", "convergence_plot", "mode_shapes_plot"]
