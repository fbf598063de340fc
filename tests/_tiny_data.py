"""A tiny but complete set of the five workbooks, written by code (not copied from data/).

One DOF (the knee) with its two muscle groups, one curve row per sex and age group, and one
figure (a leg: foot and shank fixed, the thigh on the knee). Loader and validation tests that
need only the format use it, so a DOF, a row or a number added to the shipped data cannot
break them. The numbers are made up, in bounds, and cite ``made_up``.
"""

from __future__ import annotations

from pathlib import Path

from sass.schema import AGE_GROUPS, SEXES
from sass.write import SheetData, write_workbook

SOURCE_HEADERS = ("key", "authors", "year", "title", "journal", "table_or_figure", "read_from")
SOURCES = SheetData(
    "sources",
    SOURCE_HEADERS,
    [("made_up", "Nobody", "2024", "Test numbers", "none", "none", "")],
)
S = "made_up"

CURVE_HEADERS = (
    "dof", "direction", "sex", "age_group", "shape", "c1_mgh", "c1_sd_mgh", "c2_per_rad",
    "c2_sd_per_rad", "c3_rad", "c3_sd_rad", "c4_rad_s", "c4_sd_rad_s", "c5_rad_s",
    "c5_sd_rad_s", "c6_ratio", "c6_sd_ratio", "measured_lo_deg", "measured_hi_deg", "model",
    "source", "shape_source", "note",
)  # fmt: skip


def curve(direction: str, sex: str, age: str, c1: float) -> tuple:
    return (
        "knee", direction, sex, age, "cosine", c1, 0.2 * c1, 0.9, None, 0.8, None, 10.0,
        None, 5.0, None, 1.5, None, 0.0, 120.0, None, S, None, None,
    )  # fmt: skip


def strength() -> list[SheetData]:
    curves = [
        curve(d, sex, age, c1 * (1.0 if sex == "M" else 0.7) * (1.0 - 0.1 * i))
        for d, c1 in (("flexion", 0.10), ("extension", 0.20))
        for sex in SEXES
        for i, age in enumerate(AGE_GROUPS)
    ]
    return [
        SheetData(
            "dofs",
            ("dof", "positive_motion", "description", "source", "note"),
            [("knee", "flexion", "knee; 0 = straight", S, None)],
        ),
        SheetData(
            "muscle_groups",
            (
                "dof",
                "direction",
                "torque_sign",
                "fatigue_region",
                "model",
                "lateral",
                "source",
                "note",
            ),
            [
                ("knee", "flexion", "+", "knee", "curve", "no", S, None),
                ("knee", "extension", "-", "knee", "curve", "no", S, None),
            ],
        ),
        SheetData("curves", CURVE_HEADERS, curves),
        SheetData(
            "grids",
            (
                "table",
                "dof",
                "direction",
                "sex",
                "age_group",
                "angle_deg",
                "neighbour",
                "neighbour_angle_deg",
                "tau_Nm",
                "sd_Nm",
                "cv_ratio",
                "source",
                "note",
            ),
            [],
        ),
        SheetData(
            "neighbours",
            (
                "dof",
                "direction",
                "neighbour",
                "neighbour_angle_deg",
                "factor_ratio",
                "source",
                "note",
            ),
            [],
        ),
        SheetData(
            "sex_factors",
            ("dof", "direction", "female_to_male_ratio", "source", "note"),
            [("knee", "flexion", 0.7, S, None)],
        ),
        SheetData(
            "age_factors",
            ("dof", "direction", "sex", "age_group", "factor_ratio", "source", "note"),
            [],
        ),
        SheetData(
            "handedness",
            ("dof", "direction", "handedness", "right_ratio", "left_ratio", "source", "note"),
            [],
        ),
        SheetData(
            "passive",
            (
                "dof",
                "term",
                "sign",
                "a0_ratio",
                "ankle_coef_per_deg",
                "knee_coef_per_deg",
                "hip_coef_per_deg",
                "value_Nm",
                "source",
                "note",
            ),
            [],
        ),
        SheetData(
            "paper1990",
            (
                "joint",
                "motion",
                "shoulder_x_deg",
                "shoulder_y_deg",
                "shoulder_z_deg",
                "elbow_y_deg",
                "wrist_x_deg",
                "wrist_y_deg",
                "wrist_z_deg",
                "strength_ftlb",
                "percentile_pct",
                "source",
                "note",
            ),
            [],
        ),
        SOURCES,
    ]


