"""The task of a plan: figure, start posture, goal, force trajectory, comfort, perceived exertion.

Tasks are TOML files (``data/tasks/*.toml`` ship with the toolkit). Loading checks every field
and names the file and the field of any problem; nothing is silently changed or ignored.
Checks that need the database or a sized figure (the figure's name, the joint names, the
range of motion of the start posture, the reach of the goal) run when the task meets an
agent: :meth:`Task.check_figure`, :meth:`Task.check` and :meth:`Task.check_start`.
"""

from __future__ import annotations

import math
import numbers
import os
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..errors import SgmError
from ..paths import shipped_dir

__all__ = ["LoadTrajectory", "Task", "TaskError", "load_task", "shipped_tasks", "task_path"]

LOAD_KINDS = ("constant", "table", "linear")
LOAD_OVER = ("height_m", "path_m", "time_s")
GOAL_FRAMES = ("floor", "stature", "standing")
MODES = ("auto", "static", "dynamic")
GOAL_BOUND = 10.0  # [m] or statures: far beyond any reach, so no goal overflows the arithmetic
TWO_HANDED = {"sagittal": "sagittal-two-hands"}
#: The heaviest load a task may put in the hands at any point of the task [N] (≈ 510 kg); the
#: same cap as the CLI's ``--load``.
MAX_LOAD_N = 5000.0
#: The highest a hand can be [m]: above any person's overhead reach (a 99th-percentile man
#: reaches about 2.3 m), the span over which a load that changes with height is bounded.
MAX_HAND_HEIGHT_M = 3.0
#: The keys of ``[load]`` each kind reads; any other key of ``[load]`` is refused.
LOAD_KEYS = {
    "constant": ("kind", "weight_N"),
    "table": ("kind", "weight_N", "over", "x"),
    "linear": ("kind", "weight_N", "over", "slope"),
}


class TaskError(SgmError, ValueError):
    """A task file or task field that cannot be planned; names the file and the field.

    ``field`` is the Task field at fault when one is (``perceived_exertion``, ``mode``,
    ``load``, ...), so a caller that set the field (an override, a command-line option) can
    name its own argument.
    """

    def __init__(self, message: str, field: str | None = None):
        super().__init__(message)
        self.field = field

    def __reduce__(self):
        return (type(self), (self.args[0], self.field))


def _real(x) -> bool:
    """A real number (Python or numpy), not a truth value."""
    return isinstance(x, numbers.Real) and not isinstance(x, bool | np.bool_)


def _maybe_tuple(v) -> tuple | None:
    """``v`` as a tuple, or None (a key left out)."""
    return None if v is None else tuple(v)


def _finite(x) -> bool:
    if not _real(x):
        return False
    try:
        return math.isfinite(float(x))
    except OverflowError:  # an integer of hundreds of digits
        return False


