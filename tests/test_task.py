"""Task files: the shipped scenarios load, and bad files name the file and the field."""

from __future__ import annotations

import numpy as np
import pytest

from sass import agent_from_spec
from sgm.planner import LoadTrajectory, TaskError, load_task, plan, shipped_tasks
from sgm.planner.task import Task

GOOD = """
name = "t"
figure = "sagittal"
[start]
posture_deg = { shoulder = 40, elbow = 40 }
[goal]
position = [0.3, 1.2]
[load]
weight_N = 10
[limits]
comfort_level = 0.5
perceived_exertion = 0.3
"""


def write(tmp_path, text):
    p = tmp_path / "task.toml"
    p.write_text(text)
    return p


def test_shipped_tasks_are_the_papers_scenarios():
    names = set(shipped_tasks())
    for base in ("lift-bottom-shelf", "lift-middle-shelf", "lift-top-shelf"):
        assert {base, f"{base}-two-hands"} <= names
    assert "rise-from-chair" in names
    t = load_task("lift-middle-shelf")
    assert t.figure == "sagittal" and t.comfort_level == 0.5 and t.goal_frame == "stature"
    assert load_task("lift-middle-shelf-two-hands").figure == "sagittal-two-hands"


def test_goal_in_stature_units_scales_with_the_body():
    t = load_task("lift-middle-shelf")
    g = t.goal_m(np.array([1.5, 2.0]), np.array([-0.2, -0.25]))
    np.testing.assert_allclose(g[:, 0] / np.array([1.5, 2.0]), t.goal[0])
    np.testing.assert_allclose(g[:, 2] / np.array([1.5, 2.0]), t.goal[1])
    np.testing.assert_allclose(g[:, 1], [-0.2, -0.25])  # a sagittal goal keeps the hand's y


def test_a_standing_goal_is_the_effector_of_the_upright_body():
    """frame = "standing": the chair rise's goal is the suprasternale of the agent standing
    upright (§9: "the position of his upper torso when standing"), plus the offset [m]."""
    t = load_task("rise-from-chair")
    assert t.goal_frame == "standing" and t.goal == (0.0, 0.0)
    standing = np.array([[0.01, 0.0, 1.44], [0.0, 0.0, 1.25]])
    np.testing.assert_allclose(t.goal_m([1.76, 1.52], [0.0, 0.0], standing), standing)
    g = t.with_(goal=(0.02, -0.01)).goal_m([1.76], [0.1], standing[:1])
    np.testing.assert_allclose(g, [[0.03, 0.1, 1.43]])  # a sagittal goal keeps the hand's y
    with pytest.raises(TaskError, match="standing position"):
        t.goal_m([1.76], [0.0])


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("perceived_exertion = 0.3", "perceived_exertion = 1.5", "[limits] perceived_exertion"),
        ("perceived_exertion = 0.3", "perceived_exertion = -0.1", "[limits] perceived_exertion"),
        ("comfort_level = 0.5", "comfort_level = 0", "[limits] comfort_level"),
        ("comfort_level = 0.5", "comfort_level = 1.2", "[limits] comfort_level"),
        ("weight_N = 10", "weight_N = -5", "[load] weight_N"),
        ("weight_N = 10", 'weight_N = "heavy"', "[load] weight_N"),
        ("position = [0.3, 1.2]", "position = [0.3]", "[goal] position"),
        ("[limits]", "[limits]\nmode = 'fast'", "[limits] mode"),
        ("[limits]", "[limits]\nspeed = 2", "unknown key 'speed'"),
        ("[limits]", "[limits]\nadded_joints = 'knee'", "[limits] added_joints"),
        # an integer longer than a float holds (found by the corruption fuzz): refused, not
        # an OverflowError
        ("[limits]", "[limits]\nmax_steps = " + "9" * 400, "[limits] max_steps"),
        ("[load]", "[[events]]\nat_step = 3\n[load]", "events: events during a plan"),
    ],
)
def test_bad_fields_name_the_file_and_the_field(tmp_path, old, new, field):
    p = write(tmp_path, GOOD.replace(old, new))
    with pytest.raises(TaskError) as exc:
        load_task(p)
    assert str(p) in str(exc.value) and field in str(exc.value)