def anthropometry() -> list[SheetData]:
    return [
        SheetData(
            "stature_mass",
            (
                "population",
                "sex",
                "n_n",
                "stature_mean_mm",
                "stature_sd_mm",
                "stature_p5_mm",
                "stature_p50_mm",
                "stature_p95_mm",
                "mass_mean_kg",
                "mass_sd_kg",
                "mass_p5_kg",
                "mass_p50_kg",
                "mass_p95_kg",
                "r_stature_ln_mass_ratio",
                "source",
                "note",
            ),
            [
                ("tiny", "M", 100, 1750, 70, 1635, 1750, 1865, 80, 12, 60, 80, 100, 0.5, S, None),
                ("tiny", "F", 100, 1620, 65, 1513, 1620, 1727, 65, 10, 49, 65, 81, 0.5, S, None),
            ],
        ),
        SheetData(
            "segment_lengths",
            ("measure", "sex", "fraction_ratio", "source", "note"),
            [
                (measure, "any", fraction, S, None)
                for measure, fraction in (
                    ("hip_height", 0.53),
                    ("knee_height", 0.28),
                    ("ankle_height", 0.04),
                    ("foot_length", 0.15),
                )
            ],
        ),
        SheetData(
            "segment_inertia",
            (
                "segment",
                "origin",
                "end",
                "sex",
                "mass_pct",
                "com_pct",
                "length_m",
                "r_sag_pct",
                "r_trans_pct",
                "r_long_pct",
                "source",
                "note",
            ),
            [
                (seg, o, e, sex, m, 44.0, 0.4, 25.0, 25.0, 10.0, S, None)
                for seg, o, e, m in (
                    ("foot", "HEEL", "TTIP", 1.4),
                    ("shank", "KJC", "AJC", 4.5),
                    ("thigh", "HJC", "KJC", 14.0),
                )
                for sex in SEXES
            ],
        ),
        SheetData(
            "rom",
            ("dof", "lower_deg", "upper_deg", "nwb_lower_deg", "nwb_upper_deg", "source", "note"),
            [("knee", 0, 130, None, None, S, None)],
        ),
        SheetData(
            "reference_subjects",
            ("sex", "stature_m", "mass_kg", "source", "note"),
            [("M", 1.74, 73.0, S, None), ("F", 1.73, 62.0, S, None)],
        ),
        SOURCES,
    ]


def fatigue() -> list[SheetData]:
    return [
        SheetData(
            "three_compartment",
            ("region", "sex", "F_per_s", "R_per_s", "r_ratio", "source", "note"),
            [("knee", "any", 0.015, 0.0015, 15, S, None)],
        ),
        SheetData(
            "endurance",
            ("region", "b0_s", "b1_ratio", "r2_ratio", "source", "note"),
            [("general", 21.9, -2.0, 0.8, S, None), ("knee", 19.4, -1.9, 0.8, S, None)],
        ),
        SOURCES,
    ]


def agents() -> list[SheetData]:
    return [
        SheetData(
            "agents",
            (
                "name",
                "sex",
                "percentile_pct",
                "stature_percentile_pct",
                "strength_percentile_pct",
                "age_group",
                "hand",
                "fatigue_ratio",
                "knee_flexion_ratio",
                "knee_extension_ratio",
                "source",
                "note",
            ),
            [
                ("F50", "F", 50, None, None, "18-25", "right", 0, 1, 1, S, None),
                ("M50", "M", 50, None, None, "18-25", "right", 0, 1, 1, S, None),
            ],
        ),
        SOURCES,
    ]


def figures() -> list[SheetData]:
    f = "leg"
    return [
        SheetData(
            "figures",
            ("figure", "description", "end_effector", "seat", "source", "note"),
            [(f, "a leg: foot and shank fixed, the thigh on the knee", "hip", None, S, None)],
        ),
        SheetData(
            "landmarks",
            (
                "figure",
                "landmark",
                "relative_to",
                "measure",
                "axis",
                "scale_ratio",
                "source",
                "note",
            ),
            [
                (f, "hip", "floor", "hip_height", "z", 1, S, None),
                (f, "knee", "floor", "knee_height", "z", 1, S, None),
                (f, "ankle", "floor", "ankle_height", "z", 1, S, None),
                (f, "heel", "floor", "foot_length", "x", -0.25, S, None),
                (f, "toe", "floor", "foot_length", "x", 0.75, S, None),
            ],
        ),
        SheetData(
            "links",
            (
                "figure",
                "joint",
                "parent",
                "strength_dof",
                "side",
                "limbs_n",
                "axis_x_ratio",
                "axis_y_ratio",
                "axis_z_ratio",
                "at",
                "source",
                "note",
            ),
            [(f, "knee", "base", "knee", "none", 2, 0, -1, 0, "knee", S, None)],
        ),
        SheetData(
            "masses",
            ("figure", "joint", "segment", "count_n", "origin", "end", "source", "note"),
            [
                (f, "base", "foot", 2, "heel", "toe", S, None),
                (f, "base", "shank", 2, "knee", "ankle", S, None),
                (f, "knee", "thigh", 2, "hip", "knee", S, None),
            ],
        ),
        SheetData(
            "points",
            ("figure", "point", "joint", "landmark", "source", "note"),
            [(f, "hip", "knee", "hip", S, None)],
        ),
        SOURCES,
    ]


BUILDERS = {
    "strength.xlsx": strength,
    "anthropometry.xlsx": anthropometry,
    "fatigue.xlsx": fatigue,
    "agents.xlsx": agents,
    "figures.xlsx": figures,
}


def write_tiny_data(folder: Path) -> Path:
    """Write the five tiny workbooks into ``folder``; return it."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, build in BUILDERS.items():
        write_workbook(folder / name, build(), [f"Tiny test data: {name}"])
    return folder
