"""sgm.io: BVH and OpenSim files written, read back (by bvhio too) and refused when broken."""

from __future__ import annotations

import numpy as np
import pytest

from sgm.io import MotionFileError, read_bvh, read_motion, read_storage, write_storage
from sgm.io.results import PlanRecord, export_bvh, export_mot, mot_columns, resampled
from sgm.motion import assess
from sgm.planner import plan


@pytest.fixture(scope="module")
def record():
    return PlanRecord.from_result(plan("lift-middle-shelf", "M50", load_N=20.0))


def test_bvh_parses_back_with_bvhio(record, tmp_path):
    """frame count = duration x fps (+1), one BVH joint per figure joint, and each joint's
    X rotation is the planned motion's angle (sign of its axis) at the frame's time (the
    smooth curve through the planned postures: :func:`resampled`)."""
    bvhio = pytest.importorskip("bvhio")
    path = export_bvh(record, tmp_path / "m.bvh", fps=30)
    container = bvhio.readAsBvh(str(path))
    joints = [j for j, _, _ in container.Root.layout()]
    assert [j.Name for j in joints] == list(record.figure.joint_names)
    duration = record.t[-1] - record.t[0]
    assert abs(container.FrameCount - duration * 30) <= 1
    even = resampled(record, 30.0)
    np.testing.assert_allclose(even.t, record.t[0] + np.arange(container.FrameCount) / 30)
    axis_sign = np.sign(np.asarray(record.figure.body.axis)[:, 1])
    for i, j in enumerate(joints):
        planned = np.degrees(even.q[:, i]) * axis_sign[i]
        np.testing.assert_allclose(_x_rotation(j), planned, atol=1e-3)


def _x_rotation(joint) -> np.ndarray:
    """The rotation about X [deg] of each keyframe's local rotation (a quaternion in bvhio)."""
    out = []
    for k in joint.Keyframes:
        q = k.Rotation  # glm.quat (w, x, y, z)
        out.append(np.degrees(2 * np.arctan2(q.x, q.w)))
    return np.array(out)


def test_plan_to_bvh_and_back_gives_its_angles_and_torques(record, tmp_path):
    """A plan exported to BVH and read back (unfiltered) gives the planned motion's angles
    at the frames' times (:func:`resampled`) and the same static torques."""
    path = export_bvh(record, tmp_path / "m.bvh", fps=30)
    measured = read_motion(path, record.figure, cutoff_hz=None)
    assert not measured.missing.any() and not measured.feet_off_floor.any()
    t = measured.motion.t[0]
    q_plan = resampled(record, 30.0).q
    np.testing.assert_allclose(resampled(record, 30.0).t, t, atol=1e-6)  # 8 printed digits
    np.testing.assert_allclose(measured.motion.q[0], q_plan, atol=1e-6)
    from sgm.motion import Motion

    table = assess(measured.motion, 20.0)
    again = assess(Motion(record.figure, t, q_plan), 20.0)
    np.testing.assert_allclose(table["tau_Nm"], again["tau_Nm"], atol=1e-3)


