"""The motion strategies (§7, Appendix A.2-A.3).

Two layers. The science: :func:`available_torque` (w1, eq. 16), :func:`reducing_moment`
(w2, eq. 17-19) and :func:`pull_back` (eq. 20-21) return joint weights or increments for one
posture. The step: every strategy the planner runs is a ``propose_*`` function of one
signature, ``(ctx, state, reading, earlier) -> Proposal | None``, registered in
:data:`GOAL_DIRECTED` (tried in order; the first good candidate wins) or as
:data:`RECOVERY` (Pull Back, which moves away from the goal). A new strategy (Added Joints,
Recoil, Jerk: eq. 22-23, whose code the condition monitor reserves) is one more function and
one more entry.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from ..figure import Figure
from ..ik import dls_step
from ..kinematics import jacobian
from ..posture import required_torques, resisting
from .monitor import Condition
from .path import (
    angle_to,
    anticipate,
    blend_in_cone,
    cap_step,
    hand_direction,
    held_increment,
    joint_increment,
    posture_step,
    trunk_lean,
    upright_step,
)
from .state import STEP_SHARE, PlanContext, PlanState, Proposal, Reading

__all__ = [
    "GOAL_DIRECTED",
    "RECOVERY",
    "Proposal",
    "available_torque",
    "most_stressed",
    "pull_back",
    "ratio_gradient",
    "reducing_moment",
    "virtual_displacements",
]


def _unit_max(x: np.ndarray) -> np.ndarray:
    """x / max|x| over the joints (0 where all are 0)."""
    m = np.max(np.abs(x), axis=-1, keepdims=True)
    return np.where(m > 0, x / np.where(m > 0, m, 1.0), 0.0)


def available_torque(
    cond: Condition, goal_dir: np.ndarray, active: np.ndarray, sign: str = "goal"
) -> np.ndarray:
    """w1 (eq. 16) with the stress lock of A.2.2.

    ``w1_i = (τmax_i − |τ_i|) / max_n τmax_n``: the joint with more torque available moves
    more. Stress-locked and inactive joints get 0. The paper gives the size of w1, not its
    sign; ``sign="goal"`` (default) moves each joint the way that brings the hand towards the
    goal (the sign of (Jᵀ ĝ)_i); ``sign`` is kept as the place for other readings.
    """
    avail = np.maximum(cond.tau_max - np.abs(cond.tau), 0.0)
    top = np.max(cond.tau_max, axis=-1, keepdims=True)
    w = avail / np.where(top > 0, top, 1.0)
    if sign == "goal":
        direction = np.sign(np.einsum("...ij,...i->...j", cond.jac, goal_dir))
    else:
        raise ValueError(f"w1 sign {sign!r}; expected 'goal'")
    return np.where(active & ~cond.locked, w * direction, 0.0)


def _perturbed(q: np.ndarray, delta: np.ndarray, lower, upper) -> np.ndarray:
    """Postures (2, n, ..., n): q with joint i moved by +delta_i (row 0) or −delta_i (row 1),
    clipped to the joint limits."""
    n = q.shape[-1]
    eye = np.eye(n)
    step = delta[..., None, :] * eye  # (..., n, n): row i moves joint i
    plus = np.clip(q[..., None, :] + step, lower, upper)
    minus = np.clip(q[..., None, :] - step, lower, upper)
    # move the perturbation axis to the front so that it broadcasts against the body batch
    return np.moveaxis(np.stack([plus, minus]), -2, 1)


def most_stressed(cond: Condition, active: np.ndarray) -> np.ndarray:
    """Index of the active joint with the highest ratio, (...)."""
    return np.argmax(np.where(active, cond.ratio, -1.0), axis=-1)


def virtual_displacements(
    fig: Figure, q: np.ndarray, cond: Condition, delta_rad: float
) -> tuple[np.ndarray, np.ndarray]:
    """The virtual displacements of eq. 18: postures (2, n, ..., n) with joint i moved by
    ±δ [rad] (clipped to its limits) and their static torques [N·m] (2, n, ..., n) under the
    condition's load and seat force."""
    pq = _perturbed(q, np.full(q.shape, delta_rad), fig.body.lower, fig.body.upper)
    return pq, required_torques(fig, pq, cond.load_N, cond.seat_N)