@dataclass(frozen=True)
class LoadTrajectory:
    """The force trajectory: a downward weight [N] at the end effector(s).

    ``kind`` is one of a small declared set, never code:

    - ``constant``: ``weight_N`` (one weight);
    - ``table``: piecewise linear in ``over`` through the points (``x``, ``weight_N``), flat
      beyond the ends;
    - ``linear``: ``weight_N + slope · over``, floored at 0.

    ``over`` is the hand height [m], the hand path length travelled [m] or the time [s].
    A load is at most :data:`MAX_LOAD_N` over the whole task: a linear load is checked over
    every hand height up to :data:`MAX_HAND_HEIGHT_M` and every path length up to the task's
    ``max_steps · step_m`` when the task is made; a load over time is checked as the plan's
    clock runs, and a weight beyond the cap raises :class:`TaskError`.
    """

    kind: str = "constant"
    weight_N: tuple[float, ...] = (0.0,)
    over: str = "height_m"
    x: tuple[float, ...] = ()
    slope: float = 0.0
    source: str = field(default="<task>", compare=False, repr=False)

    def __post_init__(self) -> None:
        for name in ("weight_N", "x"):
            v = getattr(self, name)
            if _real(v):  # LoadTrajectory("constant", 20.0): one weight
                object.__setattr__(self, name, (v,))
            elif isinstance(v, np.ndarray | list):
                object.__setattr__(self, name, tuple(np.asarray(v).ravel().tolist()))
            elif not isinstance(v, tuple):
                raise TaskError(
                    f"{self.source}: [load] {name} = {v!r}; expected a number or a list of "
                    "numbers",
                    field="load",
                )

    @classmethod
    def constant(cls, weight_N: float) -> LoadTrajectory:
        if not _finite(weight_N):
            raise TaskError(
                f"load_N = {weight_N!r}; expected a finite number of newtons", field="load"
            )
        return cls("constant", (float(weight_N),))

    @property
    def nominal_N(self) -> float:
        """The weight at the start of the table or form [N] (the label of the task)."""
        return float(self.weight_N[0])

    def __call__(self, height_m, path_m, time_s) -> np.ndarray:
        """The weight [N] at the given hand height, path length and time (arrays (...)).

        Raises
        ------
        TaskError
            Where the weight would exceed :data:`MAX_LOAD_N` (a load that grows over time).
        """
        if self.kind == "constant":
            return np.broadcast_to(float(self.weight_N[0]), np.shape(height_m)).astype(float)
        arg = {"height_m": height_m, "path_m": path_m, "time_s": time_s}[self.over]
        arg = np.asarray(arg, dtype=float)
        if self.kind == "table":
            return np.interp(arg, self.x, self.weight_N)
        with np.errstate(over="ignore", invalid="ignore"):
            out = np.maximum(self.weight_N[0] + self.slope * arg, 0.0)
        bad = ~(out <= MAX_LOAD_N)
        if bad.any():
            at = float(np.ravel(arg)[np.argmax(np.ravel(bad))])
            raise TaskError(
                f"{self.source}: [load] slope = {self.slope!r}: the load reaches "
                f"{float(np.ravel(out)[np.argmax(np.ravel(bad))]):.4g} N at {self.over} = "
                f"{at:.4g}; expected at most {MAX_LOAD_N:g} N over the whole task",
                field="load",
            )
        return out

    def max_N(self, span: float) -> float:
        """The largest weight [N] over ``over`` in [0, ``span``] (a linear load's end)."""
        if self.kind != "linear":
            return float(max(self.weight_N))
        w0 = float(self.weight_N[0])
        return max(w0, w0 + float(self.slope) * span)


