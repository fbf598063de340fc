"""Every picture the CLI writes is non-trivial: not one colour, and the expected lines.

The PNG files are read back with ``matplotlib.image.imread``; the lines are counted on the
figure objects that the plotting functions return (the same functions the commands call),
and the plotted data are compared with the numbers they stand for.
"""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from matplotlib.colors import to_hex
from matplotlib.image import imread

from sass import agent_from_spec, make_agent
from sgm.cli.main import main

AGENTS = ("F05", "F50", "M50", "M95")


def run(*args):
    r = CliRunner().invoke(main, list(args), catch_exceptions=False)
    assert r.exit_code in (0, 3), r.output
    return r


def assert_non_trivial(path: Path) -> np.ndarray:
    """The PNG holds a drawing: many colours, and ink (non-white) on at least 2 % of it."""
    img = imread(path)
    assert img.ndim == 3 and img.shape[0] > 200 and img.shape[1] > 200
    rgb = img[..., :3].reshape(-1, 3)
    colours = np.unique((rgb * 255).round().astype(np.uint8), axis=0)
    assert len(colours) > 20, f"{path.name}: only {len(colours)} colours"
    ink = (rgb < 0.9).any(axis=1).mean()
    assert ink > 0.02, f"{path.name}: {ink:.1%} of it is drawn"
    return img


# -- sass curves ------------------------------------------------------------------------------
def test_curves_one_agent_png_and_lines(tmp_path, db):
    from sass.plots import curve_figure

    out = tmp_path / "knee.png"
    run("sass", "curves", "--agent", "M50", "--dof", "knee", "-o", str(out))
    assert_non_trivial(out)
    fig = curve_figure(agent_from_spec("M50", db=db), "knee", np.zeros(len(db.dofs)))
    # flexion at three hip angles (it depends on the hip), extension once
    assert len(fig.axes) == 1 and len(fig.axes[0].get_lines()) == 4


def test_curves_agents_png(tmp_path):
    out = tmp_path / "elbow.png"
    run("sass", "curves", "--agents", ",".join(AGENTS), "--dof", "elbow", "-o", str(out))
    img = assert_non_trivial(out)
    assert img.shape[1] > img.shape[0]  # two panels side by side


def test_curves_agents_one_line_per_agent_per_direction(db):
    """Each panel: one line per agent, its data the agent's own τmax over the range of
    motion; a band per sex whose lower edge is the population's 5th percentile (F05)."""
    from sass.plots import agents_curve_figure

    agents = [agent_from_spec(s, db=db) for s in AGENTS]
    q = np.zeros(len(db.dofs))
    q[db.dof_index("shoulder")] = np.radians(45)
    fig = agents_curve_figure(agents, "elbow", q)
    assert [ax.get_title() for ax in fig.axes] == ["elbow flexion", "elbow extension"]
    assert "Elbow strength of F05, F50, M50, M95" in fig.get_suptitle()
    assert "shoulder held at 45°" in fig.get_suptitle()
    assert "[N·m]" in fig.axes[0].get_ylabel() and "[deg]" in fig.axes[0].get_xlabel()
    for ax in fig.axes:
        direction = ax.get_title().split()[1]
        lines = ax.get_lines()
        assert [line.get_label().split()[0] for line in lines] == list(AGENTS)
        for agent, line in zip(agents, lines, strict=True):
            theta = np.radians(line.get_xdata())
            Q = np.repeat(q[None, :], theta.size, axis=0)
            Q[:, db.dof_index("elbow")] = theta
            tau = agent.strength("elbow", direction, Q, warn=False).tau_max
            np.testing.assert_allclose(line.get_ydata(), tau, rtol=1e-12)
        bands = {c.get_label(): c for c in ax.collections if "population" in c.get_label()}
        assert sorted(bands) == [
            "female 18-25: P5–P95 of the population",
            "male 18-25: P5–P95 of the population",
        ]
        female = bands["female 18-25: P5–P95 of the population"].get_paths()[0].vertices
        # fill_between's outline: the lower edge (vertices 1..241), then the upper reversed
        np.testing.assert_allclose(female[1:242, 0], lines[0].get_xdata())
        np.testing.assert_allclose(female[1:242, 1], lines[0].get_ydata(), rtol=1e-9)  # F05
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend[:2] == [
        "female 18-25: P5–P95 of the population",
        "male 18-25: P5–P95 of the population",
    ]
    assert "F05 (female, P5)" in legend and "M95 (male, P95)" in legend


