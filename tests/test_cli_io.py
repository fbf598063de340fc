"""sgm assess, sgm export bvh|mot and sgm animate through the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from sgm.cli.main import main


@pytest.fixture(scope="module")
def result_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("plan") / "p"
    r = CliRunner().invoke(
        # static: the plan's torques hold each posture, as the static assessment's do
        main,
        ["plan", "lift-middle-shelf", "--agent", "M50", "--static", "--out", str(out)],
    )
    assert r.exit_code == 0, r.output
    return out


@pytest.mark.parametrize("kind", ["bvh", "mot"])
def test_export_makes_its_folder_and_leaves_no_temporary_file(result_dir, tmp_path, kind):
    target = tmp_path / "new" / "deeper" / f"m.{kind}"
    r = CliRunner().invoke(main, ["export", kind, str(result_dir), "-o", str(target)])
    assert r.exit_code == 0, r.output
    assert target.stat().st_size > 0 and [p.name for p in target.parent.iterdir()] == [target.name]


def test_export_and_assess_round_trip(result_dir, tmp_path):
    run = CliRunner()
    bvh, mot = tmp_path / "m.bvh", tmp_path / "m.mot"
    r = run.invoke(main, ["export", "bvh", str(result_dir), "-o", str(bvh), "--fps", "30"])
    assert r.exit_code == 0, r.output
    r = run.invoke(main, ["export", "mot", str(result_dir), "-o", str(mot)])
    assert r.exit_code == 0, r.output
    plan = json.loads((result_dir / "summary.json").read_text())
    for src in (bvh, mot):
        out = tmp_path / f"a_{src.suffix[1:]}"
        r = run.invoke(
            main,
            [
                "assess",
                str(src),
                "--agent",
                "M50",
                "--load",
                "20N",
                "--cutoff",
                "0",
                "--out",
                str(out),
                "--json",
            ],
        )
        assert r.exit_code == 0, r.output
        row = json.loads(r.output)
        assert {p.name for p in out.iterdir()} == {"trajectory.csv", "summary.json", "path.png"}
        assert row["missing_joints"] == "" and row["frames_feet_off_floor"] == 0
        assert abs(row["max_comfort"] - plan["max_comfort"]) < 0.02


@pytest.mark.parametrize("cutoff", ["0", "6"])
def test_a_dynamic_plan_exported_and_assessed_gives_its_torques_back(tmp_path, cutoff):
    """The default (smoothly timed) plan's reported postures are the curve its rates and
    torques belong to, and the export samples that curve evenly: differentiated again as a
    measured motion is, it needs the plan's peak ratio (0.80) within 0.05 (it was 1.31
    through the plan's uneven steps joined by straight lines, a reviewer's round trip)."""
    run = CliRunner()
    out, mot = tmp_path / "p", tmp_path / "m.mot"
    r = run.invoke(main, ["plan", "lift-middle-shelf", "--agent", "M50", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert run.invoke(main, ["export", "mot", str(out), "-o", str(mot)]).exit_code == 0
    plan = json.loads((out / "summary.json").read_text())
    args = ["assess", str(mot), "--agent", "M50", "--load", "20N", "--dynamic"]
    r = run.invoke(main, [*args, "--cutoff", cutoff, "--out", str(tmp_path / "a"), "--json"])
    assert r.exit_code == 0, r.output
    assert abs(json.loads(r.output)["max_comfort"] - plan["max_comfort"]) < 0.05


def test_assess_reports_a_bad_file(tmp_path):
    bad = tmp_path / "bad.mot"
    bad.write_text("Coordinates\nendheader\ntime\tknee_angle_r\n0\t1\n0.1\tnan\n")
    r = CliRunner().invoke(
        main, ["assess", str(bad), "--agent", "M50", "--out", str(tmp_path / "o")]
    )
    assert r.exit_code == 2
    assert f"{bad}:5: not a finite number" in r.output
    assert "Traceback" not in r.output


def test_animate_gif_and_mp4_message(result_dir, tmp_path):
    from matplotlib import animation

    run = CliRunner()
    r = run.invoke(main, ["animate", str(result_dir), "-o", str(tmp_path / "m.gif"), "--fps", "2"])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "m.gif").read_bytes()[:3] == b"GIF"
    if not animation.writers.is_available("ffmpeg"):
        r = run.invoke(main, ["animate", str(result_dir), "-o", str(tmp_path / "m.mp4")])
        assert r.exit_code != 0 and "ffmpeg" in r.output


WALK = Path(__file__).parent / "data" / "gait2354_walk" / "walk1_ik.mot"
WALKER = "male:50,stature=1.8034,mass=72.6"  # subject01 of OpenSim's Gait2354 pipeline


def _assess_walk(out, *extra):
    args = ["assess", str(WALK), "--agent", WALKER, "--mapping", "opensim-gait2354"]
    return CliRunner().invoke(main, [*args, "--load", "20N", "--out", str(out), *extra])


def test_assess_report_has_the_compare_pages(tmp_path):
    """--report writes the compare report's pages for the measured walk: a cover of its own,
    summary and percent capable, hand paths, keyframes, ratio over time (and any page the
    compare report adds), then the flagged frames; the cover's contents list every page;
    its text names the agent and holds the summary's numbers."""
    from pypdf import PdfReader

    pdf = tmp_path / "walk.pdf"
    r = _assess_walk(tmp_path / "o", "--report", str(pdf), "--json")
    assert r.exit_code == 0, r.output
    row = json.loads(r.output)
    reader = PdfReader(pdf)
    text = [p.extract_text() for p in reader.pages]
    n = len(text)
    assert n >= 6
    for k, page in enumerate(text, start=1):
        assert f"page {k} of {n}" in page
    assert f"page {n}" in text[0] and "Flagged frames" in text[-1]
    assert "assessment of a measured motion" in text[0]
    assert WALKER in text[0] and WALKER.split(",")[0] in text[1]
    assert reader.metadata.subject == f"assessment of {WALK.name}"
    assert reader.metadata.title.startswith("Strength Guided Motion: ")
    assert f"{row['max_comfort']:.2f}" in text[1]  # the summary table's max comfort
    assert row["limiting_joint"] in text[1] and "measured" in text[1]
    assert f"{row['frames_feet_off_floor']} frames" in text[0]
    assert "shoulder;elbow;wrist" in text[0]  # gait2354 has no arms: reported missing
    titles = ["Summary", "Hand path of the measured motion", "Keyframes", "Ratio against time"]
    for page, title in zip(text[1:5], titles, strict=True):
        assert title in page
    assert "Strategy timeline" not in "".join(text)  # no planner strategy is claimed
    # a measured motion had no workplace, goal or planner: none is drawn or keyed
    assert "shelf" not in text[2] and "goal" not in text[2] and "Pull Back" not in text[2]
    assert "hand at the end" in text[2] and f"{row['frames']} frames" in text[2]
    assert "frame 1" in text[3] and "step 0" not in text[3] and "start" not in text[3]
    assert "shoulder (not in the source: held at 0)" in text[4]
    assert "comfort level" not in text[1] + text[4]  # no cl: not quoted as "cl nan"


