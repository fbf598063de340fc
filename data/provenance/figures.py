"""figures.xlsx: the body figures (topology, landmarks, masses and points), as data.

Where the numbers come from: the landmarks are ANSUR II measures as fractions of stature
(ansur2012, ``docs/data-sources.md`` §3.3) and de Leva 1996 segment lengths (deleva1996, §3.1);
segment masses are de Leva's (Table 4); the figures are those of Lee et al. 1990 (lee1990).
Placements that no source gives are labelled modelling choices, each with its reason.
"""

from __future__ import annotations

from common import MC  # first: it puts the repository root on sys.path for sass

from sass.write import SheetData


class FigureParts:
    """The rows of the landmarks, links, masses and points sheets, added body part by body part."""

    def __init__(self):
        self.landmarks = []  # (figure, landmark, relative_to, measure, axis, scale, source, note)
        self.links = []  # (figure, joint, parent, strength_dof, side, limbs, ax, ay, az, at, src, note)
        self.masses = []  # (figure, joint, segment, count, origin, end, source, note)
        self.points = []  # (figure, point, joint, landmark, source, note)

    def mark(self, fig, name, rel, measure, axis, scale, source="ansur2012", note=""):
        self.landmarks.append((fig, name, rel, measure, axis, scale, source, note))

    def body_landmarks(self, fig):
        self.mark(fig, "ankle", "floor", "lateral_malleolus_height", "z", 1, note="ankle joint")
        self.mark(fig, "knee", "floor", "knee_height", "z", 1, note="lateral femoral epicondyle")
        self.mark(
            fig,
            "hip",
            "floor",
            "trochanterion_height",
            "z",
            1,
            MC,
            "hip joint centre taken at trochanterion height (ANSUR II)",
        )
        self.mark(
            fig,
            "omph",
            "hip",
            "deleva:lower_trunk",
            "z",
            1,
            "deleva1996",
            "lumbar joint at the omphalion, top of de Leva's lower trunk (modelling choice)",
        )
        self.mark(fig, "xyph", "omph", "deleva:mid_trunk", "z", 1, "deleva1996")
        self.mark(fig, "supr", "xyph", "deleva:upper_trunk", "z", 1, "deleva1996")
        self.mark(fig, "vertex", "floor", "stature", "z", 1, "ansur2012")
        self.mark(fig, "cerv", "vertex", "deleva:head_cerv", "z", -1, "deleva1996")
        self.mark(
            fig,
            "seat",
            "vertex",
            "sitting_height",
            "z",
            -1,
            MC,
            "ischial seat contact: sitting height below the vertex (ANSUR II)",
        )
        self.mark(
            fig,
            "heel",
            "floor",
            "ansur_foot_length",
            "x",
            -0.25,
            MC,
            "ankle above the foot at 25 % of foot length from the heel (no source read)",
        )
        self.mark(fig, "toe", "floor", "ansur_foot_length", "x", 0.75, MC, "heel + foot length")
        self.mark(
            fig,
            "shoulder_h",
            "floor",
            "acromial_height",
            "z",
            1,
            MC,
            "shoulder joint taken at acromial height",
        )
        for side, sgn in (("r", -0.5), ("l", 0.5)):
            self.mark(fig, f"shoulder_{side}", "shoulder_h", "biacromial_breadth", "y", sgn)
            self.mark(fig, f"elbow_{side}", f"shoulder_{side}", "acromion_radiale", "z", -1)
            self.mark(fig, f"wrist_{side}", f"elbow_{side}", "radiale_stylion", "z", -1)
            self.mark(
                fig,
                f"grip_{side}",
                f"wrist_{side}",
                "deleva:hand",
                "z",
                -1,
                "deleva1996",
                "grip at the 3rd metacarpale (de Leva hand WJC-MET3)",
            )

    def legs_trunk(self, fig):
        self.links.extend(
            [
                (
                    fig,
                    "ankle",
                    "base",
                    "ankle",
                    "none",
                    2,
                    0,
                    1,
                    0,
                    "ankle",
                    "anderson2007",
                    "both legs as one sagittal leg: strength x2; + = dorsiflexion",
                ),
                (
                    fig,
                    "knee",
                    "ankle",
                    "knee",
                    "none",
                    2,
                    0,
                    -1,
                    0,
                    "knee",
                    "anderson2007",
                    "+ = flexion: the thigh tilts back on the shank",
                ),
                (
                    fig,
                    "hip",
                    "knee",
                    "hip",
                    "none",
                    2,
                    0,
                    1,
                    0,
                    "hip",
                    "anderson2007",
                    "+ = flexion: the pelvis tilts forward on the thigh",
                ),
                (
                    fig,
                    "lumbar",
                    "hip",
                    "lumbar",
                    "none",
                    1,
                    0,
                    1,
                    0,
                    "omph",
                    "gymnast_rbdl",
                    "+ = flexion",
                ),
            ]
        )
        self.masses.extend(
            [
                (fig, "base", "foot", 2, "heel", "toe", "deleva1996", "both feet"),
                (fig, "ankle", "shank", 2, "knee", "ankle", "deleva1996", "both shanks"),
                (fig, "knee", "thigh", 2, "hip", "knee", "deleva1996", "both thighs"),
                (fig, "hip", "lower_trunk", 1, "omph", "hip", "deleva1996", ""),
                (fig, "lumbar", "mid_trunk", 1, "xyph", "omph", "deleva1996", ""),
                (fig, "lumbar", "upper_trunk", 1, "supr", "xyph", "deleva1996", ""),
                (fig, "lumbar", "head_cerv", 1, "vertex", "cerv", "deleva1996", "head and neck"),
            ]
        )
        self.points.extend(
            [
                (fig, "head", "lumbar", "vertex", "ansur2012", ""),
                (fig, "upper_trunk", "lumbar", "supr", "deleva1996", "suprasternale"),
            ]
        )

    def arm(self, fig, suffix, side, parent="lumbar"):
        j = (lambda n: f"{n}_{suffix}") if suffix else (lambda n: n)
        s = side[0]
        self.links.extend(
            [
                (
                    fig,
                    j("shoulder"),
                    parent,
                    "shoulder",
                    side,
                    1,
                    0,
                    -1,
                    0,
                    f"shoulder_{s}",
                    "gymnast_rbdl",
                    "+ = flexion: the arm swings forward",
                ),
                (
                    fig,
                    j("elbow"),
                    j("shoulder"),
                    "elbow",
                    side,
                    1,
                    0,
                    -1,
                    0,
                    f"elbow_{s}",
                    "gymnast_rbdl",
                    "+ = flexion",
                ),
                (
                    fig,
                    j("wrist"),
                    j("elbow"),
                    "wrist",
                    side,
                    1,
                    0,
                    -1,
                    0,
                    f"wrist_{s}",
                    MC,
                    "+ = flexion with a supinated grip: the hand curls forward like the forearm",
                ),
            ]
        )
        self.masses.extend(
            [
                (
                    fig,
                    j("shoulder"),
                    "upper_arm",
                    1,
                    f"shoulder_{s}",
                    f"elbow_{s}",
                    "deleva1996",
                    "",
                ),
                (fig, j("elbow"), "forearm", 1, f"elbow_{s}", f"wrist_{s}", "deleva1996", ""),
                (fig, j("wrist"), "hand", 1, f"wrist_{s}", f"grip_{s}", "deleva1996", ""),
            ]
        )
        self.points.append((fig, j("grip"), j("wrist"), f"grip_{s}", "deleva1996", "the grip"))

    def idle_arm(self, fig, s, note):
        self.masses.extend(
            [
                (fig, "lumbar", "upper_arm", 1, f"shoulder_{s}", f"elbow_{s}", MC, note),
                (fig, "lumbar", "forearm", 1, f"elbow_{s}", f"wrist_{s}", MC, note),
                (fig, "lumbar", "hand", 1, f"wrist_{s}", f"grip_{s}", MC, note),
            ]
        )


