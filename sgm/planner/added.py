"""The fourth family of strategies (§7, A.3.2): Added Joints, Recoil and Jerk.

"When the three modes, Available Torque, Reducing Moment, and Pull Back have been exhausted
and an agent still cannot complete a task, it is obvious that the active joints (the joints
that were initially assigned to the task) cannot supply sufficient strength" (§7). Then:

- **Added Joints**: the condition monitor activates the task's inactive joints it may add
  (``Task.added_joints``), the one with the most ultimate available torque τmax − |τ| first
  (with its other-side pair when two hands hold one load). The step that adds them does not
  move.
- **Recoil** "is similar to Pull Back ... except that it involves only the added joints"
  (A.3.2): Pull Back's eq. 20-21 over the added joints, under the recoil load of eq. 23,
  F_recoil = F_t + (F_t − (Jᵀ)†τ_s), until the added joints satisfy the static force
  condition τ_add ≥ JᵀF_recoil (eq. 22). The force the active joints can supply, (Jᵀ)†τ_s, is
  the load at which the first of them reaches cl·τmax (the load acts along gravity, so the
  pseudo-inverse is along that line).
- **Jerk**: then ``opt.jerk_steps`` steps towards the goal with every active joint, within
  τmax rather than cl·τmax; their timing keeps the torques with the inertial terms within
  JERK_LEVEL·τmax (``rate``), since "during jerking discomfort is intensified" (§7).

After the jerk the other strategies go on with the larger active set; exhausted again, the
monitor adds the next joint, and with none left the plan is aborted with the reason.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .monitor import ADDED_JOINTS, JERK, RECOIL
from .path import cap_step
from .state import PlanContext, PlanState, Proposal, Reading
from .strategies import _weighted, available_torque, outward, pull_back, steady

__all__ = ["JERK_LEVEL", "after_step", "begin_step", "phase_choice", "propose_jerk"]

#: The share of τmax a jerk's torques with the inertial terms may reach: just short of the
#: maximum, so that no point of a plan reports a ratio of 1 (a modelling choice).
JERK_LEVEL = 0.99


def supplied_load(ctx: PlanContext, state: PlanState, active: np.ndarray) -> np.ndarray:
    """The load [N] (B,) the ``active`` joints (B, n) can hold at the current posture within
    cl·τmax: (Jᵀ)†τ_s of eq. 23 for a load along gravity. The torques are affine in the
    load, τ(L) = τ(0) + L·g, so each joint's share is found in closed form."""
    bare = ctx.monitor(state.q, np.zeros(len(state.q)), with_jacobian=False)
    cond = state.cond
    load = np.maximum(cond.load_N, 1e-9)
    per_newton = (cond.tau - bare.tau) / load[:, None]
    bound = np.sign(cond.tau) * ctx.cl[:, None] * cond.tau_max
    grows = per_newton * np.sign(cond.tau) > 1e-12
    share = np.where(grows, (bound - bare.tau) / np.where(grows, per_newton, 1.0), np.inf)
    share = np.where(active, share, np.inf).min(-1)
    return np.clip(share, 0.0, cond.load_N)


def _recoil_ratio(ctx: PlanContext, state: PlanState, q: np.ndarray) -> np.ndarray:
    """The highest ratio of the added joints under the recoil load, at postures ``q``."""
    cond = ctx.monitor(q, state.recoil_load, with_jacobian=False)
    return np.where(state.added, cond.ratio, 0.0).max(-1)


def begin_step(ctx: PlanContext, state: PlanState) -> None:
    """Recoil ends where the added joints satisfy eq. 22 (a ratio below 1 under F_recoil):
    the jerk begins."""
    if not state.recoil.any():
        return
    done = state.recoil & (_recoil_ratio(ctx, state, state.q) < 1.0)
    state.recoil &= ~done
    state.jerk_left = np.where(done, ctx.opt.jerk_steps, state.jerk_left)


