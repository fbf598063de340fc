"""SASS: the Spreadsheet Anthropometry Scaling System.

Strength tables, anthropometry and fatigue parameters live in xlsx workbooks that users edit;
this package validates them, scales them to agents and answers τmax(q) queries, vectorised over
populations.
"""

from .agent import (
    Agent,
    Strength,
    agent_from_spec,
    make_agent,
    percent_capable,
    sample_population,
    stack,
)
from .database import Database, MuscleGroup, load_database
from .errors import (
    AgentSpecError,
    Problem,
    RangeWarning,
    SassError,
    UnknownNameError,
    WorkbookError,
)
from .paths import default_data_dir

__all__ = [
    "Agent",
    "AgentSpecError",
    "Database",
    "MuscleGroup",
    "Problem",
    "RangeWarning",
    "SassError",
    "Strength",
    "UnknownNameError",
    "WorkbookError",
    "agent_from_spec",
    "default_data_dir",
    "load_database",
    "make_agent",
    "percent_capable",
    "sample_population",
    "stack",
]