def test_band_edges_are_the_percentile_agents(db):
    """The band is the population's P5 and P95, as ``sass.make_agent`` builds them."""
    from sass.plots import BAND_PERCENTILES, agents_curve_figure

    fig = agents_curve_figure([agent_from_spec("M50", db=db)], "knee", np.zeros(len(db.dofs)))
    ax = fig.axes[1]  # extension: no neighbour
    (band,) = [c for c in ax.collections if "population" in c.get_label()]
    v = band.get_paths()[0].vertices
    Q = np.zeros((241, len(db.dofs)))
    Q[:, db.dof_index("knee")] = np.radians(ax.get_lines()[0].get_xdata())
    for p, edge in zip(BAND_PERCENTILES, (v[1:242, 1], v[243:484, 1][::-1]), strict=True):
        tau = make_agent(db=db, sex="M", percentile=p).strength("knee", "extension", Q).tau_max
        np.testing.assert_allclose(edge, tau, rtol=1e-9)


# -- sgm plan: path.png -----------------------------------------------------------------------
@pytest.fixture(scope="module")
def planned(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("plan") / "out"
    run("plan", "lift-middle-shelf", "--agent", "M50", "--load", "20N", "--out", str(out))
    return out


def test_plan_path_png_is_non_trivial(planned):
    img = assert_non_trivial(planned / "path.png")
    assert img.shape[0] > img.shape[1]  # the sagittal view, taller than wide


def test_plan_path_figure_lines(planned):
    """Six stick figures (start, four between, end), one hand-path segment per step in its
    strategy's colour, the goal and the floor: the segments join up to the plan's hand
    path."""
    from sgm.report.paths import STRATEGY_COLOURS, PathView, path_figure

    result = pickle.loads((planned / "result.pkl").read_bytes())
    v = PathView.from_result(result, 0)
    fig = path_figure(result, 0)
    lines = fig.axes[0].get_lines()
    per_figure = 1 + sum(p >= 0 for p in v.parent) + len(v.points) + 1  # foot, bones, dots
    assert len(lines) == 6 * per_figure + v.steps + 1 + 1  # the goal's star, the floor
    colours = set(STRATEGY_COLOURS.values())
    hand = [line for line in lines if to_hex(line.get_color()) in colours]
    assert len(hand) == v.steps
    xz = np.vstack([np.column_stack(line.get_data())[:1] for line in hand])
    np.testing.assert_allclose(xz, v.hand[: v.steps, [0, 2]])
    np.testing.assert_allclose(np.column_stack(hand[-1].get_data())[1], v.hand[v.steps, [0, 2]])
    used = {to_hex(STRATEGY_COLOURS[str(s)]) for s in v.strategy[1 : v.steps + 1]}
    assert {to_hex(line.get_color()) for line in hand} == used


def test_the_legend_names_the_end_effector(db):
    """A lift's path is the hand's; the chair rise's is the upper trunk's (its end effector),
    and the legend says so."""
    from sgm.planner import plan
    from sgm.report.paths import path_figure

    m50 = agent_from_spec("M50", db=db)
    for task, word in (("rise-from-chair", "upper trunk"), ("lift-top-shelf", "hand")):
        r = plan(task, m50)
        labels = [t.get_text() for t in path_figure(r, 0).axes[0].get_legend().get_texts()]
        strategies = [t for t in labels if ":" in t]
        assert strategies and all(t.startswith(f"{word}: ") for t in strategies), labels