@dataclass(frozen=True)
class Task:
    """A lifting (or rising) task; angles in degrees only in ``start_deg`` (as written).

    Attributes
    ----------
    name, figure
        Task name and the figure of ``figures.xlsx`` it is planned on.
    start_deg
        Start posture [deg] by joint or strength-DOF name; joints not named are 0. It must
        lie inside the figure's range of motion (:meth:`check_start`): it is refused, never
        clipped.
    goal, goal_frame
        Goal position of the end effector, ``[x, y, z]`` or, for a sagittal figure whose hand
        stays in its own plane, ``[x, z]`` (y is the hand's). Metres in the figure's frame
        (origin on the floor below the ankle, x anterior, z up), or, with
        ``goal_frame = "stature"``, fractions of the agent's stature (so one task fits every
        body size), or, with ``goal_frame = "standing"``, an offset [m] from where the end
        effector is when the agent stands upright (every joint at 0: the chair rise's goal,
        "the position of his upper torso when standing", §9). The goal is at or above the
        floor (z ≥ 0; a standing offset may be negative).
    end_effectors
        Points whose mean is moved; empty means the figure's own end effectors.
    load
        The force trajectory.
    comfort_level, perceived_exertion
        cl in (0, 1] (eq. 3) and pe in [0, 1] (the cone of allowable directions).
    joints
        Active joints (names or DOFs; empty = all).
    added_joints
        The joints the condition monitor may activate when the active ones are exhausted
        (Added Joints, §7): names or DOFs; ``None`` (the key left out) = every joint that is
        not active, ``()`` = none.
    step_m, tolerance_m, max_steps
        Hand step length [m], goal tolerance [m] and the step cap.
    mode
        Rate control: ``auto``, ``static`` or ``dynamic``.
    source
        The file it came from, for messages.
    """

    name: str
    figure: str
    start_deg: Mapping[str, float]
    goal: tuple[float, ...]
    goal_frame: str = "floor"
    end_effectors: tuple[str, ...] = ()
    load: LoadTrajectory = field(default_factory=LoadTrajectory)
    comfort_level: float = 0.5
    perceived_exertion: float = 0.3
    joints: tuple[str, ...] = ()
    added_joints: tuple[str, ...] | None = None
    step_m: float = 0.02
    tolerance_m: float = 0.01
    max_steps: int = 600
    mode: str = "auto"
    description: str = ""
    source: str = "<task>"

    def __post_init__(self) -> None:
        _check_fields(self)

    def with_(self, **overrides) -> Task:
        """A copy with fields replaced (checked again); ``load_N`` sets a constant load and
        ``hands`` (1 or 2) picks the one- or two-handed figure.

        A problem with a replaced value names the value, not the file (the file did not say
        it); its :attr:`TaskError.field` is the field replaced.
        """
        if "load_N" in overrides:
            overrides["load"] = LoadTrajectory.constant(overrides.pop("load_N"))
        if "hands" in overrides:
            overrides["figure"] = self._figure_for_hands(overrides.pop("hands"))
        if overrides.get("mode") == "dynamic" and _over_time(overrides.get("load", self.load)):
            raise TaskError(
                f"mode = 'dynamic': the load of {self.source} changes over time_s, which is "
                "only known while planning in static mode; expected mode 'static' or 'auto'",
                field="mode",
            )
        try:
            return replace(self, **overrides)
        except TaskError as exc:
            if exc.field is None or exc.field not in overrides:
                raise
            value = overrides[exc.field]
            shown = value.weight_N[0] if isinstance(value, LoadTrajectory) else value
            expected = str(exc).rpartition("; expected ")[2]
            raise TaskError(f"{exc.field} = {shown!r}; expected {expected}", exc.field) from None

    def _figure_for_hands(self, hands) -> str:
        if not _real(hands) or hands not in (1, 2):
            raise TaskError(f"hands = {hands!r}; expected 1 or 2", field="figure")
        one = {two: one for one, two in TWO_HANDED.items()}
        if hands == 1:
            return one.get(self.figure, self.figure)
        if self.figure in one:
            return self.figure
        if self.figure not in TWO_HANDED:
            raise TaskError(
                f"hands = 2: the figure {self.figure!r} of {self.source} has one end effector "
                f"and no two-handed variant; two hands are planned on "
                f"{', '.join(TWO_HANDED)} tasks",
                field="figure",
            )
        return TWO_HANDED[self.figure]

    def goal_m(self, stature_m, hand_y_m, standing_m=None) -> np.ndarray:
        """Goal position [m], (..., 3), for agents of stature ``stature_m`` [m] whose hand
        starts at lateral position ``hand_y_m`` [m] (used by a two-value goal) and whose end
        effector is at ``standing_m`` [m] (..., 3) when standing upright (needed by the
        ``standing`` frame only)."""
        stature = np.asarray(stature_m, dtype=float)
        goal = np.asarray(self.goal, dtype=float)
        scale = (
            stature[..., None] if self.goal_frame == "stature" else np.ones((*stature.shape, 1))
        )
        if len(goal) == 2:
            out = np.stack(
                np.broadcast_arrays(scale[..., 0] * goal[0], hand_y_m, scale[..., 0] * goal[1]), -1
            )
            out = out.astype(float)
        else:
            out = scale * goal
        if self.goal_frame == "standing":
            if standing_m is None:
                raise TaskError(f"{self.source}: a standing goal needs the standing position")
            standing = np.array(standing_m, dtype=float)
            if len(goal) == 2:
                standing[..., 1] = 0.0  # a sagittal goal keeps the hand's y
            out = out + standing
        return out

    def check_figure(self, figures: Sequence[str]) -> None:
        """Refuse a figure name the database does not have (``figures``: its names)."""
        if self.figure not in figures:
            raise TaskError(
                f"{self.source}: figure = {self.figure!r}; expected one of {', '.join(figures)}",
                field="figure",
            )

    def check(self, joint_names: Sequence[str], dof_names: Sequence[str]) -> None:
        """Refuse start angles and joints the figure does not have."""
        known = set(joint_names) | set(dof_names)
        for where, names in (
            ("[start] posture_deg", self.start_deg),
            ("[limits] joints", self.joints),
            ("[limits] added_joints", self.added_joints or ()),
        ):
            for n in names:
                if n not in known:
                    raise TaskError(
                        f"{self.source}: {where}: unknown DOF {n!r} of figure "
                        f"{self.figure!r}; expected one of {', '.join(sorted(known))}"
                    )

    def check_start(self, fig) -> None:
        """Refuse a start angle outside the sized figure's range of motion.

        ``fig`` is a :class:`sgm.figure.Figure` (one agent or a population: the range every
        member allows). The start posture is never clipped; the message names the key and
        the range [deg].

        Raises
        ------
        TaskError
            For the first key (in the file's order) with an angle out of range.
        """
        n = len(fig.joint_names)
        lower = np.degrees(np.max(np.reshape(fig.body.lower, (-1, n)), axis=0))
        upper = np.degrees(np.min(np.reshape(fig.body.upper, (-1, n)), axis=0))
        rows = fig.resolve(list(self.start_deg))
        for key, angle in self.start_deg.items():
            for i in rows[key]:
                if not lower[i] - 1e-9 <= angle <= upper[i] + 1e-9:
                    joint = fig.joint_names[i]
                    of = key if joint == key else f"{joint} (set by {key})"
                    raise TaskError(
                        f"{self.source}: [start] posture_deg.{key} = {angle:g}; expected an "
                        f"angle in [{lower[i]:g}, {upper[i]:g}] deg, the range of motion of "
                        f"{of} of figure {fig.name!r}",
                        field="start_deg",
                    )


