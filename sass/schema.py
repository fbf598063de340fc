"""What each workbook must contain: its sheets, their columns, units and bounds.

The schema is data, like the workbooks: one :class:`Sheet` per table, with each column's
quantity kind (which fixes the units its header may carry) and its bounds. Cross-sheet rules
(a DOF has two muscle groups, a source key exists) live in :mod:`sass.validate`.
"""

from __future__ import annotations

from dataclasses import dataclass

SEXES = ("M", "F")
AGE_GROUPS = ("18-25", "55-65", ">65")
HANDS = ("right", "left")


@dataclass(frozen=True)
class Column:
    """One column of a sheet.

    ``kind`` is a quantity kind of :data:`sass.units.UNITS`, or ``"text"``. ``required`` says
    the column must exist; ``blank`` that its cells may be empty.
    """

    name: str
    kind: str = "text"
    required: bool = True
    blank: bool = False
    positive: bool = False
    nonnegative: bool = False
    choices: tuple[str, ...] | None = None
    lo: float | None = None
    hi: float | None = None


def text(name: str, *, choices: tuple[str, ...] | None = None, **kw) -> Column:
    return Column(name, "text", choices=choices, **kw)


def num(name: str, kind: str, **kw) -> Column:
    return Column(name, kind, **kw)


SOURCE = text("source")
NOTE = text("note", required=False, blank=True)


@dataclass(frozen=True)
class Sheet:
    name: str
    columns: tuple[Column, ...]
    sourced: bool = True  # every data row names a source key

    def column(self, name: str) -> Column:
        return next(c for c in self.columns if c.name == name)


SOURCES = Sheet(
    "sources",
    (
        text("key"),
        text("authors"),
        text("year"),
        text("title"),
        text("journal"),
        text("table_or_figure"),
        text("read_from", required=False, blank=True),
    ),
    sourced=False,
)

