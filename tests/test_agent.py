"""sass.agent: agents are read-only values with a short repr; stack keeps one database."""

from __future__ import annotations

import numpy as np
import pytest

from sass import agent_from_spec, load_database, sample_population, stack


def test_agent_arrays_are_read_only(db):
    a = agent_from_spec("M50", db=db)
    with pytest.raises(ValueError):
        a.residual[0] = 0.0
    with pytest.raises(ValueError):
        a.stature[...] = 2.0
    s = a.strength("knee", "extension", np.zeros(len(db.dofs)))
    with pytest.raises(ValueError):
        s.tau_max[...] = 0.0


def test_repr_is_short(db):
    assert len(repr(agent_from_spec("F50", db=db))) < 120
    assert "population of shape (30,)" in repr(sample_population(30, seed=0, db=db))


def test_residual_is_what_remains(db):
    """One vocabulary: fatigue is what is lost, residual what remains (docs/glossary.md)."""
    a = agent_from_spec("male:50,fatigue=0.3", db=db)
    np.testing.assert_allclose(a.residual, 0.7)
    np.testing.assert_allclose(agent_from_spec("M50", db=db).with_residual(0.7).residual, 0.7)


def test_stack_refuses_agents_of_two_databases(db, data_copy):
    other = load_database(data_copy)
    with pytest.raises(ValueError, match="one database"):
        stack([agent_from_spec("M50", db=db), agent_from_spec("M50", db=other)])
