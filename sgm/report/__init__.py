"""Reports of plans: figures and tables built from a :class:`~sgm.planner.PlanResult`.

Reports take results and never re-run physics.
"""

from .paths import path_figure, paths_overlay

__all__ = ["path_figure", "paths_overlay"]