def reducing_moment(
    fig: Figure,
    q: np.ndarray,
    cond: Condition,
    active: np.ndarray,
    delta_rad: float,
    measure: str = "own",
    displaced: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """w2 (eq. 17-19): move the joints whose own moment a small displacement reduces most.

    For each joint i and each sign, τ_dθi = τ(θ ± δθ_i) (eq. 18, with the whole static
    torque: segments included, as the paper's τ_static of eq. 17 generalised to a body with
    mass, unless ``fig.segment_weight`` is False, which is eq. 17 itself), and
    τ_dif,i = |τ_static,i| − |τ_dθi,i|. The sign with the larger reduction is kept:
    ``w2_i = ± τ_dif,i / max_n τ_dif,n`` (eq. 19); joints no displacement relieves get 0. All
    active joints are investigated (the paper names those proximal to the locked joint).

    ``measure="limiting"`` instead scores each displacement by how much it lowers the ratio
    of the most stressed joint (the moment of the stress-locked joint, reduced by any joint).
    ``displaced``, :func:`virtual_displacements` at this posture, saves computing them.
    """
    _, tau = displaced or virtual_displacements(fig, q, cond, delta_rad)
    if measure == "own":
        own = np.diagonal(np.moveaxis(tau, 1, -2), axis1=-2, axis2=-1)  # (2, ..., n)
        dif = np.abs(cond.tau) - np.abs(own)
    elif measure == "limiting":
        worst = most_stressed(cond, active)
        pick = np.broadcast_to(worst[None, None, ..., None], (*tau.shape[:-1], 1))
        t_worst = np.take_along_axis(tau, pick, -1)[..., 0]  # (2, n, ...)
        now = np.take_along_axis(cond.tau, worst[..., None], -1)[..., 0]
        tmax = np.take_along_axis(cond.tau_max, worst[..., None], -1)[..., 0]
        dif = np.moveaxis((np.abs(now) - np.abs(t_worst)) / np.maximum(tmax, 1e-9), 1, -1)
    else:
        raise ValueError(f"reducing-moment measure {measure!r}; expected 'own' or 'limiting'")
    best = np.argmax(dif, axis=0)  # 0: +δ, 1: −δ
    size = np.max(dif, axis=0)
    w = np.where(best == 0, 1.0, -1.0) * np.maximum(size, 0.0)
    return _unit_max(np.where(active, w, 0.0))


def ratio_gradient(
    fig: Figure,
    q: np.ndarray,
    cond: Condition,
    active: np.ndarray,
    delta_rad: float,
    displaced: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """Gradient [1/rad] (..., n) of the most stressed active joint's ratio r = |τ|/τmax, by
    the virtual displacements ±δθ_i of eq. 18 with both τ and τmax recomputed (central
    differences; one-sided at a joint limit); inactive joints get 0. ``displaced``, as for
    :func:`reducing_moment`, saves computing the displacements again."""
    pq, tau = displaced or virtual_displacements(fig, q, cond, delta_rad)
    r = np.abs(tau) / np.maximum(resisting(fig.tau_max(pq), tau), 1e-9)
    worst = most_stressed(cond, active)
    pick = np.broadcast_to(worst[None, None, ..., None], (*r.shape[:-1], 1))
    r_worst = np.moveaxis(np.take_along_axis(r, pick, -1)[..., 0], 1, -1)  # (2, ..., n)
    moved = np.diagonal(pq - q, axis1=1, axis2=-1)  # (2, ..., n): +δ and −δ, as clipped
    span = moved[0] - moved[1]
    grad = np.where(span > 0, (r_worst[0] - r_worst[1]) / np.where(span > 0, span, 1.0), 0.0)
    return np.where(active, grad, 0.0)


def pull_back(
    fig: Figure,
    q: np.ndarray,
    cond: Condition,
    active: np.ndarray,
    step_rad: float,
    effector_links: tuple[int, ...],
) -> tuple[np.ndarray, np.ndarray]:
    """Pull Back (eq. 20-21): joint increments that raise the ultimate available torque.

    The weak joints run from the most stressed active joint to the end effector. Beginning
    with the most stressed, each weak joint tries ±δθ_i and takes the sign that improves its
    ultimate available torque τu = τmax(θ ± δθ_i) − |τ(θ ± δθ_i)| (eq. 20-21) over the current
    value; the next joint towards the end effector does the same from the displaced posture.
    δθ_i = ``step_rad`` · r_i / r_max, so the most stressed joint moves most (A.3.1).

    Returns
    -------
    dq, weak
        Joint increments [rad] (..., n) and the weak-joint mask (..., n).
    """
    body = fig.body
    r = np.where(active, np.minimum(cond.ratio, 1e3), -1.0)
    worst = np.argmax(r, axis=-1)
    path = np.any(body.support[list(effector_links)], axis=0)  # joints on a path to an effector
    below = body.support[:, worst]  # (n, ...): joint j lies at or beyond the worst joint
    weak = active & path & np.moveaxis(below, 0, -1)
    r_max = np.take_along_axis(r, worst[..., None], -1)
    size = step_rad * np.clip(r / np.where(r_max > 0, r_max, 1.0), 0.0, 1.0)
    qd = np.array(q, dtype=float)
    eye = np.eye(q.shape[-1])
    for j in range(q.shape[-1]):  # topological order: parents precede children
        if not weak[..., j].any():
            continue
        step = size[..., j, None] * eye[j]
        trial = np.stack([qd, qd + step, qd - step])  # (3, ..., n)
        trial = np.clip(trial, body.lower, body.upper)
        tau = required_torques(fig, trial, cond.load_N, cond.seat_N)
        tmax = resisting(fig.tau_max(trial), tau)
        ultimate = tmax[..., j] - np.abs(tau[..., j])  # (3, ...)
        pick = np.argmax(ultimate, axis=0)  # 0 keeps the joint where it is
        moved = np.take_along_axis(trial, pick[None, ..., None], 0)[0]
        qd = np.where(weak[..., j, None], moved, qd)
    return qd - q, weak


# -- the strategies as the planner runs them: one signature, registered below ---------------
def outward(q, w, lower, upper) -> np.ndarray:
    """w with the joints that sit on a limit and would push past it set to 0."""
    return np.where(((q <= lower + 1e-9) & (w < 0)) | ((q >= upper - 1e-9) & (w > 0)), 0.0, w)


def upright(ctx: PlanContext, qc: np.ndarray, now: np.ndarray) -> np.ndarray:
    """(k, B): candidates ``qc`` (k, B, n) that keep the trunk within
    ``opt.back_lean_limit_deg`` behind vertical, or at least do not lean it further back
    than it leans ``now`` [rad] (B,) (``Reading.lean``). A person lifting does not arch
    back beyond a few degrees to reach with the arms (issue 14's 10°); the paper's figure
    had no such limit (180°)."""
    limit = -np.radians(ctx.opt.back_lean_limit_deg)
    if limit <= -np.pi or "upper_trunk" not in ctx.fig.body.points:
        return np.ones(qc.shape[:-1], dtype=bool)
    lean = trunk_lean(ctx.fig, qc, gradient=False)
    return (lean >= limit) | (lean >= now - 1e-9)


def reserve_m(ctx: PlanContext) -> np.ndarray:
    """How far inside the feet's edges the functional base of support lies [m] (B,):
    ``balance_reserve`` of half the foot's length."""
    heel, toe = ctx.fig.support_x[..., 0], ctx.fig.support_x[..., 1]
    return ctx.opt.balance_reserve * 0.5 * (toe - heel)


def steady(ctx: PlanContext, c: Condition, now: Condition) -> np.ndarray:
    """Balance kept: the centre of pressure stays inside the functional base of support
    (:func:`reserve_m`; or the seat carries), or at least does not move further out than
    ``now``."""
    inside = c.margin_m >= reserve_m(ctx)
    return inside | (c.margin_m >= now.margin_m) | (c.seat_N > 0)


def rm_limit(ctx: PlanContext, state: PlanState, reading: Reading) -> np.ndarray:
    """Reducing Moment's comfort limit (B,): cl, or in discomfort the current comfort (it
    never raises the comfort there), capped at 1."""
    return np.where(reading.discomfort, np.minimum(state.cond.comfort, 1.0), ctx.cl)


def _weighted(ctx, state, reading, kind, w, cone, free, limit) -> Proposal:
    """The path planning scheme for a weighting ``w`` (B, n): the hand direction (eq. 2) in a
    cone of half-angle ``cone`` [rad] (none where ``free``), the joint increments at the full
    and a third of the hand step, and the monitor at both; ``good`` where the realised step
    stays in the cone (with ``opt.cone_slack_deg``), approaches the goal, keeps balance and
    stays within the comfort ``limit`` (B,)."""
    cond, q, opt = state.cond, state.q, ctx.opt
    d, length = hand_direction(cond.jac, w, reading.gdir, cone, free)
    d = anticipate(d, state.direction, opt.anticipation, reading.gdir, cone, free)
    if opt.close_gain > 0:
        # a heavier load is carried closer to the body (§9, Figure A4): the direction leans
        # towards the vertical over the feet, by the load's share of body weight
        share = np.minimum(opt.close_gain * state.load / ctx.weight_N, 0.9)
        toward = np.zeros_like(d)
        toward[:, 0] = -np.sign(cond.hand[:, 0])
        d = blend_in_cone(d, toward, share, reading.gdir, cone, free)
    share = STEP_SHARE[:, None]
    dq = joint_increment(
        cond.jac,
        np.repeat(w[None], 2, axis=0),
        np.repeat(d[None], 2, axis=0),
        reading.h * share,
        opt.damping,
        ctx.max_joint,
        q,
        (ctx.lower, ctx.upper),
        ctx.pair,
    )
    if opt.posture_gain > 0:
        # while a seat carries the body, leaning and rising decide the posture (§9)
        seated = (cond.seat_N > 0)[:, None]
        movable = (ctx.active & ~_locked(ctx, cond) & ~seated).astype(float)
        weight = ctx.posture_w[None]
        if opt.posture_pace == "progress":
            # coordinated joints: each step corrects the share of the deviation that the
            # step covers of the hand's remaining distance, so the posture arrives as the
            # hand does (e ∝ distance left), not within the first few steps; never more than
            # the fixed share, or the last steps (h ≈ d) would turn the path's corner at once
            left = np.minimum(opt.posture_gain, reading.h / np.maximum(reading.dist, 1e-9))
            weight = weight / opt.posture_gain * left[:, None]
        toward = posture_step(cond.jac, q, ctx.neutral, weight, movable, opt.damping)
        if opt.upright_weight > 0 and "upper_trunk" in ctx.fig.body.points:
            up = opt.posture_gain * opt.upright_weight
            toward = toward + upright_step(
                cond.jac, reading.lean, reading.lean_grad, up, movable, opt.damping
            )
        dq = cap_step(dq + share[..., None] * toward, ctx.max_joint)
    qc = np.clip(q + dq @ ctx.pair.T, ctx.lower, ctx.upper)
    cc = ctx.monitor_at(qc, state)
    closer = np.linalg.norm(ctx.goal - cc.hand, axis=-1) < reading.dist - 1e-6
    # the realised hand motion (not only its linear prediction) must stay in the cone
    turn = angle_to(cc.hand - cond.hand, reading.gdir)
    fits = (length > 1e-9) & (turn <= np.where(free, np.pi, cone) + ctx.slack)
    good = fits & closer & (cc.comfort <= limit)
    kept = None
    if opt.keep_balance:
        kept = steady(ctx, cc, cond)
        good &= kept
    good &= upright(ctx, qc, reading.lean)
    strategy = "available_torque" if kind == "available_torque" else "reducing_moment"
    return Proposal(kind, strategy, qc, cc, good, fits, closer, kept)


def _locked(ctx: PlanContext, cond: Condition) -> np.ndarray:
    """Stress-locked joints (A.2.2); with paired hands a pair with a locked side is locked."""
    return (cond.locked @ ctx.pair.T) > 0 if ctx.paired else cond.locked


def propose_available_torque(ctx, state, reading, earlier=None) -> Proposal:
    """Available Torque (eq. 16, A.2.2): w1 towards the goal within the pe cone and below
    cl. A pair moves as one, so a pair with a stress-locked side is locked."""
    cond = dataclasses.replace(state.cond, locked=_locked(ctx, state.cond))
    w1 = outward(state.q, available_torque(cond, reading.gdir, ctx.active), ctx.lower, ctx.upper)
    b = len(state.q)
    limit = ctx.cl - 1e-12
    return _weighted(
        ctx, state, reading, "available_torque", w1, ctx.half, np.zeros(b, bool), limit
    )


def propose_reducing_moment(ctx, state, reading, earlier=None) -> Proposal:
    """Reducing Moment (eq. 17-19): w2 in the relaxed cone (§8), below cl or, in
    discomfort, without raising the comfort.

    Seated, the moment to reduce is the one of rising (the weight with the seat let go: the
    paper's force trajectory of the chair rise is the body weight, §9): until rising is
    comfortable, joints whose move would lift the seat point are left out, and a body that
    cannot rise yet leans free of the cone, judged by the moment of rising it reduces.
    """
    fig, q, opt = ctx.fig, state.q, ctx.opt
    rising = reading.rising
    w2 = reducing_moment(
        fig, q, rising, ctx.active, ctx.delta, opt.moment_measure, reading.displaced
    )
    if fig.seat is not None:
        rise_rate = np.swapaxes(jacobian(fig.body, q, fig.seat), -1, -2)[..., 2]  # [m/rad]
        gap = fig.seat_gap(q)[:, None] + rise_rate * w2 * ctx.max_joint
        lifts = gap > opt.seat_contact_m
        w2 = np.where(lifts & (rising.comfort >= ctx.cl)[:, None], 0.0, w2)
    w2 = outward(q, w2, ctx.lower, ctx.upper)
    limit = rm_limit(ctx, state, reading)
    p = _weighted(ctx, state, reading, "reducing_moment", w2, ctx.relaxed, reading.leaning, limit)
    if reading.leaning.any():
        b = len(q)
        lean = ctx.monitor(p.q, state.load, seat_N=np.zeros(b), with_jacobian=False)
        eased = p.fits & (lean.comfort < rising.comfort - 1e-4) & (p.cond.comfort <= limit)
        p.good = np.where(reading.leaning, eased, p.good)
    return p


def propose_held(ctx, state, reading, earlier) -> Proposal | None:
    """Reducing Moment's last resort (``opt.hold_stressed``), where no earlier candidate is
    good: approach the goal while holding the most stressed joint's ratio to first order ("the
    joint tries to avoid stress lock while trying to reach a goal", §7); in discomfort the
    step also brings that ratio back towards cl. Solved in the paired joints' subspace, so
    that pairing keeps the ratio held."""
    cond, q, opt, pair = state.cond, state.q, ctx.opt, ctx.pair
    need = reading.run & ~earlier.any_good & ~reading.leaning & ~(cond.seat_N > 0)
    if not (opt.hold_stressed and need.any()):
        return None
    share = STEP_SHARE[:, None]
    worst = most_stressed(cond, ctx.active)
    r_worst = np.take_along_axis(cond.ratio, worst[:, None], -1)[:, 0]
    back = np.minimum(0.0, ctx.cl - r_worst) * share
    grad = ratio_gradient(ctx.fig, q, cond, ctx.active, ctx.delta, reading.displaced)
    dh = held_increment(
        cond.jac @ pair,
        grad @ pair,
        ctx.active.astype(float),
        reading.gdir,
        reading.h * share,
        opt.damping,
        ctx.max_joint,
        back,
        q,
        (ctx.lower, ctx.upper),
        pair,
    )
    qh = np.clip(q + dh @ pair.T, ctx.lower, ctx.upper)
    ch = ctx.monitor_at(qh, state)
    turn = angle_to(ch.hand - cond.hand, reading.gdir)
    good = (
        (turn <= ctx.relaxed + ctx.slack)
        & (np.linalg.norm(ctx.goal - ch.hand, axis=-1) < reading.dist - 1e-6)
        & (ch.comfort <= rm_limit(ctx, state, reading))
        & need
    )
    if opt.keep_balance:
        good &= steady(ctx, ch, cond)
    good &= upright(ctx, qh[None], reading.lean)[0]
    return Proposal("held", "reducing_moment", qh, ch, good)


def propose_into_discomfort(ctx, state, reading, earlier) -> Proposal | None:
    """Reducing Moment into discomfort (``opt.enter_discomfort``): where no comfortable step
    approaches the goal, its candidates may step to cl ≤ r < 1 ("a path towards the goal is
    still possible as long as the maximum strength is not surpassed", §7; discomfort is the
    zone of Reducing Moment and Pull Back, §8, Figure 4)."""
    if not ctx.opt.enter_discomfort:
        return None
    rm = earlier.find("reducing_moment")
    bold = rm.fits & rm.closer & (rm.cond.comfort < 1.0) & upright(ctx, rm.q, reading.lean)
    if rm.steady is not None:
        bold &= rm.steady
    stuck = ~earlier.any_good & ~reading.discomfort & ~reading.leaning
    return Proposal("into_discomfort", "reducing_moment", rm.q, rm.cond, bold & stuck)


def propose_pull_back(ctx, state, reading, earlier=None) -> Proposal:
    """Pull Back (eq. 20-21, A.3.1): the posture that moves the hand away from the goal.

    Four variants are checked in one monitor call: the raw Pull Back step; the step with the
    smallest weak-joint correction that turns the hand away from the goal; that correction
    made without the most stressed joint (so it cannot undo that joint's move); and the
    correction made by every other active joint (when the most stressed joint is the one next
    to the hand, the weak joints alone cannot move it away). Among those that realise a motion
    away from the goal, the one of lowest comfort is ``good``, if it loses no comfort or stays
    within cl (else Pull Back has failed at this posture and nothing is good).
    """
    fig, q, cond, opt = ctx.fig, state.q, state.cond, ctx.opt
    gdir, dist = reading.gdir, reading.dist
    b = len(q)
    dq, weak = pull_back(fig, q, cond, ctx.active, np.radians(opt.pull_back_deg), ctx.links)
    dx = np.einsum("bij,bj->bi", cond.jac, dq)
    towards = np.sum(dx * gdir, -1) + opt.pull_back_clearance * np.linalg.norm(dx, axis=-1)
    fix = np.where((towards > 0)[:, None], -towards[:, None] * gdir, 0.0)
    lam = np.full(b, opt.damping)
    worst = most_stressed(cond, ctx.active)
    stressed = np.arange(q.shape[-1]) == worst[:, None]
    others = weak & ~stressed
    variants = np.stack(
        [
            dq,
            dq + dls_step(cond.jac, weak.astype(float), fix, lam),
            dq + dls_step(cond.jac, others.astype(float), fix, lam),
            dq + dls_step(cond.jac, (ctx.active & ~stressed).astype(float), fix, lam),
        ]
    )
    variants = variants @ ctx.pair.T
    variants = cap_step(variants, ctx.max_joint)
    qv = np.clip(q + variants, fig.body.lower, fig.body.upper)
    cv = ctx.monitor(qv, state.load)
    goal = cond.hand + gdir * dist[:, None]
    away = np.linalg.norm(goal - cv.hand, axis=-1) > dist + 1e-9
    score = np.where(away & upright(ctx, qv, reading.lean), cv.comfort, np.inf)
    pick = np.argmin(score, axis=0)
    after = np.take_along_axis(score, pick[None], 0)[0]
    ok = (after <= cond.comfort + 1e-12) | (after < np.asarray(ctx.cl))
    good = (np.arange(len(qv))[:, None] == pick) & ok
    return Proposal("pull_back", "pull_back", qv, cv, good)


Propose = Callable[..., "Proposal | None"]

#: The goal-directed strategies a step tries, in order of preference; each sees the proposals
#: before it (``earlier``). Added Joints, Recoil and Jerk would follow as one more entry.
GOAL_DIRECTED: tuple[Propose, ...] = (
    propose_available_torque,
    propose_reducing_moment,
    propose_held,
    propose_into_discomfort,
)
#: The strategy of discomfort that moves away from the goal (§7: Pull Back).
RECOVERY: Propose = propose_pull_back
