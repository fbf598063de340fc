"""``sgm plan``: the three files, the exit codes, and one-line errors."""

from __future__ import annotations

import csv
import json
import pickle

from click.testing import CliRunner

from sgm.cli.main import main


def run(*args):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def test_plan_writes_trajectory_summary_and_picture(tmp_path):
    out = tmp_path / "out"
    r = run("plan", "lift-top-shelf", "--agent", "M50", "--load", "30N", "--out", str(out))
    assert r.exit_code == 0, r.output
    assert "reached" in r.output
    summary = json.loads((out / "summary.json").read_text())
    for key in (
        "status",
        "reason",
        "task",
        "agent",
        "reason_code",
        "nominal_load_N",
        "pe",
        "comfort_level",
        "mode",
        "torque_model",
        "steps",
        "duration_s",
        "path_length_m",
        "straight_line_m",
        "max_comfort",
        "max_held_comfort",
        "available_torque_steps",
        "reducing_moment_steps",
        "pull_back_steps",
        "added_joints_steps",
        "strategy_switches",
        "first_pull_back_step",
        "min_percent_capable",
        "limiting_joint",
        "compute_time_s",
    ):
        assert key in summary, key
    assert summary["status"] == "reached" and summary["nominal_load_N"] == 30.0
    assert summary["reason_code"] == "reached"
    # flat: every value a number, a text, a truth value or null (no nested tables)
    assert all(v is None or isinstance(v, (int, float, str, bool)) for v in summary.values())
    rows = list(csv.DictReader((out / "trajectory.csv").open()))
    assert len(rows) == summary["steps"] + 1
    head = rows[0].keys()
    for col in ("step", "t_s", "strategy", "hand_x_m", "hand_y_m", "hand_z_m", "load_N"):
        assert col in head
    assert "comfort" in head
    for dof in ("ankle", "knee", "hip", "lumbar", "shoulder", "elbow", "wrist"):
        for pat in ("q_{}_deg", "tau_{}_Nm", "tau_max_{}_Nm", "ratio_{}"):
            assert pat.format(dof) in head
    assert rows[0]["strategy"] == "start" and float(rows[-1]["t_s"]) == summary["duration_s"]
    assert (out / "path.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the whole plan, for sgm export and sgm animate: the result of this plan, body included
    saved = pickle.loads((out / "result.pkl").read_bytes())
    assert saved.steps[0] == summary["steps"] and saved.figure.body.n_dof == 7


def test_json_summary_and_exit_3_when_not_reached(tmp_path):
    r = run(
        "plan",
        "lift-top-shelf",
        "--agent",
        "F05",
        "--load",
        "45N",
        "--json",
        "--out",
        str(tmp_path / "o"),
    )
    assert r.exit_code == 3
    s = json.loads(r.output)
    assert s["status"] == "aborted" and s["reason"]


def test_overrides_reach_the_plan(tmp_path):
    r = run(
        "plan",
        "lift-top-shelf",
        "--agent",
        "M50",
        "--pe",
        "0.1",
        "--comfort",
        "0.6",
        "--hands",
        "two",
        "--static",
        "--json",
        "--out",
        str(tmp_path / "o"),
    )
    s = json.loads(r.output)
    assert (s["pe"], s["comfort_level"], s["mode"]) == (0.1, 0.6, "static")
    rows = list(csv.DictReader((tmp_path / "o" / "trajectory.csv").open()))
    assert "q_shoulder_l_deg" in rows[0]  # the two-handed figure
    assert s["torque_model"] == "full"


def test_paper_model_lifts_with_the_figure2_agent(tmp_path):
    """--paper-model: only the load loads the joints (eq. 4, 17), so the Figure 2 agent can
    lift the paper's 45 N from the top shelf with both hands."""
    args = ["lift-top-shelf-two-hands", "--agent", "paper1990", "--load", "45N", "--pe", "0.15"]
    full = run("plan", *args, "--json", "--out", str(tmp_path / "full"))
    paper = run("plan", *args, "--paper-model", "--json", "--out", str(tmp_path / "paper"))
    assert full.exit_code == 3 and json.loads(full.output)["torque_model"] == "full"
    assert paper.exit_code == 0, paper.output
    summary = json.loads(paper.output)
    assert summary["torque_model"] == "no segment weight"
    assert summary["option_segment_weight"] is False
    assert summary["min_percent_capable"] is None  # not defined without segment weight
    text = run("plan", *args, "--paper-model", "--out", str(tmp_path / "text")).output
    assert "torques: no segment weight" in text and "% capable n/a" in text


def test_bad_input_is_one_line_and_exit_2(tmp_path):
    cases = [
        (["--pe", "1.5"], "--pe"),
        (["--comfort", "0"], "--comfort"),
        (["--load", "-3N"], "--load"),
        (["--load", "heavy"], "--load"),
        (["--agent", "X99"], "X99"),
    ]
    for extra, word in cases:
        args = ["plan", "lift-top-shelf", "--agent", "M50", "--out", str(tmp_path / "o"), *extra]
        r = CliRunner().invoke(main, args)
        assert r.exit_code == 2, (extra, r.output)
        assert word in r.output and "Traceback" not in r.output
    r = CliRunner().invoke(main, ["plan", "nope", "--agent", "M50", "--out", str(tmp_path)])
    assert r.exit_code == 2 and "not a shipped task" in r.output


def test_unreachable_goal_names_the_task_field(tmp_path):
    task = tmp_path / "far.toml"
    task.write_text('figure = "sagittal"\n[goal]\nposition = [2.0, 2.5]\n[load]\nweight_N = 5\n')
    out = tmp_path / "o"
    r = CliRunner().invoke(main, ["plan", str(task), "--agent", "M50", "--out", str(out)])
    assert r.exit_code == 2
    assert "[goal] position" in r.output and "out of reach" in r.output


def test_plan_says_when_a_member_fell_back_to_legs_first(tmp_path):
    """F05 reaches the two-handed bottom-shelf lift only with the fixed pace (the default's
    fallback): the printed summary and summary.json's reason and pace say so."""
    out = tmp_path / "f05"
    res = run("plan", "lift-bottom-shelf-two-hands", "--agent", "F05", "--out", str(out))
    assert res.exit_code == 0, res.output
    assert "reached: goal reached in" in res.output and "legs first" in res.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["pace"] == "fixed" and summary["option_posture_pace"] == "progress"
    assert summary["reason"].endswith("legs first (the coordinated pace aborted)")