def test_unknown_dof_is_refused_against_the_figure(tmp_path, db):
    p = write(tmp_path, GOOD.replace("shoulder = 40", "shouldr = 40"))
    with pytest.raises(TaskError, match=r"\[start\] posture_deg: unknown joint or DOF.*'shouldr'"):
        plan(load_task(p), agent_from_spec("M50", db=db))


@pytest.mark.parametrize(
    ("old", "new", "where"),
    [
        ("shoulder = 40", "shoulder = 40, shoulder_r = 30", "[start] posture_deg"),
        ("[limits]", "[limits]\njoints = ['shoulder', 'shoulder_l', 'elbow']", "[limits] joints"),
    ],
)
def test_two_names_for_one_joint_are_refused_whatever_their_order(tmp_path, db, old, new, where):
    """One resolver (Figure.resolve) for the start posture and the active set: a DOF name and
    one of its joints' names together would leave the answer to the order of the keys."""
    text = GOOD.replace('figure = "sagittal"', 'figure = "sagittal-two-hands"')
    p = write(tmp_path, text.replace(old, new))
    with pytest.raises(TaskError, match=r"both set shoulder_[rl]") as exc:
        plan(load_task(p), agent_from_spec("M50", db=db))
    assert where in str(exc.value) and str(p) in str(exc.value)


def test_goal_out_of_reach_aborts_at_once_with_the_reason(tmp_path, db):
    p = write(tmp_path, GOOD.replace("position = [0.3, 1.2]", "position = [1.5, 2.5]"))
    r = plan(load_task(p), agent_from_spec("M50", db=db))
    assert r.status[0] == "aborted" and r.steps[0] == 0
    assert "out of reach" in r.reason[0]


def test_bad_toml_and_missing_file(tmp_path):
    with pytest.raises(TaskError, match="not valid TOML"):
        load_task(write(tmp_path, "name = [unclosed"))
    with pytest.raises(TaskError, match="not a shipped task"):
        load_task("no-such-task")


def test_load_trajectories_are_declared_forms():
    table = LoadTrajectory("table", (10.0, 30.0), over="height_m", x=(0.5, 1.5))
    np.testing.assert_allclose(table([0.0, 1.0, 2.0], 0, 0), [10.0, 20.0, 30.0])
    linear = LoadTrajectory("linear", (20.0,), over="path_m", slope=-10.0)
    np.testing.assert_allclose(linear(0, [0.0, 1.0, 3.0], 0), [20.0, 10.0, 0.0])
    assert LoadTrajectory.constant(45.0)(np.zeros(3), 0, 0).tolist() == [45.0] * 3


def test_a_load_that_changes_with_height_is_planned(tmp_path, db):
    """A force trajectory (§4): 30 N low, 10 N high; the recorded load follows the hand."""
    text = GOOD.replace(
        "weight_N = 10", 'kind = "table"\nover = "height_m"\nx = [0.8, 1.2]\nweight_N = [30, 10]'
    )
    r = plan(load_task(write(tmp_path, text)), agent_from_spec("M50", db=db), mode="static")
    k = int(r.steps[0])
    z = r.hand[0, : k + 1, 2]
    np.testing.assert_allclose(r.load_N[0, : k + 1], np.interp(z, [0.8, 1.2], [30, 10]))
    assert r.load_N[0, 0] > r.load_N[0, k]  # lighter as it rises


def test_a_load_over_time_follows_the_plans_clock(tmp_path, db):
    """A time-dependent force trajectory is evaluated on the clock the static timing gives
    (to 0.01 N: the clock takes each step's speed from the comfort before the load's update)."""
    text = GOOD.replace(
        "weight_N = 10", 'kind = "linear"\nover = "time_s"\nweight_N = [20]\nslope = -2.0'
    ).replace("[limits]", "[limits]\nmode = 'static'")
    r = plan(load_task(write(tmp_path, text)), agent_from_spec("M50", db=db))
    k = int(r.steps[0])
    expected = np.maximum(20 - 2.0 * r.t[0, : k + 1], 0)
    np.testing.assert_allclose(r.load_N[0, : k + 1], expected, atol=0.01)


def test_hands_override_goes_both_ways():
    two = load_task("lift-top-shelf-two-hands")
    assert two.with_(hands=1).figure == "sagittal"
    assert load_task("lift-top-shelf").with_(hands=2).figure == "sagittal-two-hands"
    with pytest.raises(TaskError, match="hands"):
        two.with_(hands=3)


