"""Validation against measured human motion (issue 14; docs/validation.md).

The measured squats are OpenCap's ``squats1`` (Uhlrich et al. 2023, PLoS Comput Biol 19(10):
e1011462), from github.com/stanfordnmbl/opencap-processing (Apache-2.0); the excerpt and its
sources are in tests/data/validation/. The first rise is planned for most checks, all five
for issue 14's target (as ``bench/validation.py`` does). Every number below is a regression
("golden") value computed by ``bench/validation.py`` on this data, not a published one.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
JOINTS = ("ankle", "knee", "hip", "lumbar", "shoulder", "elbow")


def _bench():
    # bench/ is not a package: load the script by its path
    spec = importlib.util.spec_from_file_location("validation", ROOT / "bench" / "validation.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # dataclasses look their module up while the class is made
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def bench():
    return _bench()


@pytest.fixture(scope="module")
def rise1(bench):
    """The first rise, per method: the row of ``bench.validation.compare``."""
    table, _ = bench.compare(only=[0])
    return {m: row for m, row in table.set_index("method").iterrows()}


def test_the_excerpt_has_five_rises_of_measured_length(bench):
    """Golden: the five rises' durations [s] as segmented (knee peak until knee, hip and
    lumbar spine are each within 2 % of their standing flexion; the knee alone gave 0.60,
    0.56, 0.61, 0.64, 0.69 s), and each starts deep (knee > 75°) and ends standing (knee,
    hip and lumbar spine below 8°)."""
    fig = bench.subject_figure()
    trials = bench.measured_rises(fig)
    np.testing.assert_allclose(
        [tr.t[-1] for tr in trials], [0.71, 0.70, 0.74, 0.74, 0.79], atol=0.011
    )
    knee = fig.joint_names.index("knee")
    for tr in trials:
        assert np.degrees(tr.q[0, knee]) > 75.0
        assert (np.degrees(tr.q[-1, knee : knee + 3]) < 8.0).all()
    first = bench.measured_rises(fig, standing=("knee",))
    assert all(a.t[-1] < b.t[-1] for a, b in zip(first, trials, strict=True))


def test_minimum_jerk_baseline_golden(rise1):
    """Golden, from the data and the reading alone (no planner): the minimum-jerk
    interpolation's RMSE against rise 1 [deg]; it ends on the measured posture."""
    row = rise1["min_jerk"]
    golden = {"ankle": 1.934, "knee": 2.695, "hip": 3.636, "lumbar": 4.257,
              "shoulder": 3.997, "elbow": 1.464}  # fmt: skip
    for j, value in golden.items():
        assert row[f"rmse_{j}_deg"] == pytest.approx(value, abs=0.05), j
        assert row[f"end_{j}_deg"] == pytest.approx(0.0, abs=1e-9)
    assert row["duration_ratio"] == pytest.approx(1.0)


@pytest.fixture(scope="module")
def five(bench):
    """Per method, the mean over the five rises of ``bench.validation.compare``."""
    table, _ = bench.compare()
    return bench.summary(table)


def test_planner_rmse_within_golden_bound(rise1):
    """Golden (this commit's default planner on rise 1): mean RMSE over the six joints
    12.6°, largest hand deviation 0.13 m. The bounds are loose (+20 %, +0.1 m) so that small
    planner changes pass and a large regression does not."""
    row = rise1["planner"]
    assert row["status"] == "reached"
    mean = np.mean([row[f"rmse_{j}_deg"] for j in JOINTS])
    assert mean <= 1.2 * 12.6
    assert row["hand_max_dev_m"] <= 0.13 + 0.1


def test_planner_beats_the_1990_rules(rise1):
    """On rise 1 the planner is closer to the measured rise than the paper's rules on the mean
    over joints and at the ankle, knee, hip, lumbar spine and shoulder (golden RMSE 7.0°,
    13.3°, 18.5°, 5.2°, 21.1° against 8.0°, 69.3°, 58.3°, 21.7°, 71.1°); not at the elbow of
    this rise (10.6° against 8.7°)."""
    ours, paper = rise1["planner"], rise1["paper_rules"]
    assert np.mean([ours[f"rmse_{j}_deg"] for j in JOINTS]) < np.mean(
        [paper[f"rmse_{j}_deg"] for j in JOINTS]
    )
    for j in ("ankle", "knee", "hip", "lumbar", "shoulder"):
        assert ours[f"rmse_{j}_deg"] < paper[f"rmse_{j}_deg"], j


def test_planner_beats_the_1990_rules_on_every_joint(five):
    """Issue 14's target, over the five rises (mean RMSE per joint, as docs/validation.md
    reports it): a lower RMSE than the paper's rules at every joint (golden: 5.3, 14.0, 19.9,
    4.9, 18.6, 7.2° against 9.6, 69.5, 56.7, 19.6, 65.8, 8.0°; the elbow by 0.7°)."""
    ours, paper = five.loc["planner"], five.loc["paper_rules"]
    worse = [j for j in JOINTS if ours[f"rmse_{j}_deg"] >= paper[f"rmse_{j}_deg"]]
    assert not worse


def test_the_progress_pace_moves_the_joints_together(rise1):
    """Golden (rise 1): with the posture deviation corrected in proportion to the hand's
    remaining distance (the default), knee, hip and trunk extend together over the rise; with
    the fixed pace (the previous default) the knee straightens in the first quarter. RMSE
    knee 13.3° against 32.2°, lumbar 5.2° against 16.7° (bounds +20 %)."""
    ours, fixed = rise1["planner"], rise1["fixed"]
    assert ours["rmse_knee_deg"] <= 1.2 * 13.3 < fixed["rmse_knee_deg"]
    assert ours["rmse_lumbar_deg"] <= 1.2 * 5.2 < fixed["rmse_lumbar_deg"]
    assert ours["r_knee"] > fixed["r_knee"]
