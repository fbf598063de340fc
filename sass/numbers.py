"""Strict numbers from text: workbook cells typed as text, agent specs, command-line options.

Python's ``float()`` accepts far more than a person means to type: ``"٥٠"`` (Arabic-Indic
digits), ``"50_0"`` (500), ``"nan"``, ``"inf"`` and ``"1e400"`` (inf). Here a number is ASCII
only: an optional sign, digits with an optional decimal point, and an optional exponent
(``1e3``, ``2.5E-2``). It must be finite, and within the bounds of the quantity it stands for.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from .errors import NumberError

_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


@dataclass(frozen=True)
class Bounds:
    """Closed bounds of a quantity, in the unit it is typed in (``unit`` names it)."""

    lo: float
    hi: float
    unit: str = ""

    def __str__(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        return f"a number in [{self.lo:g}, {self.hi:g}]{unit}"


#: Bounds of the numbers an agent spec may carry (``sass.agent.agent_from_spec``), in the
#: units they are typed in. Percentiles stay strictly inside (0, 100), far enough from its
#: ends that the normal quantile stays a plausible person (|z| ≤ 3.09).
PERCENTILE = Bounds(0.1, 99.9, "%")
SPEC_BOUNDS: dict[str, Bounds] = {
    "percentile": PERCENTILE,
    "stature_pct": PERCENTILE,
    "strength_pct": PERCENTILE,
    "fatigue": Bounds(0.0, 1.0, "(fatigued fraction)"),
    "stature": Bounds(0.5, 2.6, "m"),
    "mass": Bounds(10.0, 300.0, "kg"),
    "multiplier": Bounds(0.01, 10.0, "(times the group's strength)"),
}


def parse_number(text: object, what: str = "value", bounds: Bounds | None = None) -> float:
    """``text`` as a finite float, strictly: ASCII digits, optional sign and exponent.

    Parameters
    ----------
    text
        The text typed (a ``str``); an ``int`` or ``float`` is taken as is (but ``bool`` is
        refused: ``TRUE`` is not 1).
    what
        What the number is, for the message (``"mass"``, ``"--load"``).
    bounds
        Closed bounds the value must lie in, or None for any finite number.

    Raises
    ------
    NumberError
        (a ``ValueError`` and a :class:`~sass.errors.SassError`) naming ``what``, the text
        and what was expected.

    Examples
    --------
    >>> parse_number("1e3", "load")
    1000.0
    >>> parse_number("50_0", "percentile")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    sass.errors.NumberError: percentile '50_0' is not a number; expected digits 0-9 ...
    """
    expected = str(bounds) if bounds is not None else "a finite number"
    if isinstance(text, bool):
        raise NumberError(what, text, f"{expected}, not a true/false value")
    if isinstance(text, int | float):
        x = float(text)
    else:
        s = str(text).strip()
        if not _NUMBER.fullmatch(s):
            raise NumberError(
                what,
                text,
                "digits 0-9 with an optional sign, decimal point and exponent (e.g. 50, 2.5, 1e3)",
                "is not a number",
            )
        x = float(s)
    if not math.isfinite(x):
        raise NumberError(what, text, expected, "is not finite")
    if bounds is not None and not bounds.lo <= x <= bounds.hi:
        raise NumberError(what, text, expected, "is out of range")
    return x