def test_bvh_channel_order_and_units(tmp_path):
    """Any channel order; offsets in cm or m as the rig's size says."""
    text = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation
  JOINT Knee
  {
    OFFSET 0 -0.45 0
    CHANNELS 3 Xrotation Yrotation Zrotation
    End Site
    {
      OFFSET 0 -0.45 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.1
0 0.9 0 0 0 0 0 0 0
0 0.9 0 0 90 0 90 0 0
"""
    p = tmp_path / "m.bvh"
    p.write_text(text)
    b = read_bvh(p)
    assert b.unit == "m" and b.names == ("Hips", "Knee", "Knee.end")
    pos, _ = b.world()
    np.testing.assert_allclose(pos[0, 2], [0, 0, 0], atol=1e-12)  # 0.9 - 0.45 - 0.45
    np.testing.assert_allclose(pos[1, 1], [0, 0.9, -0.45], atol=1e-9)  # hips pitched 90°
    p.write_text(text.replace("-0.45", "-45").replace("0.9", "90"))
    b = read_bvh(p)
    assert b.unit == "cm"
    np.testing.assert_allclose(b.offset[1], [0, -0.45, 0])


def test_mot_parses_and_reads_back(record, tmp_path):
    """Columns are the gait models' coordinates, at even times 1/100 s apart from the plan's
    start; through the opensim-gait mapping the angles come back (the wrist included, as
    wrist_flex), and they are the plan's at its first point."""
    path = export_mot(record, tmp_path / "m.mot")
    st = read_storage(path)
    even = resampled(record, 100.0)
    assert st.in_degrees and st.columns == tuple(mot_columns(record))
    np.testing.assert_allclose(np.diff(st.t), 0.01, atol=1e-8)
    assert st.t[0] == record.t[0] and record.t[-1] - 0.01 < st.t[-1] <= record.t[-1]
    np.testing.assert_allclose(st["knee_angle_r"], even.q[:, 1], atol=1e-8)
    measured = read_motion(path, record.figure, cutoff_hz=None)
    assert not measured.missing.any()
    np.testing.assert_allclose(measured.motion.q[0], even.q, atol=1e-8)
    np.testing.assert_allclose(even.q[0], record.q[0], atol=1e-12)


def test_resampled_passes_through_the_plan_with_its_rates(record):
    """The curve meets the planned postures at their times with the plan's rates (a cubic
    Hermite curve): sampled at 10 kHz, the sample nearest a planned point is that point
    moved by its rate over the offset (to second order, 1e-6 rad), and the slope across
    it is the planned rate."""
    t, rate = record.t, 1e4
    hi = resampled(record, rate)
    for k in (len(t) // 3, len(t) // 2, 2 * len(t) // 3):
        at = round((t[k] - t[0]) * rate)
        near = record.q[k] + record.qdot[k] * (hi.t[at] - t[k])
        np.testing.assert_allclose(hi.q[at], near, atol=1e-6)
        slope = (hi.q[at + 1] - hi.q[at - 1]) * rate / 2
        np.testing.assert_allclose(slope, record.qdot[k], atol=1e-3 * np.abs(record.qdot).max())


def test_storage_degrees_and_radians(tmp_path):
    t = np.linspace(0, 1, 5)
    for deg in (True, False):
        p = write_storage(
            tmp_path / f"{deg}.mot", t, {"knee_angle_r": t, "pelvis_ty": t}, in_degrees=deg
        )
        st = read_storage(p)
        np.testing.assert_allclose(st["knee_angle_r"], t, atol=1e-8)
        np.testing.assert_allclose(st["pelvis_ty"], t, atol=1e-8)  # a translation, never deg


GOOD_MOT = """Coordinates
version=1
nRows=3
nColumns=3
inDegrees=yes
endheader
time\tknee_angle_r\thip_flexion_r
0.0\t1\t2
0.1\t2\t3
0.2\t3\t4
"""


@pytest.mark.parametrize(
    "broken, line, words",
    [
        (GOOD_MOT.replace("0.2\t3\t4\n", ""), 9, "truncated"),
        (GOOD_MOT.replace("0.1\t2\t3", "0.1\t2"), 9, "2 values; expected 3"),
        (GOOD_MOT.replace("0.1\t2\t3", "0.1\tnan\t3"), 9, "not a finite number"),
        (GOOD_MOT.replace("0.2\t3\t4", "0.05\t3\t4"), 10, "does not increase"),
        (GOOD_MOT.replace("endheader", "end"), None, "endheader"),
    ],
)
def test_bad_mot_files(tmp_path, broken, line, words):
    p = tmp_path / "bad.mot"
    p.write_text(broken)
    with pytest.raises(MotionFileError) as exc:
        read_storage(p)
    assert exc.value.line == line and words in str(exc.value)
    assert str(p) in str(exc.value)


def test_unknown_coordinates(tmp_path, record):
    p = tmp_path / "other.mot"
    p.write_text(GOOD_MOT.replace("knee_angle_r\thip_flexion_r", "foo\tbar"))
    with pytest.raises(MotionFileError, match="none of the columns") as exc:
        read_motion(p, record.figure)
    assert exc.value.line == 7


@pytest.mark.parametrize(
    "edit, words",
    [
        (lambda s: s.rsplit("\n", 2)[0] + "\n", "truncated"),
        (
            lambda s: s.replace("Frame Time: 0.03333333\n", "Frame Time: 0.03333333\n1 2 3\n"),
            "values; expected",
        ),
        (
            lambda s: s.replace("CHANNELS 3 Zrotation", "CHANNELS 3 Qrotation", 1),
            "unknown channel",
        ),
    ],
)
def test_bad_bvh_files(tmp_path, record, edit, words):
    good = export_bvh(record, tmp_path / "g.bvh", fps=30).read_text()
    p = tmp_path / "bad.bvh"
    p.write_text(edit(good))
    with pytest.raises(MotionFileError, match=words) as exc:
        read_bvh(p)
    assert exc.value.line is not None and str(p) in str(exc.value)


def test_nan_in_bvh(tmp_path, record):
    good = export_bvh(record, tmp_path / "g.bvh", fps=30).read_text().splitlines()
    good[-1] = " ".join(["nan", *good[-1].split()[1:]])
    p = tmp_path / "nan.bvh"
    p.write_text("\n".join(good) + "\n")
    with pytest.raises(MotionFileError, match="finite") as exc:
        read_bvh(p)
    assert exc.value.line == len(good)