def test_a_load_over_time_is_planned_statically_even_on_auto(tmp_path, db):
    text = GOOD.replace(
        "weight_N = 10", 'kind = "table"\nover = "time_s"\nx = [0, 2]\nweight_N = [2, 12]'
    )
    r = plan(load_task(write(tmp_path, text)), agent_from_spec("M50", db=db))
    assert r.mode[0] == "static"  # 2 N at the start would make auto pick dynamic


# Issue 18: task files are refused, not silently changed; every message names file and key.
@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        # a string where a table or a list is expected, read whole (not letter by letter)
        ("posture_deg = { shoulder = 40, elbow = 40 }", 'posture_deg = "knee=10"', "posture_deg"),
        ("[limits]", '[limits]\njoints = "knee"', "[limits] joints = 'knee'; expected a list"),
        ("[start]", 'end_effectors = "hand"\n[start]', "end_effectors = 'hand'; expected a list"),
        ("position = [0.3, 1.2]", 'position = "0.3, 1.2"', "[goal] position"),
        # 400-digit integers: refused, no OverflowError
        ("weight_N = 10", "weight_N = " + "9" * 400, "[load] weight_N"),
        ("position = [0.3, 1.2]", f"position = [{'9' * 400}, 1.2]", "[goal] position"),
        ("shoulder = 40", "shoulder = " + "9" * 400, "[start] posture_deg.shoulder"),
        # a goal below the floor
        ("position = [0.3, 1.2]", "position = [0.25, -0.012]", "at or above the floor"),
        # a linear load bounded over the whole task
        ("weight_N = 10", 'kind = "linear"\nover = "path_m"\nweight_N = 10\nslope = 1e6', "slope"),
        (
            "weight_N = 10",
            'kind = "linear"\nover = "path_m"\nweight_N = 10\nslope = 1e308',
            "slope",
        ),
        (
            "weight_N = 10",
            'kind = "linear"\nover = "height_m"\nweight_N = 0\nslope = 2e3',
            "slope",
        ),
        ("weight_N = 10", 'kind = "linear"\nweight_N = 10\nslope = nan', "[load] slope"),
        # fields the load's kind does not read
        ("weight_N = 10", 'kind = "constant"\nweight_N = [10, 40]', "[load] weight_N"),
        ("weight_N = 10", "weight_N = 10\nx = [0, 1]", "[load] x: kind = 'constant'"),
        ("weight_N = 10", 'weight_N = 10\nover = "path_m"', "[load] over: kind = 'constant'"),
        ("weight_N = 10", "weight_N = 10\nslope = 2", "[load] slope: kind = 'constant'"),
        ("weight_N = 10", 'kind = "linear"\nweight_N = 10\nx = [1, 2]', "[load] x: kind"),
        (
            "weight_N = 10",
            'kind = "table"\nx = [0, 1]\nweight_N = [1, 2]\nslope = 1',
            "[load] slope: kind = 'table'",
        ),
        # reserved and wrong-typed keys
        ("[start]", 'events = "drop at 3"\n[start]', "events: events during a plan"),
        ('name = "t"', "name = { a = 1 }", "name = {'a': 1}; expected a text"),
        ('figure = "sagittal"', "figure = 3", "figure = 3; expected a text"),
        ("comfort_level = 0.5", 'comfort_level = "high"', "[limits] comfort_level = 'high'"),
        ("[limits]", "[limits]\nmax_steps = 2.5", "[limits] max_steps = 2.5"),
        ("[limits]", "[limits]\nmax_steps = true", "[limits] max_steps = True"),
        ("[goal]", "[goal]\ntolerance_m = 5", "[goal] tolerance_m = 5"),
        (
            "[start]\nposture_deg = { shoulder = 40, elbow = 40 }",
            "start = 3",
            "start = 3; expected a table",
        ),
    ],
)
def test_task_mutations_are_refused_naming_file_and_key(tmp_path, old, new, field):
    assert old in GOOD
    p = write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(TaskError) as exc:
        load_task(p)
    assert str(p) in str(exc.value) and field in str(exc.value)


def test_a_byte_order_mark_is_accepted(tmp_path):
    """Windows Notepad saves UTF-8 with a BOM."""
    p = tmp_path / "bom.toml"
    p.write_bytes(b"\xef\xbb\xbf" + GOOD.encode())
    assert load_task(p).name == "t"


