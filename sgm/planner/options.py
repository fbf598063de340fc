"""PlannerOptions: the choices the paper leaves open, each a parameter, and its presets."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PlannerOptions"]


@dataclass(frozen=True)
class PlannerOptions:
    """The choices the paper leaves open (docs/algorithm.md), each a parameter.

    Attributes
    ----------
    stress_lock
        A joint is stress-locked at r ≥ stress_lock · cl (A.2.2).
    release
        Pull Back continues until the comfort is ≤ release · cl ("a region of high comfort").
    cone_max_deg
        Cone half-angle at pe = 1 [deg]; the half-angle is pe · cone_max_deg.
    moment_delta_deg
        Virtual displacement of Reducing Moment (eq. 18) [deg].
    pull_back_deg
        Displacement of the most stressed joint in one Pull Back step [deg] (A.3.1).
    pull_back_patience
        Pull Back steps without a gain in comfort before it counts as exhausted.
    no_progress_steps
        Steps without getting closer to the goal before the plan is aborted.
    max_joint_step_deg
        Largest joint increment of one step [deg].
    static_speed_m_s
        Hand speed of static mode with all strength in hand [m/s].
    static_share
        Auto mode is static when the load is at least this fraction of body weight (the
        paper: a light load is fast, heavy loads are slow and static, A.1). The default 0.02
        is about 40 % of the weight of one arm (4.9 % of body mass, de Leva 1996), so above
        it the load, not the arm's own inertia, dominates.
    moment_measure
        What Reducing Moment reduces: each joint's ``own`` moment (eq. 19) or the ratio of
        the ``limiting`` joint.
    seat_contact_m
        A seated figure's seat carries weight while the seat point is within this height of
        the seat [m]: the soft tissue under the pelvis lets it rock forward a few cm without
        lifting off (a modelling choice; ``sgm body torques`` uses 1 mm for a held posture).
    keep_balance
        Refuse a goal-directed step that moves the static centre of pressure (the centre of
        mass with the load in the hands) out of the functional base of support (while no
        seat carries the body): the paper's figure had no balance, but a person does not
        lean back past the heels to lift.
    balance_reserve
        The functional base of support lies this share of the half-foot inside the heel and
        the toe [-]: people keep their centre of pressure well inside the foot's edges
        (voluntary limits of stability 20-59 % closer to the centre of stance than the
        anatomical ones: Forth, Fiedler & Paloski 2011, Gait Posture 33:715-717; 0.2 is the
        least of that range). 0: the feet's edges.
    cone_slack_deg
        How far past the cone a realised step may turn [deg] (the step is planned linearly).
    relaxed_cone_deg
        Cone half-angle of Reducing Moment [deg]: perceived exertion is relaxed in
        discomfort (§8), but the hand still approaches the goal.
    pull_back_clearance
        Pull Back moves the hand away from the goal by at least this fraction of its
        displacement (sine of the angle past perpendicular).
    damping
        λ of the damped least-squares joint increments [m].
    segment_weight
        Whether the segments' own weight loads the joints. ``False`` is the paper's torque
        model: eq. 4 and 17 carry only the force trajectory F (the chair rise's body weight
        is itself a force trajectory, §9). :meth:`lee1990` sets it.
    enter_discomfort
        When no comfortable step approaches the goal, Reducing Moment may step into
        discomfort (cl ≤ r < 1): "a path towards the goal is still possible as long as the
        maximum strength is not surpassed" (§7); discomfort is the zone of Reducing Moment
        and Pull Back (§8, Figure 4).
    hold_stressed
        When no candidate fits, Reducing Moment tries a last step towards the goal that holds
        the most stressed active joint's ratio to first order (in discomfort, brings it back
        towards cl); the gradient comes from eq. 18's virtual displacements with τ and τmax
        recomputed: "the joint tries to avoid stress lock while trying to reach a goal"
        (§7).
    pair_hands
        With two end effectors holding one load, each left/right pair of joints moves
        together (their increments are averaged), so the hands stay on the object; the
        weaker side's ratio still limits.
    posture_gain
        Postural preference: the share of each joint's weighted deviation from its neutral
        angle that a goal-directed step corrects, in the null space of the hand (the hand's
        step is kept to first order), so that strength decides among postures a person
        would take (joint-displacement discomfort, Marler et al. 2009; docs/algorithm.md).
        0 is the paper (no preference).
    posture_pace
        How much of the joint-angle deviation one goal-directed step corrects: ``progress``
        (the default), the share the step covers of the hand's remaining distance to the
        goal, h / d, at most ``posture_gain``, so the deviation shrinks in proportion to the
        distance left and the joints move together over the whole motion, as in
        joint-interpolated (posture-based) models of reaching and rising (Rosenbaum et al.
        2001); the bound keeps the last steps (h ≈ d) from turning the path's corner at
        once. ``fixed``, ``posture_gain`` of it whatever share of the path is left: the
        joints furthest from neutral straighten within the first few steps (legs first).
        ``posture_gain`` still scales the upright term.
    pace_fallback
        A member that aborts under the ``progress`` pace is planned again with the ``fixed``
        pace, and keeps that plan if it reaches the goal: an agent too weak for the
        coordinated motion straightens the legs first (``PlanResult.pace`` says which
        member used which, and such a member's reason ends "legs first"; docs/algorithm.md).
        Every member aborted after its first step is planned again, which costs its planning
        time once more; a member aborted at its start (beyond τmax, out of reach) or stopped
        by its step cap is not, and one whose second plan fails keeps the first. No effect
        under the ``fixed`` pace or with ``posture_gain`` 0.
    neutral_deg, posture_weight
        The neutral angle [deg] (unnamed dofs: 0, upright standing) and the weight of each
        dof's deviation (unnamed: 0, free); by dof name.
    upright_weight
        The weight of the trunk's backward lean (its angle behind vertical [rad], squared)
        in the postural preference, times ``posture_gain`` (0: none; a modelling choice,
        docs/algorithm.md).
    close_gain
        A heavier load is carried closer to the body: the commanded hand direction blends
        towards the vertical over the feet by ``close_gain`` × the load's share of body
        weight (at most 0.9), kept in the cone (0: none, the paper; a modelling choice,
        docs/algorithm.md).
    back_lean_limit_deg
        A goal-directed step may not lean the trunk further behind vertical than this [deg]
        (unless it leans it back less than now); 180: no limit, the paper (a modelling
        choice: issue 14's 10°, docs/algorithm.md).
    anticipation
        How much of the previous step's hand direction the next commanded direction keeps
        (0: none, the paper's "anticipation ... has not been incorporated", §9), so that a
        change of strategy is not a corner in the hand path.
    timing
        With the task's mode ``auto``: ``smooth``, the time-optimal speed within
        max(cl, ``peak_level``)·τmax with the inertial terms (eq. 9-15's passes), smoothed in
        time and scaled until it fits, so the motion slows where the path turns;
        ``min_jerk``, one bell-shaped hand speed (Flash & Hogan 1985) as fast as the same
        limits allow; both keep the hand below ``peak_hand_speed_m_s`` and the joints below
        the joint-speed cap; ``rate``: the paper's rate control (static, or time-optimal,
        eq. 9-15, chosen by ``static_share``).
    peak_hand_speed_m_s
        The highest hand speed of ``smooth`` and ``min_jerk`` timing [m/s] (a modelling
        choice: docs/algorithm.md).
    peak_level
        The ratio the inertial peaks of ``smooth`` and ``min_jerk`` timing may reach,
        max(cl, peak_level) [-] (below 1: a movement keeps a reserve; a modelling choice,
        docs/algorithm.md).
    smooth_share
        The planned steps are keyframes of a smooth motion: the joint path is smoothed over
        this share of its length (first and last postures kept) and monitored again before it
        is timed (0: the steps as planned, the paper's jagged paths, §9).
    add_joints, jerk_steps
        When Available Torque, Reducing Moment and Pull Back are exhausted, the condition
        monitor activates the task's inactive joints (its ``added_joints``), the one with the
        most ultimate available torque first; Recoil moves only the added joints until they
        satisfy the static force condition (eq. 22-23), then ``jerk_steps`` steps of Jerk
        move towards the goal within τmax (rather than cl·τmax), their timing with the
        inertial terms bounded by τmax too (§7, A.3.2; :mod:`sgm.planner.added`).
    pull_back_first
        In discomfort, Pull Back before any goal-directed step (the paper, §7-8); when False,
        Reducing Moment steps that approach the goal without raising the comfort come first,
        so a lift that starts between cl and τmax moves to regain comfort.
    """

    @classmethod
    def paper_rules(cls, **changes) -> PlannerOptions:
        """The paper's rules (§6-7 and the Appendix, as docs/algorithm.md reads them) on the
        full torque model: the strategies move the joints eq. 16 and 19 weight, with no
        postural preference; the hand takes the strategy's direction, without anticipation;
        discomfort calls Pull Back first; static or time-optimal timing (eq. 9-15)."""
        paper = {
            "posture_gain": 0.0,
            "anticipation": 0.0,
            "timing": "rate",
            "pull_back_first": True,
            "smooth_share": 0.0,
            "back_lean_limit_deg": 180.0,
            "close_gain": 0.0,
            "balance_reserve": 0.0,
        }
        return cls(**{**paper, **changes})

    @classmethod
    def lee1990(cls, **changes) -> PlannerOptions:
        """The paper's model: the segments' weight does not load the joints, only the force
        trajectory (and, in dynamic mode, inertia: eq. 4, 17), and the figure keeps no balance
        (the paper's figure had none). Under it the Figure 2 agent
        ``paper1990`` can hold the §9 loads; with the segments' weight it cannot hold its own
        arm level at cl = 0.5 (docs/algorithm.md)."""
        return cls.paper_rules(**{"segment_weight": False, "keep_balance": False, **changes})

    @property
    def torque_model(self) -> str:
        """``full`` (the segments' weight, the load and, in dynamic mode, inertia) or ``no
        segment weight`` (the paper's eq. 4 and 17: the load and inertia)."""
        return "full" if self.segment_weight else "no segment weight"

    def __post_init__(self) -> None:
        for name, (lo, hi, open_lo, open_hi) in _BOUNDS.items():
            _check_number(name, getattr(self, name), lo, hi, open_lo, open_hi)
        for name in ("pull_back_patience", "no_progress_steps", "jerk_steps"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 1 <= v <= 10**6:
                raise ValueError(
                    f"PlannerOptions.{name} = {v!r}; expected a whole number in [1, 1000000]"
                )
        for name in _FLAGS:
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise ValueError(
                    f"PlannerOptions.{name} = {getattr(self, name)!r}; expected True or False"
                )
        for name, choices in (
            ("moment_measure", ("own", "limiting")),
            ("timing", TIMINGS),
            ("posture_pace", ("fixed", "progress")),
        ):
            if getattr(self, name) not in choices:
                raise ValueError(
                    f"PlannerOptions.{name} = {getattr(self, name)!r}; expected one of "
                    f"{', '.join(map(repr, choices))}"
                )
        for name, lo, hi in (("neutral_deg", -180.0, 180.0), ("posture_weight", 0.0, 100.0)):
            pairs = getattr(self, name)
            try:
                items = dict(pairs).items()
            except (TypeError, ValueError):
                raise ValueError(
                    f"PlannerOptions.{name} = {pairs!r}; expected pairs (dof, number)"
                ) from None
            for dof, v in items:
                if not isinstance(dof, str):
                    raise ValueError(f"PlannerOptions.{name}: {dof!r} is not a dof name")
                _check_number(f"{name}[{dof!r}]", v, lo, hi, False, False)

    stress_lock: float = 0.9
    release: float = 0.9
    cone_max_deg: float = 80.0
    moment_delta_deg: float = 1.0
    pull_back_deg: float = 2.0
    pull_back_patience: int = 4
    no_progress_steps: int = 120
    max_joint_step_deg: float = 8.0
    static_speed_m_s: float = 0.5
    static_share: float = 0.02
    pull_back_clearance: float = 0.1
    damping: float = 0.02
    moment_measure: str = "limiting"
    seat_contact_m: float = 0.03
    keep_balance: bool = True
    balance_reserve: float = 0.2
    cone_slack_deg: float = 1.0
    relaxed_cone_deg: float = 80.0
    segment_weight: bool = True
    enter_discomfort: bool = True
    pair_hands: bool = True
    hold_stressed: bool = True
    posture_gain: float = 0.3
    posture_pace: str = "progress"
    pace_fallback: bool = True
    neutral_deg: tuple[tuple[str, float], ...] = ()
    posture_weight: tuple[tuple[str, float], ...] = (
        ("ankle", 1.0),
        ("knee", 1.0),
        ("hip", 1.0),
        ("lumbar", 2.0),
    )
    upright_weight: float = 10.0
    close_gain: float = 4.0
    back_lean_limit_deg: float = 10.0
    anticipation: float = 0.6
    timing: str = "smooth"
    peak_hand_speed_m_s: float = 1.3
    peak_level: float = 0.8
    pull_back_first: bool = False
    smooth_share: float = 0.15
    add_joints: bool = True
    jerk_steps: int = 3


TIMINGS = ("smooth", "min_jerk", "rate")
#: Bounds of the numeric options: (low, high, low open, high open).
_BOUNDS = {
    "stress_lock": (0.0, 1.0, False, False),
    "release": (0.0, 1.0, False, False),
    "static_share": (0.0, 1.0, False, False),
    "pull_back_clearance": (0.0, 1.0, False, False),
    "balance_reserve": (0.0, 0.9, False, False),
    "posture_gain": (0.0, 1.0, False, False),
    "upright_weight": (0.0, 100.0, False, False),
    "close_gain": (0.0, 100.0, False, False),
    "back_lean_limit_deg": (0.0, 180.0, False, False),
    "smooth_share": (0.0, 0.5, False, False),
    "anticipation": (0.0, 1.0, False, True),
    "cone_max_deg": (0.0, 90.0, False, True),
    "relaxed_cone_deg": (0.0, 90.0, False, True),
    "moment_delta_deg": (0.0, 10.0, True, False),
    "pull_back_deg": (0.0, 30.0, True, False),
    "max_joint_step_deg": (0.0, 45.0, True, False),
    "static_speed_m_s": (0.0, 10.0, True, False),
    "peak_hand_speed_m_s": (0.0, 10.0, True, False),
    "peak_level": (0.0, 1.0, True, True),
    "damping": (0.0, 1.0, True, False),
    "seat_contact_m": (0.0, 0.5, False, False),
    "cone_slack_deg": (0.0, 30.0, False, False),
}
_FLAGS = (
    "keep_balance",
    "segment_weight",
    "enter_discomfort",
    "pair_hands",
    "hold_stressed",
    "pull_back_first",
    "add_joints",
    "pace_fallback",
)


def _check_number(name: str, v, lo: float, hi: float, open_lo: bool, open_hi: bool) -> None:
    """Refuse ``v`` unless it is a real number (not a truth value) within the bounds."""
    ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(
        v, (bool, np.bool_)
    )
    if ok:
        x = float(v)
        ok = (
            np.isfinite(x)
            and (lo < x if open_lo else lo <= x)
            and (x < hi if open_hi else x <= hi)
        )
    if not ok:
        left, right = "(" if open_lo else "[", ")" if open_hi else "]"
        raise ValueError(
            f"PlannerOptions.{name} = {v!r}; expected a number in {left}{lo:g}, {hi:g}{right}"
        )
