"""Studies built on the methods: convergence tables and comparisons of methods."""

from .compare import Comparison, compare_methods
from .convergence import ConvergenceStudy, convergence_study

__all__ = ["Comparison", "ConvergenceStudy", "compare_methods", "convergence_study"]