def _over_time(load: LoadTrajectory) -> bool:
    return load.over == "time_s" and load.kind != "constant"


def _bad(task: Task, where: str, value, expected: str, field: str | None = None) -> TaskError:
    return TaskError(f"{task.source}: {where} = {value!r}; expected {expected}", field)


def _check_fields(t: Task) -> None:
    for name in ("name", "figure", "description"):
        if not isinstance(getattr(t, name), str):
            raise _bad(t, name, getattr(t, name), "a text", name)
    if not (_finite(t.comfort_level) and 0 < t.comfort_level <= 1):
        raise _bad(
            t, "[limits] comfort_level", t.comfort_level, "a number in (0, 1]", "comfort_level"
        )
    if not (_finite(t.perceived_exertion) and 0 <= t.perceived_exertion <= 1):
        raise _bad(
            t,
            "[limits] perceived_exertion",
            t.perceived_exertion,
            "a number in [0, 1]",
            "perceived_exertion",
        )
    goal = t.goal
    if (
        isinstance(goal, str | bytes)
        or not isinstance(goal, Sequence | np.ndarray)
        or len(goal) not in (2, 3)
        or not all(_finite(v) for v in goal)
    ):
        raise _bad(
            t,
            "[goal] position",
            goal if isinstance(goal, str) else list(np.ravel(goal)),
            "finite numbers [x, y, z] or [x, z] (sagittal)",
            "goal",
        )
    if goal[-1] < 0 and t.goal_frame != "standing":
        raise _bad(
            t, "[goal] position", list(goal), "a goal at or above the floor (z ≥ 0)", "goal"
        )
    if max(abs(float(v)) for v in goal) > GOAL_BOUND:
        raise _bad(
            t,
            "[goal] position",
            list(goal),
            f"coordinates within ±{GOAL_BOUND:g} (metres, or statures with frame = "
            "'stature'): no body reaches further",
            "goal",
        )
    if t.goal_frame not in GOAL_FRAMES:
        raise _bad(t, "[goal] frame", t.goal_frame, f"one of {', '.join(GOAL_FRAMES)}")
    for name, where in (("step_m", "[limits] step_m"), ("tolerance_m", "[goal] tolerance_m")):
        v, lo, hi = getattr(t, name), 1e-4, 0.5
        if not (_finite(v) and lo <= v <= hi):
            raise _bad(t, where, v, f"a length in [{lo:g}, {hi:g}] m", name)
    steps = t.max_steps
    # the range first: a huge integer (TOML allows any length) cannot become a float
    if not (_real(steps) and 1 <= steps <= 100_000 and float(steps).is_integer()):
        raise _bad(t, "[limits] max_steps", steps, "an integer in [1, 100000]", "max_steps")
    if t.mode not in MODES:
        raise _bad(t, "[limits] mode", t.mode, f"one of {', '.join(MODES)}", "mode")
    if not isinstance(t.start_deg, Mapping):
        raise _bad(t, "[start] posture_deg", t.start_deg, "a table of angles, e.g. { knee = 10 }")
    for k, v in t.start_deg.items():
        if not isinstance(k, str):
            raise _bad(t, "[start] posture_deg", k, "joint or DOF names", "start_deg")
        if not (_finite(v) and -360 <= v <= 360):
            raise _bad(t, f"[start] posture_deg.{k}", v, "an angle in [-360, 360] deg")
    for name, where in (
        ("joints", "[limits] joints"),
        ("added_joints", "[limits] added_joints"),
        ("end_effectors", "end_effectors"),
    ):
        v = getattr(t, name)
        if v is None and name == "added_joints":
            continue
        if isinstance(v, str) or not all(isinstance(s, str) for s in v):
            raise _bad(t, where, v, 'a list of names, e.g. ["knee", "hip"]', name)
    if not isinstance(t.load, LoadTrajectory):
        raise _bad(t, "[load]", t.load, "a LoadTrajectory", "load")
    _check_load(t)


