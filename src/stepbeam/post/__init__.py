"""Pictures and reports of results: matplotlib figures, HTML and Markdown reports.

Nothing here computes physics: the figures, the notebook views and the
DataFrames draw `stepbeam.results` and `stepbeam.study` objects, and the
reports write them (`write_report` alone runs the methods, through the front
door, for the ``stepbeam report`` command). matplotlib is an optional extra
(``pip install 'stepbeam[plot]'``), imported only when a figure is drawn; so is
pandas (``pip install 'stepbeam[dataframe]'``), imported only by ``to_dataframe()``.
"""

from .plots import beam_plot, convergence_plot, mode_shapes_plot
from .report import write_design_note, write_report, write_study_report

__all__ = [
    "beam_plot",
    "convergence_plot",
    "mode_shapes_plot",
    "write_design_note",
    "write_report",
    "write_study_report",
]
