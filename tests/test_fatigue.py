"""sass.fatigue: the 3CC-r step's invariants and ``advance`` wired through Agent.residual."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sass import agent_from_spec
from sass.fatigue import FatigueState, advance, step

fraction = st.floats(0.0, 1.0)


@settings(max_examples=200, deadline=None)
@given(
    ma=fraction,
    split=fraction,
    target=fraction,
    f=st.floats(0.0, 0.05),
    rr=st.floats(0.0, 0.05),
    r=st.floats(1.0, 30.0),
    dt=st.floats(1e-4, 0.01),
)
def test_compartments_sum_to_one_and_stay_non_negative(ma, split, target, f, rr, r, dt):
    """Xia & Frey-Law (2008): M_A + M_R + M_F = 1 always, each ≥ 0 for steps ≤ 0.01 s."""
    mr = (1 - ma) * split
    state = FatigueState(np.array(ma), np.array(mr), np.array(1 - ma - mr))
    for _ in range(50):
        state = step(state, target, f, rr, r, dt)
        total = state.active + state.resting + state.fatigued
        assert total == pytest.approx(1.0, abs=1e-12)
        assert min(state.active, state.resting, state.fatigued) >= -1e-12


def test_advance_fatigues_a_working_group_and_only_it(db):
    agent = agent_from_spec("M50", db=db)
    work = np.zeros(len(db.groups))
    gi = [g.name for g in db.groups].index("elbow_flexion")
    work[gi] = 0.5
    tired = advance(agent, work, 60.0)  # a minute at half of maximum
    assert tired.residual[gi] < 0.95 and np.all(np.delete(tired.residual, gi) == 1.0)
    s = tired.fatigue_state
    np.testing.assert_allclose(s.active + s.resting + s.fatigued, 1.0, atol=1e-12)
    # τmax follows the residual capacity
    q = np.zeros(len(db.dofs))
    fresh = agent.tau_max("elbow", "flexion", q)
    assert float(tired.tau_max("elbow", "flexion", q)) == pytest.approx(
        float(fresh) * tired.residual[gi]
    )
    rested = advance(tired, np.zeros(len(db.groups)), 600.0)  # ten minutes' rest recovers
    assert rested.residual[gi] > tired.residual[gi]


def test_advance_starts_from_the_agents_residual(db):
    agent = agent_from_spec("male:50,fatigue=0.3", db=db)
    assert np.allclose(agent.residual, 0.7)
    same = advance(agent, np.zeros(len(db.groups)), 0.0)
    np.testing.assert_allclose(same.residual, 0.7)
    with pytest.raises(ValueError, match="dt"):
        advance(agent, 0.0, -1.0)
