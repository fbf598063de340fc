"""Units of workbook headers.

A header is ``name_unit`` (``angle_deg``, ``tau_Nm``, ``c4_rad_s``). Inside the toolkit every
value is SI and angles are radians; the unit in the header says how to convert a column, and a
unit of the wrong kind is a validation problem, never a silent guess.
"""

from __future__ import annotations

import math

#: Conversion factors to SI for each kind of quantity.
UNITS: dict[str, dict[str, float]] = {
    "angle": {"rad": 1.0, "deg": math.pi / 180.0},
    "angular_velocity": {"rad_s": 1.0, "deg_s": math.pi / 180.0},
    "inverse_angle": {"per_rad": 1.0, "per_deg": 180.0 / math.pi},
    "torque": {"Nm": 1.0, "ftlb": 1.3558179483314004},
    "length": {"m": 1.0, "cm": 0.01, "mm": 0.001},
    "mass": {"kg": 1.0},
    "time": {"s": 1.0},
    "rate": {"per_s": 1.0},
    "ratio": {"ratio": 1.0},
    "percent": {"pct": 1.0},
    "mgh": {"mgh": 1.0},
    "count": {"n": 1.0},
}


def split_header(header: str, known: dict[str, str]) -> tuple[str, str] | None:
    """Split ``header`` into a known column name and its unit suffix.

    Parameters
    ----------
    header
        The text of a header cell, for example ``"c3_rad"``.
    known
        Column name to quantity kind, for example ``{"c3": "angle"}``.

    Returns
    -------
    (name, unit) or None when no known column name is a prefix of the header.
    """
    for name in sorted(known, key=len, reverse=True):
        if header == name and known[name] == "text":
            return name, ""
        if header.startswith(name + "_") and known[name] != "text":
            return name, header[len(name) + 1 :]
    return None


def factor(kind: str, unit: str) -> float | None:
    """The factor that converts ``unit`` to SI for a quantity ``kind``, or None if invalid."""
    return UNITS.get(kind, {}).get(unit)


def expected_units(kind: str) -> str:
    return ", ".join(UNITS.get(kind, {}))