STRENGTH = (
    Sheet("dofs", (text("dof"), text("positive_motion"), text("description"), SOURCE, NOTE)),
    Sheet(
        "muscle_groups",
        (
            text("dof"),
            text("direction"),
            text("torque_sign", choices=("+", "-")),
            text("fatigue_region"),
            text("model"),
            text("lateral", choices=("yes", "no")),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "curves",
        (
            text("dof"),
            text("direction"),
            text("sex", choices=(*SEXES, "any")),
            text("age_group", choices=(*AGE_GROUPS, "any")),
            text("shape", choices=("cosine", "gaussian")),
            num("c1", "mgh", positive=True),
            num("c1_sd", "mgh", nonnegative=True),
            num("c2", "inverse_angle", positive=True),
            num("c2_sd", "inverse_angle", nonnegative=True, required=False, blank=True),
            num("c3", "angle"),
            num("c3_sd", "angle", nonnegative=True, required=False, blank=True),
            num("c4", "angular_velocity", positive=True),
            num("c4_sd", "angular_velocity", nonnegative=True, required=False, blank=True),
            num("c5", "angular_velocity", positive=True),
            num("c5_sd", "angular_velocity", nonnegative=True, required=False, blank=True),
            num("c6", "ratio", nonnegative=True),
            num("c6_sd", "ratio", nonnegative=True, required=False, blank=True),
            num("measured_lo", "angle", required=False, blank=True),
            num("measured_hi", "angle", required=False, blank=True),
            text("model", required=False, blank=True),
            SOURCE,
            text("shape_source", required=False, blank=True),
            NOTE,
        ),
    ),
    Sheet(
        "grids",
        (
            text("table"),
            text("dof"),
            text("direction"),
            text("sex", choices=(*SEXES, "any")),
            text("age_group", choices=(*AGE_GROUPS, "any")),
            num("angle", "angle"),
            text("neighbour", blank=True),
            num("neighbour_angle", "angle", blank=True),
            num("tau", "torque", positive=True),
            num("sd", "torque", blank=True, nonnegative=True),
            num("cv", "ratio", blank=True, nonnegative=True, required=False),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "neighbours",
        (
            text("dof"),
            text("direction"),
            text("neighbour"),
            num("neighbour_angle", "angle"),
            num("factor", "ratio", positive=True),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "sex_factors",
        (
            text("dof"),
            text("direction"),
            num("female_to_male", "ratio", positive=True),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "age_factors",
        (
            text("dof"),
            text("direction"),
            text("sex", choices=SEXES),
            text("age_group", choices=AGE_GROUPS),
            num("factor", "ratio", positive=True),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "handedness",
        (
            text("dof"),
            text("direction"),
            text("handedness", choices=HANDS),
            num("right", "ratio", positive=True),
            num("left", "ratio", positive=True),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "passive",
        (
            text("dof"),
            text("term", choices=("exp", "const")),
            text("sign", choices=("+", "-")),
            num("a0", "ratio", blank=True),
            num("ankle_coef", "inverse_angle", blank=True),
            num("knee_coef", "inverse_angle", blank=True),
            num("hip_coef", "inverse_angle", blank=True),
            num("value", "torque", blank=True),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "paper1990",
        (
            text("joint"),
            text("motion"),
            num("shoulder_x", "angle", blank=True),
            num("shoulder_y", "angle", blank=True),
            num("shoulder_z", "angle", blank=True),
            num("elbow_y", "angle", blank=True),
            num("wrist_x", "angle", blank=True),
            num("wrist_y", "angle", blank=True),
            num("wrist_z", "angle", blank=True),
            num("strength", "torque", positive=True),
            num("percentile", "percent", lo=0, hi=100),
            SOURCE,
            NOTE,
        ),
    ),
    SOURCES,
)

ANTHROPOMETRY = (
    Sheet(
        "stature_mass",
        (
            text("population"),
            text("sex", choices=SEXES),
            num("n", "count", positive=True),
            num("stature_mean", "length", positive=True, lo=0.5, hi=2.6),
            num("stature_sd", "length", positive=True, hi=0.5),
            num("stature_p5", "length", positive=True, lo=0.5, hi=2.6),
            num("stature_p50", "length", positive=True, lo=0.5, hi=2.6),
            num("stature_p95", "length", positive=True, lo=0.5, hi=2.6),
            num("mass_mean", "mass", positive=True, lo=10.0, hi=300.0),
            num("mass_sd", "mass", positive=True, hi=100.0),
            num("mass_p5", "mass", positive=True, lo=10.0, hi=300.0),
            num("mass_p50", "mass", positive=True, lo=10.0, hi=300.0),
            num("mass_p95", "mass", positive=True, lo=10.0, hi=300.0),
            num("r_stature_ln_mass", "ratio", required=False, blank=True, lo=-1.0, hi=1.0),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "segment_lengths",
        (
            text("measure"),
            text("sex", choices=(*SEXES, "any")),
            num("fraction", "ratio", positive=True, hi=1.0),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "segment_inertia",
        (
            text("segment"),
            text("origin"),
            text("end"),
            text("sex", choices=SEXES),
            num("mass", "percent", positive=True, hi=100),
            num("com", "percent", nonnegative=True, hi=100),
            num("length", "length", positive=True),
            num("r_sag", "percent", positive=True, hi=100),
            num("r_trans", "percent", positive=True, hi=100),
            num("r_long", "percent", positive=True, hi=100),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "rom",
        (
            text("dof"),
            num("lower", "angle"),
            num("upper", "angle"),
            num("nwb_lower", "angle", required=False, blank=True),
            num("nwb_upper", "angle", required=False, blank=True),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "reference_subjects",
        (
            text("sex", choices=SEXES),
            num("stature", "length", positive=True, lo=0.5, hi=2.6),
            num("mass", "mass", positive=True, lo=10.0, hi=300.0),
            SOURCE,
            NOTE,
        ),
    ),
    SOURCES,
)

FATIGUE = (
    Sheet(
        "three_compartment",
        (
            text("region"),
            text("sex", choices=(*SEXES, "any")),
            num("F", "rate", positive=True),
            num("R", "rate", positive=True),
            num("r", "ratio", positive=True, blank=True),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "endurance",
        (
            text("region"),
            num("b0", "time", positive=True),
            num("b1", "ratio"),
            num("r2", "ratio", lo=0, hi=1),
            SOURCE,
            NOTE,
        ),
    ),
    SOURCES,
)

AGENTS = (
    Sheet(
        "agents",
        (
            text("name"),
            text("sex", choices=SEXES),
            num("percentile", "percent"),
            num("stature_percentile", "percent", required=False, blank=True),
            num("strength_percentile", "percent", required=False, blank=True),
            text("age_group", choices=AGE_GROUPS),
            text("hand", choices=HANDS),
            num("fatigue", "ratio", lo=0, hi=1),
            SOURCE,
            NOTE,
        ),
    ),
    SOURCES,
)

FIGURES = (
    Sheet(
        "figures",
        (
            text("figure"),
            text("description"),
            text("end_effector"),
            text("seat", blank=True),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "landmarks",
        (
            text("figure"),
            text("landmark"),
            text("relative_to"),
            text("measure"),
            text("axis", choices=("x", "y", "z")),
            num("scale", "ratio"),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "links",
        (
            text("figure"),
            text("joint"),
            text("parent"),
            text("strength_dof"),
            text("side", choices=("right", "left", "none")),
            num("limbs", "count", positive=True),
            num("axis_x", "ratio"),
            num("axis_y", "ratio"),
            num("axis_z", "ratio"),
            text("at"),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "masses",
        (
            text("figure"),
            text("joint"),
            text("segment"),
            num("count", "count", positive=True),
            text("origin"),
            text("end"),
            SOURCE,
            NOTE,
        ),
    ),
    Sheet(
        "points",
        (text("figure"), text("point"), text("joint"), text("landmark"), SOURCE, NOTE),
    ),
    SOURCES,
)

#: Workbook file name to its sheets. Every shipped data set has exactly these four files.
WORKBOOKS: dict[str, tuple[Sheet, ...]] = {
    "strength.xlsx": STRENGTH,
    "anthropometry.xlsx": ANTHROPOMETRY,
    "fatigue.xlsx": FATIGUE,
    "agents.xlsx": AGENTS,
    "figures.xlsx": FIGURES,
}
