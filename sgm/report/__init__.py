"""Reports: drawings and tables built from a :class:`~sgm.planner.PlanResult` or a
:class:`~sgm.posture.PostureAssessment`.

Reports take results and never re-run physics.
"""

from .paths import path_figure, paths_overlay
from .posture import posture_summary, posture_text, posture_warnings

__all__ = ["path_figure", "paths_overlay", "posture_summary", "posture_text", "posture_warnings"]