def shipped_figures() -> FigureParts:
    """The three shipped figures, part by part (the order of the rows in each sheet)."""
    parts = FigureParts()
    for fig in ("sagittal", "sagittal-two-hands", "seated"):
        parts.body_landmarks(fig)
        parts.legs_trunk(fig)
    parts.arm("sagittal", "", "right")
    parts.idle_arm("sagittal", "l", "the free left arm hangs at the side, carried by the trunk")
    parts.arm("sagittal-two-hands", "r", "right")
    parts.arm("sagittal-two-hands", "l", "left")
    for s in ("r", "l"):
        parts.idle_arm("seated", s, "arms hang at the sides, carried by the trunk")
    parts.points.append(("seated", "seat", "hip", "seat", MC, "ischial contact on the seat"))
    return parts


def figures_sheet() -> SheetData:
    figures = [
        (
            "sagittal",
            "standing, foot fixed; one (right) arm lifts; the hand point is the grip",
            "grip",
            None,
            "lee1990",
            "the lifting figures A1-A8",
        ),
        (
            "sagittal-two-hands",
            "standing; both arms move together and share the load; the worse side's ratio counts",
            "grip_r grip_l",
            None,
            "lee1990",
            "two-handed lifts",
        ),
        (
            "seated",
            "rising from a chair: pelvis on a seat until lift-off; the end effector is "
            "the upper trunk",
            "upper_trunk",
            "seat",
            "lee1990",
            "Figures A9-A11",
        ),
    ]
    return SheetData(
        "figures", ["figure", "description", "end_effector", "seat", "source", "note"], figures
    )


