"""fatigue.xlsx: three-compartment (3CC-r) fatigue parameters and endurance-time models.

Where the numbers come from (``docs/data-sources.md``): the 3CC equations §2.1
(xia_freylaw2008); joint-specific F and R §2.2 (freylaw2012); the rest multiplier r and the
sex- and muscle-group-specific rows §2.4 (looft2018, rakshit2021); the endurance-time power
models §2.3 (freylaw_avin2010, Table 2).
"""

from __future__ import annotations

import common  # noqa: F401  (first: it puts the repository root on sys.path for sass)

from sass.write import SheetData


def three_compartment_sheet() -> SheetData:
    """F and R [1/s] and the rest multiplier r by fatigue region and sex."""
    tc = [
        ("ankle", "any", 0.00589, 0.00058, 15, "freylaw2012", "r = 15 from looft2018"),
        ("knee", "any", 0.01500, 0.00149, 15, "freylaw2012", "r = 15 from looft2018"),
        ("trunk", "any", 0.00755, 0.00075, 15, "freylaw2012", "r = 15 from looft2018"),
        ("shoulder", "any", 0.01820, 0.00168, 15, "freylaw2012", "r = 15 from looft2018"),
        ("elbow", "any", 0.00912, 0.00094, 15, "freylaw2012", "r = 15 from looft2018"),
        ("hand", "any", 0.00980, 0.00064, 30, "freylaw2012", "r = 30 for hand/grip (looft2018)"),
        ("ankle_dorsiflexors", "F", 0.00746, 0.00081, 4.97, "rakshit2021", ""),
        ("ankle_dorsiflexors", "M", 0.00725, 0.00096, 10.36, "rakshit2021", ""),
        ("ankle_dorsiflexors", "any", 0.00828, 0.00204, 7.07, "rakshit2021", "pooled"),
        (
            "ankle_plantarflexors",
            "F",
            0.00702,
            0.00098,
            None,
            "rakshit2021",
            "no r in the source row: r of the 3CC-r default (15, looft2018) applies",
        ),
        ("ankle_plantarflexors", "M", 0.00683, 0.00093, None, "rakshit2021", "no r: 15 applies"),
        ("ankle_plantarflexors", "any", 0.00695, 0.00096, None, "rakshit2021", "pooled"),
        ("elbow_extensors", "F", 0.01874, 0.00206, 21.22, "rakshit2021", ""),
        ("elbow_extensors", "M", 0.01269, 0.00085, 30.21, "rakshit2021", ""),
        ("elbow_extensors", "any", 0.01559, 0.00125, 25.52, "rakshit2021", "pooled"),
        ("elbow_flexors", "F", 0.00965, 0.00197, 6.22, "rakshit2021", ""),
        ("elbow_flexors", "M", 0.01302, 0.00188, 8.99, "rakshit2021", ""),
        ("knee_extensors", "F", 0.01407, 0.00185, 6.32, "rakshit2021", ""),
        ("knee_extensors", "M", 0.01420, 0.00153, 10.96, "rakshit2021", ""),
        ("hand_grip", "F", 0.01159, 0.00217, 7.39, "rakshit2021", ""),
        ("hand_grip", "M", 0.01238, 0.00178, 8.00, "rakshit2021", ""),
        ("hand_grip", "any", 0.01235, 0.00135, 12.51, "rakshit2021", "pooled"),
    ]
    return SheetData(
        "three_compartment",
        ["region", "sex", "F_per_s", "R_per_s", "r_ratio", "source", "note"],
        tc,
    )


def endurance_sheet() -> SheetData:
    """Endurance time ET = b0 * f^b1 by region (freylaw_avin2010 Table 2)."""
    et = [
        ("general", 21.92, -1.98, 0.814),
        ("ankle", 34.71, -2.06, 0.884),
        ("trunk", 22.69, -2.27, 0.885),
        ("elbow", 17.98, -2.21, 0.915),
        ("hand", 33.55, -1.61, 0.748),
        ("knee", 19.38, -1.88, 0.789),
        ("shoulder", 14.86, -1.83, 0.897),
    ]
    return SheetData(
        "endurance",
        ["region", "b0_s", "b1_ratio", "r2_ratio", "source", "note"],
        [(*r, "freylaw_avin2010", "ET = b0 * f^b1, f = fraction of MVC") for r in et],
    )


def fatigue_workbook() -> list[SheetData]:
    return [three_compartment_sheet(), endurance_sheet()]


README_FATIGUE = [
    "fatigue.xlsx: three-compartment (3CC-r) muscle fatigue parameters and endurance-time models",
    "",
    "three_compartment: F and R [1/s] and the rest multiplier r of the model of Xia & Frey-Law "
    "2008 (xia_freylaw2008) (dMA/dt = C - F*MA, dMR/dt = -C + R*MF, dMF/dt = F*MA - R*MF; recovery r*R during "
    "rest, Looft 2018). region is the fatigue_region of strength.xlsx muscle_groups; a row for "
    "the agent's sex is used before an 'any' row; an empty r means 15 (looft2018).",
    "The pooled ('any') rows of rakshit2021 for knee_extensors and elbow_flexors are not "
    "shipped: the knee row (0.00825, 0.00076, 14.85) equals the myosuite 'Shoulder' entry, a "
    "known transcription error, and the elbow-flexor row lies above both sexes' values; the "
    "sex-specific rows of both serve every agent.",
    "endurance: ET = b0 * f^b1 [s] at a sustained fraction f of MVC (Frey-Law & Avin 2010), for "
    "checks of the 3CC parameters.",
]