def _check_load(t: Task) -> None:
    ld = t.load

    def bad(where, value, expected):
        return _bad(t, f"[load] {where}", value, expected, "load")

    if ld.kind not in LOAD_KINDS:
        raise bad("kind", ld.kind, f"one of {', '.join(LOAD_KINDS)}")
    if ld.over not in LOAD_OVER:
        raise bad("over", ld.over, f"one of {', '.join(LOAD_OVER)}")
    if not ld.weight_N or not all(_finite(w) for w in ld.weight_N):
        raise bad("weight_N", list(ld.weight_N), "finite weights [N]")
    if any(w < 0 for w in ld.weight_N):
        raise bad("weight_N", list(ld.weight_N), "weights ≥ 0 N (a load hangs downwards)")
    if max(ld.weight_N) > MAX_LOAD_N:
        raise bad("weight_N", max(ld.weight_N), f"at most {MAX_LOAD_N:g} N")
    if ld.kind == "table":
        if len(ld.x) != len(ld.weight_N) or len(ld.x) < 2:
            raise bad("x", list(ld.x), "as many points as weight_N, at least 2")
        if not all(_finite(v) for v in ld.x) or any(np.diff(ld.x) <= 0):
            raise bad("x", list(ld.x), "finite, strictly increasing values")
        if ld.slope != 0:
            raise bad("slope", ld.slope, "no slope for kind = 'table' (it reads x, weight_N)")
    else:
        if len(ld.weight_N) != 1:
            raise bad("weight_N", list(ld.weight_N), f"one weight [N] for kind = {ld.kind!r}")
        if ld.x:
            raise bad("x", list(ld.x), f"no x for kind = {ld.kind!r} (only a table has points)")
    if ld.kind == "constant" and ld.slope != 0:
        raise bad("slope", ld.slope, "no slope for kind = 'constant' (use kind = 'linear')")
    if ld.kind == "linear":
        if not _finite(ld.slope):
            raise bad("slope", ld.slope, "a finite number [N per unit of 'over']")
        span = {"height_m": MAX_HAND_HEIGHT_M, "path_m": t.max_steps * t.step_m}.get(ld.over)
        if span is not None and not ld.max_N(span) <= MAX_LOAD_N:
            raise bad(
                "slope",
                ld.slope,
                f"a load of at most {MAX_LOAD_N:g} N over the whole task; it reaches "
                f"{ld.max_N(span):.4g} N at {ld.over} = {span:g} ("
                + (
                    "the highest a hand can be"
                    if ld.over == "height_m"
                    else "[limits] max_steps × step_m"
                )
                + ")",
            )
    if _over_time(ld) and t.mode == "dynamic":
        raise TaskError(
            f"{t.source}: [load] over = 'time_s' needs [limits] mode = 'static' or 'auto': "
            "time is only known while planning in static mode",
            field="load",
        )


def shipped_tasks_dir() -> Path:
    """The folder of the shipped tasks (:func:`sgm.paths.shipped_dir`)."""
    return shipped_dir("tasks")


