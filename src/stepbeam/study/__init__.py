"""Studies built on the methods: convergence tables and comparisons of methods."""

from .convergence import ConvergenceStudy, convergence_study

__all__ = ["ConvergenceStudy", "convergence_study"]