def test_measured_drawings_have_no_workplace():
    """drawing.draw_overlay and draw_keyframes with planned=False (sgm assess --report) draw
    no shelf board and no goal star; a plan's drawings (the default) have both."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    from sass.agent import agent_from_spec
    from sgm.figure import build_figure
    from sgm.io.measured import assess_measured, measured_summary, read_motion, trajectory_table
    from sgm.report.assess import measured_comparison
    from sgm.report.drawing import draw_keyframes, draw_overlay

    agent = agent_from_spec(WALKER)
    measured = read_motion(WALK, build_figure(agent, "sagittal"), "opensim-gait2354", 6.0)
    table = assess_measured(measured, 20.0)
    traj = trajectory_table(measured, table, 20.0)
    row = measured_summary(measured, traj, WALKER, 20.0, False)
    cmp = measured_comparison(measured, table, traj, row, agent)

    def drawn(draw, planned):
        fig, ax = plt.subplots()
        draw(ax, planned)
        shelves = sum(isinstance(p, Rectangle) for p in ax.patches)
        stars = sum(line.get_marker() == "*" for line in ax.lines)
        plt.close(fig)
        return shelves, stars

    def overlay(ax, planned):
        draw_overlay(ax, cmp, planned=planned)

    def strip(ax, planned):
        draw_keyframes(ax, cmp, 0, planned=planned)

    assert drawn(overlay, True) == (1, 1) and drawn(overlay, False) == (0, 0)
    assert drawn(strip, True) == (6, 6) and drawn(strip, False) == (0, 0)


def test_assess_report_inside_the_out_folder(tmp_path):
    out = tmp_path / "o"
    r = _assess_walk(out, "--report", str(out / "r.pdf"))
    assert r.exit_code == 0, r.output
    assert {p.name for p in out.iterdir()} == {
        "trajectory.csv",
        "summary.json",
        "path.png",
        "r.pdf",
    }
    assert (out / "r.pdf").read_bytes()[:5] == b"%PDF-"


def test_existing_outputs_need_force(result_dir, tmp_path):
    """Issue 15's convention: an existing output file needs --force (assess --out and
    --report, export bvh and mot, animate); nothing is written when refused. The refusal
    is worded as every command's (cli.params.refuse_existing, check_out_folder)."""
    run = CliRunner()
    out = tmp_path / "o"
    assert _assess_walk(out).exit_code == 0
    before = (out / "summary.json").read_bytes()
    r = _assess_walk(out)
    held = "holds earlier outputs (path.png, summary.json, trajectory.csv)"
    assert r.exit_code == 2
    assert f"--out {out}: {held}; pass --force to replace it" in r.output
    assert _assess_walk(out, "--force").exit_code == 0
    assert (out / "summary.json").read_bytes() == before  # the same run, written again
    pdf = tmp_path / "r.pdf"
    pdf.write_text("old")
    r = _assess_walk(tmp_path / "o2", "--report", str(pdf))
    assert r.exit_code == 2 and f"--report {pdf} exists; pass --force to replace it" in r.output
    assert pdf.read_text() == "old" and not (tmp_path / "o2").exists()
    for cmd in (["export", "bvh"], ["export", "mot"], ["animate"]):
        target = tmp_path / ("m.gif" if cmd == ["animate"] else f"m.{cmd[-1]}")
        target.write_text("old")
        args = [*cmd, str(result_dir), "-o", str(target)] + (
            ["--fps", "2"] * (cmd[0] == "animate")
        )
        r = run.invoke(main, args)
        assert r.exit_code == 2, cmd
        assert f"-o {target} exists; pass --force to replace it" in r.output, cmd
        assert target.read_text() == "old"
        r = run.invoke(main, [*args, "--force"])
        assert r.exit_code == 0, r.output
        assert target.read_bytes() != b"old"


@pytest.mark.parametrize("fps, delay_ms", [("15", 70), ("30", 30)])
def test_a_gif_plays_in_real_time(result_dir, tmp_path, fps, delay_ms):
    """A GIF holds its frame delay in hundredths of a second: at --fps 15 the frames are 70 ms
    apart (14.3 fps), not 60 ms (16.7 fps, 11 % fast), at 30 fps 30 ms (not 20, 50 % fast),
    and together they last the motion."""
    from PIL import Image

    gif = tmp_path / "m.gif"
    r = CliRunner().invoke(main, ["animate", str(result_dir), "-o", str(gif), "--fps", fps])
    assert r.exit_code == 0, r.output
    duration = json.loads((result_dir / "summary.json").read_text())["duration_s"]
    with Image.open(gif) as im:
        delays = []
        for k in range(im.n_frames):
            im.seek(k)
            delays.append(im.info["duration"])
    # Pillow merges repeated frames (the figure at rest at the end) into one longer delay
    assert all(d % delay_ms == 0 for d in delays) and delay_ms in delays
    step = delay_ms / 1000
    assert abs(0.001 * sum(delays) - step - duration) <= step