def task_path(name_or_path: str | os.PathLike) -> Path:
    """A shipped task's file (``lift-middle-shelf``) or the path given.

    A shipped task's name always means the shipped task, even where a file or folder of
    that name is in the current folder (an output folder ``--out lift-middle-shelf``); write
    ``./lift-middle-shelf`` for the local one. Anything else is a path, which must be a file.

    Raises
    ------
    TaskError
        For a path that does not exist (or a dangling link), or is not a file; the message
        suggests the shipped name for ``lift-middle-shelf.toml``.
    TypeError
        For anything but a text or a path.
    """
    if not isinstance(name_or_path, str | os.PathLike):
        raise TypeError(
            f"task = {name_or_path!r}; expected a shipped task name (one of "
            f"{', '.join(shipped_tasks())}) or the path of a TOML file"
        )
    text = os.fspath(name_or_path)
    if isinstance(text, bytes):
        text = os.fsdecode(text)
    names = shipped_tasks()
    p = Path(text)
    if text in names and (isinstance(name_or_path, str) or not p.is_file()):
        return shipped_tasks_dir() / f"{text}.toml"
    if p.is_file():
        return p
    if p.exists():
        raise TaskError(f"{text}: not a file; expected a task TOML file")
    what = "a link to a missing file" if p.is_symlink() else "no such file"
    if p.suffix == ".toml" and p.stem in names and p.parent == Path():
        raise TaskError(f"{text}: {what}; the shipped task is named {p.stem!r} (without .toml)")
    if p.suffix == ".toml" or os.sep in text or (os.altsep and os.altsep in text):
        raise TaskError(f"{text}: {what}; expected a task TOML file")
    raise TaskError(
        f"task {text!r}: {what}, and not a shipped task; expected a TOML path or one of "
        f"{', '.join(names)}"
    )


def shipped_tasks() -> list[str]:
    """Names of the tasks that ship with the toolkit."""
    return sorted(p.stem for p in shipped_tasks_dir().glob("*.toml"))


_SECTIONS = {
    "": {
        "name",
        "description",
        "figure",
        "end_effectors",
        "start",
        "goal",
        "load",
        "limits",
    },
    "start": {"posture_deg"},
    "goal": {"position", "frame", "tolerance_m"},
    "load": {"kind", "weight_N", "over", "x", "slope"},
    "limits": {
        "comfort_level",
        "perceived_exertion",
        "joints",
        "added_joints",
        "step_m",
        "max_steps",
        "mode",
    },
}


#: Keys kept for what the planner does not do yet: refused, not silently ignored.
_RESERVED = {
    "": {"events": "events during a plan (drop the load, move the goal) are not acted on yet"},
}

_TEXT, _NUMBER, _INTEGER, _NAMES, _NUMBERS, _ANGLES = (
    "a text in quotes",
    "a number",
    "an integer",
    'a list of names, e.g. ["knee", "hip"]',
    "a list of numbers, e.g. [0.3, 1.2]",
    "a table of angles [deg], e.g. { knee = 10, hip = 30 }",
)


def _typed(src: str, where: str, value, expected: str):
    """``value`` as read from TOML, if it has the ``expected`` type; else a TaskError."""
    ok = {
        _TEXT: lambda v: isinstance(v, str),
        _NUMBER: _finite,
        _INTEGER: lambda v: isinstance(v, int) and not isinstance(v, bool),
        _NAMES: lambda v: isinstance(v, list) and all(isinstance(s, str) for s in v),
        _NUMBERS: lambda v: isinstance(v, list) and all(_finite(x) for x in v),
        _ANGLES: lambda v: isinstance(v, dict) and all(_finite(x) for x in v.values()),
    }[expected](value)
    if not ok:
        if expected == _ANGLES and isinstance(value, dict):
            k = next(k for k, x in value.items() if not _finite(x))
            raise TaskError(
                f"{src}: {where}.{k} = {_show(value[k])}; expected an angle [deg] (a number)"
            )
        if expected == _NUMBER and _real(value):
            expected = "a finite number"
        if expected == _NUMBERS and isinstance(value, list) and all(map(_real, value)):
            expected = "a list of finite numbers"
        raise TaskError(f"{src}: {where} = {_show(value)}; expected {expected}")
    return value


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else f"{text[:57]}..."