def landmarks_sheet(lm) -> SheetData:
    return SheetData(
        "landmarks",
        [
            "figure",
            "landmark",
            "relative_to",
            "measure",
            "axis",
            "scale_ratio",
            "source",
            "note",
        ],
        lm,
    )


def links_sheet(links) -> SheetData:
    return SheetData(
        "links",
        [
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
        ],
        links,
    )


def masses_sheet(masses) -> SheetData:
    return SheetData(
        "masses",
        ["figure", "joint", "segment", "count_n", "origin", "end", "source", "note"],
        masses,
    )


def points_sheet(points) -> SheetData:
    return SheetData("points", ["figure", "point", "joint", "landmark", "source", "note"], points)


def figures_workbook() -> list[SheetData]:
    """The shipped figures: topology, landmarks, masses and points, all as data."""
    parts = shipped_figures()
    return [
        figures_sheet(),
        landmarks_sheet(parts.landmarks),
        links_sheet(parts.links),
        masses_sheet(parts.masses),
        points_sheet(parts.points),
    ]


README_FIGURES = [
    "figures.xlsx: the body figures, as data",
    "",
    "Coordinates: origin on the floor below the ankle joint, x anterior, y left, z up [m]; "
    "the listed posture is upright standing with the arms hanging, where every joint angle is 0.",
    "landmarks: positions in that posture, one per row, each relative_to a landmark defined "
    "above it (or 'floor') plus scale x measure along axis. measure is a segment_lengths measure "
    "of anthropometry.xlsx (a fraction of stature), 'stature', or 'deleva:<segment>' (de Leva "
    "length x stature / reference stature).",
    "links: one revolute joint each, named for its DOF (the joint names of exported URDF/MJCF). "
    "parent is a joint or 'base' (the foot, fixed to the floor); at is the joint's landmark; "
    "axis is the rotation axis, positive by the right-hand rule, chosen so that a positive angle "
    "is the strength DOF's positive_motion. limbs: how many limbs the link stands for (2 for "
    "the legs of a sagittal figure: their strength is doubled). side: which arm, for handedness.",
    "masses: de Leva segments carried by each link (count x the segment), placed between two "
    "landmarks: origin is de Leva's first landmark, end the second.",
    "points: named points on links (end effectors, seat contact).",
    "figures: end_effector names the point(s) that carry the load (shared equally); seat names "
    "the seat-contact point of a seated figure.",
]
