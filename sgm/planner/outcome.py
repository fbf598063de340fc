"""How a plan ended, as data: a status and a reason (an enum member), plus the sentence.

A caller branches on the member (``Reason.UNREACHABLE``), never on the sentence.
"""

from __future__ import annotations

from enum import Enum, IntEnum

__all__ = ["Reason", "Status", "describe"]


class Status(IntEnum):
    """A member's state; the loop keeps it as an integer array."""

    RUNNING = 0
    REACHED = 1
    ABORTED = 2
    STEP_LIMIT = 3

    @property
    def label(self) -> str:
        """The word of ``PlanResult.status`` and ``summary.json``."""
        return self.name.lower()


class Reason(Enum):
    """Why a member's plan ended (``PlanResult.reason_code``, ``summary.json!reason_code``)."""

    REACHED = "reached"
    STEP_LIMIT = "step_limit"
    UNREACHABLE = "unreachable"  # the goal is out of reach of the body (inverse kinematics)
    OVERLOADED = "overloaded"  # the start posture already needs more than a joint's τmax
    NO_STRENGTH = "no_strength"  # a joint needs more than its τmax, every strategy exhausted
    EXHAUSTED = "exhausted"  # over cl, no goal-directed step, Pull Back exhausted
    BLOCKED = "blocked"  # below cl, no step fits the cone, balance and comfort limit
    NO_PROGRESS = "no_progress"  # no step brought the hand closer for many steps


#: The abort codes of the loop's integer arrays, in this order (0: no abort).
ABORT_CODES = (
    None,
    Reason.UNREACHABLE,
    Reason.NO_STRENGTH,
    Reason.EXHAUSTED,
    Reason.NO_PROGRESS,
    Reason.BLOCKED,
    Reason.OVERLOADED,
)


def reason_of(status: int, code: int) -> Reason:
    """The reason of a member with loop status ``status`` and abort code ``code``."""
    if status == Status.REACHED:
        return Reason.REACHED
    if status == Status.STEP_LIMIT:
        return Reason.STEP_LIMIT
    return ABORT_CODES[code] or Reason.NO_PROGRESS


def describe(
    reason: Reason,
    joint: str,
    step: int,
    steps: int,
    ratio: float,
    balance: bool,
    tau_max: float = float("nan"),
) -> str:
    """The sentence of ``reason``: the limiting ``joint``, its ``ratio`` and ``tau_max``
    [N·m], the abort ``step``, the ``steps`` taken, and whether balance was kept (it then
    names balance)."""
    if reason is Reason.REACHED:
        return f"goal reached in {steps} steps"
    if reason is Reason.STEP_LIMIT:
        return f"step cap of {steps} steps reached before the goal"
    if reason is Reason.UNREACHABLE:
        return "goal out of reach of this body from the start posture (inverse kinematics)"
    if reason is Reason.OVERLOADED:
        return (
            f"the start posture needs {ratio:.2f} × the strength of {joint} (τmax "
            f"{tau_max:.1f} N·m): a joint beyond its maximum strength cannot move (§6.3)"
        )
    if reason is Reason.NO_STRENGTH:
        return (
            f"no strength left: {joint} needs {ratio:.2f} of its τmax; available_torque, "
            f"reducing_moment and pull_back exhausted at step {step}"
        )
    if reason is Reason.EXHAUSTED:
        return (
            f"comfort limit exceeded at {joint} (ratio {ratio:.3f}); available_torque and "
            f"reducing_moment cannot advance and pull_back is exhausted at step {step}"
        )
    if reason is Reason.BLOCKED:
        return (
            f"no strategy advances within the cone, {'the balance ' * balance}and the comfort "
            f"limit (highest ratio {ratio:.3f}, at {joint}) and pull_back is exhausted at step "
            f"{step}"
        )
    return f"no progress towards the goal for many steps; limiting joint {joint} at step {step}"