def load_task(name_or_path: str | os.PathLike) -> Task:
    """Read a task TOML file (or a shipped task by name); every problem names file and field.

    A UTF-8 file may start with a byte-order mark (as Windows Notepad saves it). Every key
    is read with its type; keys the load's kind does not read, and keys reserved for what the
    planner does not do yet, are refused.
    """
    path = task_path(name_or_path)
    src = str(path)
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError:
        raise TaskError(f"{src}: not a UTF-8 text file; expected a task TOML file") from None
    except OSError as exc:
        raise TaskError(f"{src}: cannot read the file ({exc.strerror or exc})") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise TaskError(f"{src}: not valid TOML: {exc}") from None
    for section, keys in _SECTIONS.items():
        table = doc if not section else doc.get(section, {})
        if not isinstance(table, dict):
            raise TaskError(f"{src}: {section} = {_show(table)}; expected a table [{section}]")
        where = f"[{section}] " if section else ""
        for key in sorted(set(table) & set(_RESERVED.get(section, {}))):
            raise TaskError(f"{src}: {where}{key}: {_RESERVED[section][key]}; remove it")
        extra = set(table) - keys
        if extra:
            raise TaskError(
                f"{src}: {where}unknown key {sorted(extra)[0]!r}; expected one of "
                f"{', '.join(sorted(keys))}"
            )
    start, goal, load, limits = (doc.get(k, {}) for k in ("start", "goal", "load", "limits"))
    if "figure" not in doc or "position" not in goal:
        missing = "figure" if "figure" not in doc else "[goal] position"
        raise TaskError(f"{src}: {missing} is missing")

    def get(table, where, key, expected, default):
        if key not in table:
            return default
        return _typed(src, f"{where}{key}", table[key], expected)

    kind = get(load, "[load] ", "kind", _TEXT, "constant")
    if kind in LOAD_KEYS:
        for key in sorted(set(load) - set(LOAD_KEYS[kind])):
            raise TaskError(
                f"{src}: [load] {key}: kind = {kind!r} does not read it (it reads "
                f"{', '.join(LOAD_KEYS[kind][1:])}); remove it or change the kind"
            )
    weight = load.get("weight_N", 0.0)
    if kind == "table":
        weight = _typed(src, "[load] weight_N", weight, _NUMBERS)
    else:
        if isinstance(weight, list) and len(weight) == 1:
            weight = weight[0]
        if isinstance(weight, list):
            raise TaskError(
                f"{src}: [load] weight_N = {_show(weight)}; expected one weight [N] for "
                f"kind = {kind!r} (a list of weights is a table: kind = 'table' with x)"
            )
        weight = [_typed(src, "[load] weight_N", weight, _NUMBER)]
    return Task(
        name=get(doc, "", "name", _TEXT, path.stem),
        description=get(doc, "", "description", _TEXT, ""),
        figure=get(doc, "", "figure", _TEXT, None),
        start_deg=dict(get(start, "[start] ", "posture_deg", _ANGLES, {})),
        goal=tuple(get(goal, "[goal] ", "position", _NUMBERS, None)),
        goal_frame=get(goal, "[goal] ", "frame", _TEXT, "floor"),
        tolerance_m=get(goal, "[goal] ", "tolerance_m", _NUMBER, 0.01),
        end_effectors=tuple(get(doc, "", "end_effectors", _NAMES, ())),
        load=LoadTrajectory(
            kind=kind,
            weight_N=tuple(weight),
            over=get(load, "[load] ", "over", _TEXT, "height_m"),
            x=tuple(get(load, "[load] ", "x", _NUMBERS, ())),
            slope=get(load, "[load] ", "slope", _NUMBER, 0.0),
            source=src,
        ),
        comfort_level=get(limits, "[limits] ", "comfort_level", _NUMBER, 0.5),
        perceived_exertion=get(limits, "[limits] ", "perceived_exertion", _NUMBER, 0.3),
        joints=tuple(get(limits, "[limits] ", "joints", _NAMES, ())),
        added_joints=_maybe_tuple(get(limits, "[limits] ", "added_joints", _NAMES, None)),
        step_m=get(limits, "[limits] ", "step_m", _NUMBER, 0.02),
        max_steps=get(limits, "[limits] ", "max_steps", _INTEGER, 600),
        mode=get(limits, "[limits] ", "mode", _TEXT, "auto"),
        source=src,
    )
