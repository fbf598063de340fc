"""Validation against measured human motion (issue 14; docs/validation.md).

The measured squats are OpenCap's ``squats1`` (Uhlrich et al. 2023, PLoS Comput Biol 19(10):
e1011462), from github.com/stanfordnmbl/opencap-processing (Apache-2.0); the excerpt and its
sources are in tests/data/validation/. One rise is planned here (``bench/validation.py``
plans all five). Every number below is a regression ("golden") value computed by
``bench/validation.py`` on this data, not a published one.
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


def test_planner_rmse_within_golden_bound(rise1):
    """Golden (this commit's default planner on rise 1): mean RMSE over the six joints
    22.5°, largest hand deviation 0.14 m. The bounds are loose (+20 %, +0.1 m) so that small
    planner changes pass and a large regression does not."""
    row = rise1["planner"]
    assert row["status"] == "reached"
    mean = np.mean([row[f"rmse_{j}_deg"] for j in JOINTS])
    assert mean <= 1.2 * 22.5
    assert row["hand_max_dev_m"] <= 0.14 + 0.1


def test_planner_beats_the_1990_rules(rise1):
    """The planner is closer to the measured rise than the paper's rules on the mean over
    joints and on the joints that carry the rise (knee, hip, lumbar spine, shoulder: golden
    RMSE 32.2°, 16.8°, 16.7°, 20.7° against 69.3°, 58.3°, 21.7°, 71.1°)."""
    ours, paper = rise1["planner"], rise1["paper_rules"]
    assert np.mean([ours[f"rmse_{j}_deg"] for j in JOINTS]) < np.mean(
        [paper[f"rmse_{j}_deg"] for j in JOINTS]
    )
    for j in ("knee", "hip", "lumbar", "shoulder"):
        assert ours[f"rmse_{j}_deg"] < paper[f"rmse_{j}_deg"], j


@pytest.mark.xfail(
    strict=False,
    reason="issue 14 target not met: on rise 1 the default is further from the measured rise "
    "than the 1990 rules at the ankle and the elbow (golden RMSE 9.2° and 39.3° against 8.0° "
    "and 8.7°; over five rises only at the elbow, 34.5° against 8.0°; docs/validation.md)",
)
def test_planner_beats_the_1990_rules_on_every_joint(rise1):
    """Issue 14's target: a lower RMSE than the paper's rules at every joint."""
    ours, paper = rise1["planner"], rise1["paper_rules"]
    worse = [j for j in JOINTS if ours[f"rmse_{j}_deg"] >= paper[f"rmse_{j}_deg"]]
    assert not worse


def test_progress_paced_posture_moves_the_joints_together(bench, rise1):
    """Golden (``posture_pace="progress"`` on rise 1): with the posture deviation corrected
    in proportion to the hand's remaining distance, the knee no longer straightens in the
    first third of the rise; RMSE ankle 7.0°, knee 13.3°, lumbar 5.2°, shoulder 21.1°
    (default pacing: 9.2°, 32.2°, 16.7°, 20.7°), all below the 1990 rules; the hip (18.5°)
    is too, the elbow (10.6° against 8.7°) is not; mean 12.6° (bounds +20 %)."""
    import sgm

    fig = bench.subject_figure()
    trial = bench.measured_rises(fig)[0]
    p = bench.planned([trial], fig, sgm.PlannerOptions(posture_pace="progress"))[0]
    assert p["status"] == "reached"
    row = bench.score(fig, trial, p["t"], p["q"])
    paper = rise1["paper_rules"]
    golden = {"ankle": 7.0, "knee": 13.3, "hip": 18.5, "lumbar": 5.2, "shoulder": 21.1}
    for j, value in golden.items():
        assert row[f"rmse_{j}_deg"] <= 1.2 * value, j
        assert row[f"rmse_{j}_deg"] < paper[f"rmse_{j}_deg"], j
    assert np.mean([row[f"rmse_{j}_deg"] for j in JOINTS]) <= 1.2 * 12.6
