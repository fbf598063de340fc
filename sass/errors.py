"""One error hierarchy for SASS.

Validation collects *every* problem before raising, so a data author fixes a workbook in one
pass. Each :class:`Problem` names ``file!sheet!cell``, the bad value and what was expected.
"""

from __future__ import annotations

from dataclasses import dataclass


class SassError(Exception):
    """Base class of every error raised by :mod:`sass`."""


@dataclass(frozen=True)
class Problem:
    """One bad cell (or sheet, or column) of a workbook."""

    file: str
    sheet: str
    cell: str
    message: str

    @property
    def where(self) -> str:
        parts = [self.file, self.sheet, self.cell]
        return "!".join(p for p in parts if p)

    def __str__(self) -> str:
        return f"{self.where}: {self.message}"


class WorkbookError(ValueError, SassError):
    """A workbook failed validation; ``problems`` lists every problem found."""

    def __init__(self, problems: list[Problem] | tuple[Problem, ...]):
        self.problems = tuple(problems)
        super().__init__(self.problems)

    def __str__(self) -> str:
        n = len(self.problems)
        head = f"{n} problem{'s' if n != 1 else ''} in the strength database"
        return head + ":\n" + "\n".join(str(p) for p in self.problems)

    def __reduce__(self):
        return (type(self), (self.problems,))


class AgentSpecError(ValueError, SassError):
    """An agent specification such as ``female:5,age=55-65`` could not be understood."""


class NumberError(ValueError, SassError):
    """Text that is not a finite number within its bounds (see :mod:`sass.numbers`)."""

    def __init__(self, what: str, text: object, expected: str, problem: str = "is not valid"):
        self.what, self.text, self.expected, self.problem = what, text, expected, problem
        super().__init__(what, text, expected, problem)

    def __str__(self) -> str:
        return f"{self.what} {self.text!r} {self.problem}; expected {self.expected}"

    def __reduce__(self):
        return (type(self), (self.what, self.text, self.expected, self.problem))


class UnknownNameError(KeyError, SassError):
    """A DOF, muscle group, agent or dataset name that the database does not define."""

    def __init__(self, kind: str, name: str, known: list[str] | tuple[str, ...]):
        self.kind, self.name, self.known = kind, name, tuple(known)
        super().__init__(kind, name, self.known)

    def __str__(self) -> str:
        return f"unknown {self.kind} {self.name!r}; expected one of: {', '.join(self.known)}"

    def __reduce__(self):
        return (type(self), (self.kind, self.name, self.known))


class RangeWarning(UserWarning):
    """A strength query fell outside a table's range and was clamped to its edge."""