def propose_recoil(ctx: PlanContext, state: PlanState, reading: Reading, earlier=None):
    """Recoil (A.3.2): Pull Back's step (eq. 20-21) over the added joints only, under the
    recoil load; good where it lowers the added joints' ratio under that load, keeps every
    ratio under the actual load below 1 and keeps balance."""
    if not state.recoil.any():
        return None
    recoil = ctx.monitor(state.q, state.recoil_load)
    dq, _ = pull_back(
        ctx.fig, state.q, recoil, state.added, np.radians(ctx.opt.pull_back_deg), ctx.links
    )
    dq = cap_step(np.where(state.added, dq, 0.0), ctx.max_joint)
    qr = np.clip(state.q + dq, ctx.lower, ctx.upper)[None]
    cr = ctx.monitor_at(qr, state)
    lower = _recoil_ratio(ctx, state, qr[0]) < _recoil_ratio(ctx, state, state.q) - 1e-6
    good = state.recoil & lower & (cr.comfort[0] < 1.0)
    if ctx.opt.keep_balance:
        good &= steady(ctx, cr, state.cond)[0]
    return Proposal("recoil", "recoil", qr, cr, good[None])


def propose_jerk(ctx: PlanContext, state: PlanState, reading: Reading, earlier=None):
    """Jerk (§7): Available Torque's weighting over every active joint, added ones included,
    in the relaxed cone, within τmax rather than cl·τmax."""
    if not (state.jerk_left > 0).any():
        return None
    w1 = available_torque(state.cond, reading.gdir, ctx.active)
    w1 = outward(state.q, w1, ctx.lower, ctx.upper)
    free = np.zeros(len(state.q), dtype=bool)
    p = _weighted(ctx, state, reading, "available_torque", w1, ctx.relaxed, free, 1.0 - 1e-6)
    p.good &= (state.jerk_left > 0)[None]
    return dataclasses.replace(p, kind="jerk", strategy="jerk")


#: The family's proposals, after the goal-directed ones.
FAMILY = (propose_recoil, propose_jerk)


@dataclasses.dataclass(frozen=True, eq=False)
class Phase:
    """Per member: the family's strategy code for this step (−1: none), the candidate row it
    takes, and whether Recoil failed (no step lowers the added joints' ratio)."""

    code: np.ndarray
    row: np.ndarray
    failed: np.ndarray


def phase_choice(ctx: PlanContext, state: PlanState, cands) -> Phase:
    """Members in Recoil take its step; in Jerk, the jerk's step if it is good (else the jerk
    is over and the other strategies choose)."""
    b = len(state.q)
    code, row, failed = np.full(b, -1), np.zeros(b, dtype=int), np.zeros(b, dtype=bool)
    good = cands.good
    for kind, strategy, members in (
        ("recoil", RECOIL, state.recoil),
        ("jerk", JERK, state.jerk_left > 0),
    ):
        rows = np.flatnonzero(cands.rows(kind=kind))
        if not len(rows):
            continue
        ok = members & good[rows[0]]
        code, row = np.where(ok, strategy, code), np.where(ok, rows[0], row)
        if kind == "recoil":
            failed = members & ~ok
        else:
            state.jerk_left = np.where(members & ~ok, 0, state.jerk_left)
    return Phase(code, row, failed)


def can_add(ctx: PlanContext) -> np.ndarray:
    """(B,): a joint is left to add."""
    return (ctx.addable & ~ctx.active).any(-1)


def after_step(ctx: PlanContext, state: PlanState, strategy: np.ndarray) -> PlanContext:
    """Activate joints for the members whose step was Added Joints (the most ultimate
    available torque first, with its pair), start their Recoil, count the jerk down; the
    context with the new active set."""
    state.jerk_left = np.where(strategy == JERK, state.jerk_left - 1, state.jerk_left)
    adding = strategy == ADDED_JOINTS
    if not adding.any():
        return ctx
    cond = state.cond
    spare = np.where(ctx.addable & ~ctx.active, cond.tau_max - np.abs(cond.tau), -np.inf)
    first = np.argmax(spare, axis=-1)
    new = (np.arange(state.q.shape[-1]) == first[:, None]) & adding[:, None]
    new = (new.astype(float) @ ctx.pair.T > 0) & ctx.addable  # a pair is added together
    supplied = supplied_load(ctx, state, ctx.active)
    state.added |= new
    state.recoil |= adding
    # eq. 23 along gravity: F_recoil = F_t + (F_t − (Jᵀ)†τ_s)
    state.recoil_load = np.where(adding, 2.0 * state.load - supplied, state.recoil_load)
    state.since_best = np.where(adding, 0, state.since_best)
    state.pb_stall = np.where(adding, 0, state.pb_stall)
    state.in_pb &= ~adding
    return dataclasses.replace(ctx, active=ctx.active | state.added)