def test_missing_files_say_no_such_file(tmp_path):
    with pytest.raises(TaskError, match="no such file; expected a task TOML file"):
        load_task(tmp_path / "missing.toml")
    link = tmp_path / "dangling.toml"
    link.symlink_to(tmp_path / "gone.toml")
    with pytest.raises(TaskError, match="a link to a missing file"):
        load_task(link)
    with pytest.raises(TaskError, match=r"no such file; the shipped task is named 'lift-top-"):
        load_task("lift-top-shelf.toml")
    with pytest.raises(TaskError, match="not a file"):
        load_task(tmp_path)
    with pytest.raises(TypeError, match="task = None"):
        load_task(None)


def test_a_shipped_name_wins_over_a_folder_of_that_name(tmp_path, monkeypatch):
    """``--out lift-middle-shelf`` leaves a folder of the task's name behind."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "lift-middle-shelf").mkdir()
    assert load_task("lift-middle-shelf").name == "lift-middle-shelf"


def test_hands_two_is_refused_on_a_figure_without_two_hands(db):
    chair = load_task("rise-from-chair")
    with pytest.raises(TaskError, match=r"hands = 2: the figure 'seated'.*no two-handed") as exc:
        chair.with_(hands=2)
    assert exc.value.field == "figure"
    assert chair.with_(hands=1).figure == "seated"
    with pytest.raises(TaskError, match="hands = 2"):
        plan("rise-from-chair", agent_from_spec("M50", db=db), hands=2)


def test_an_override_names_the_value_not_the_file():
    t = load_task("lift-middle-shelf")
    for kw, msg in [
        ({"perceived_exertion": float("nan")}, "perceived_exertion = nan; expected"),
        ({"load_N": "20N"}, "load_N = '20N'; expected"),
        ({"load_N": True}, "load_N = True; expected"),
        ({"step_m": 2.0}, "step_m = 2.0; expected"),
    ]:
        with pytest.raises(TaskError, match=msg) as exc:
            t.with_(**kw)
        assert t.source not in str(exc.value)


def test_dynamic_mode_on_a_load_over_time_blames_the_mode(tmp_path):
    text = GOOD.replace(
        "weight_N = 10", 'kind = "table"\nover = "time_s"\nx = [0, 2]\nweight_N = [2, 12]'
    )
    t = load_task(write(tmp_path, text))
    with pytest.raises(TaskError, match="mode = 'dynamic': the load of") as exc:
        t.with_(mode="dynamic")
    assert exc.value.field == "mode"


def test_a_load_growing_over_time_is_stopped_at_the_cap():
    ld = LoadTrajectory("linear", (10.0,), over="time_s", slope=1e300, source="f.toml")
    with pytest.raises(TaskError, match=r"f.toml: \[load\] slope = 1e\+300: the load reaches"):
        ld(np.zeros(2), np.zeros(2), np.array([0.0, 1e10]))
    assert LoadTrajectory("constant", 20.0).weight_N == (20.0,)


@pytest.mark.parametrize(
    ("key", "angle", "range_"),
    [
        ("knee", 200, "[0, 130]"),
        ("shoulder", 360, "[-60, 180]"),
        ("hip", -360, "[-15, 125]"),
    ],
)
def test_a_start_outside_the_range_of_motion_is_refused(db, key, angle, range_):
    """Never clipped: the start posture is the task's, and the message gives the range."""
    from sgm.figure import build_figure

    t = load_task("lift-middle-shelf")
    bad = Task(**{**t.__dict__, "start_deg": {**t.start_deg, key: angle}})
    fig = build_figure(agent_from_spec("M50", db=db), t.figure)
    with pytest.raises(
        TaskError, match=rf"posture_deg.{key} = {angle}; expected an angle in"
    ) as e:
        bad.check_start(fig)
    assert range_ in str(e.value)


def test_every_shipped_start_lies_in_the_range_of_motion(db):
    from sgm.figure import build_figure

    for spec in ("F05", "F50", "M50", "M95", "paper1990"):
        agent = agent_from_spec(spec, db=db)
        for name in shipped_tasks():
            t = load_task(name)
            t.check_figure(list(db.figures))
            t.check_start(build_figure(agent, t.figure))


def test_an_unknown_figure_names_the_file_and_key(db):
    t = Task(**{**load_task("lift-middle-shelf").__dict__, "figure": "sagital"})
    with pytest.raises(TaskError, match=r"lift-middle-shelf.toml: figure = 'sagital'; expected"):
        t.check_figure(list(db.figures))
