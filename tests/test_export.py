"""URDF and MJCF export: well-formed XML, names, order, exact round-trip of parameters."""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from _chains import random_sagittal_chain, random_tree
from sgm.export import to_mjcf, to_urdf

URDF_INERTIA = {
    "ixx": (0, 0),
    "ixy": (0, 1),
    "ixz": (0, 2),
    "iyy": (1, 1),
    "iyz": (1, 2),
    "izz": (2, 2),
}
MJCF_INERTIA = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]  # Ixx Iyy Izz Ixy Ixz Iyz


def _floats(text: str) -> np.ndarray:
    return np.array([float(v) for v in text.split()])


@pytest.fixture(params=["sagittal", "tree"])
def body(request):
    rng = np.random.default_rng(20)
    return random_sagittal_chain(rng) if request.param == "sagittal" else random_tree(rng)


def test_urdf_structure_and_exact_parameters(body):
    root = ET.fromstring(to_urdf(body, name="figure"))
    assert root.tag == "robot" and root.get("name") == "figure"
    revolute = [j for j in root.iter("joint") if j.get("type") == "revolute"]
    assert [j.get("name") for j in revolute] == list(body.names)
    links = {link.get("name"): link for link in root.iter("link")}
    for i, joint in enumerate(revolute):
        parent = "base" if body.parent[i] < 0 else f"{body.names[body.parent[i]]}_link"
        assert joint.find("parent").get("link") == parent
        child = joint.find("child").get("link")
        assert child == f"{body.names[i]}_link"
        np.testing.assert_array_equal(_floats(joint.find("axis").get("xyz")), body.axis[i])
        np.testing.assert_array_equal(_floats(joint.find("origin").get("xyz")), body.origin[i])
        assert _floats(joint.find("origin").get("rpy")).tolist() == [0, 0, 0]
        limit = joint.find("limit")
        assert float(limit.get("lower")) == body.lower[i]
        assert float(limit.get("upper")) == body.upper[i]
        inertial = links[child].find("inertial")
        assert float(inertial.find("mass").get("value")) == body.mass[i]
        np.testing.assert_array_equal(_floats(inertial.find("origin").get("xyz")), body.com[i])
        tensor = inertial.find("inertia")
        for key, rc in URDF_INERTIA.items():
            assert float(tensor.get(key)) == body.inertia[i][rc]
    base = links["base"].find("inertial")
    assert float(base.find("mass").get("value")) == body.base_mass
    np.testing.assert_array_equal(_floats(base.find("origin").get("xyz")), body.base_com)
    fixed = {j.get("name"): j for j in root.iter("joint") if j.get("type") == "fixed"}
    assert fixed["base_fixed"].find("parent").get("link") == "world"
    for point, (link, offset) in body.points.items():
        joint = fixed[f"{point}_fixed"]
        assert joint.find("parent").get("link") == f"{body.names[link]}_link"
        np.testing.assert_array_equal(_floats(joint.find("origin").get("xyz")), offset)


def test_urdf_loads_in_pinocchio_with_one_dof_per_joint(body):
    pin = pytest.importorskip("pinocchio")
    model = pin.buildModelFromXML(to_urdf(body))
    assert model.nq == model.nv == body.n_dof
    for i, name in enumerate(body.names):
        joint = model.getJointId(name)
        assert model.lowerPositionLimit[model.joints[joint].idx_q] == body.lower[i]
        assert model.upperPositionLimit[model.joints[joint].idx_q] == body.upper[i]
        parent = model.parents[joint]
        expected = "universe" if body.parent[i] < 0 else body.names[body.parent[i]]
        assert model.names[parent] == expected


def test_mjcf_structure_and_exact_parameters(body):
    root = ET.fromstring(to_mjcf(body, name="figure", gravity=(0.0, 0.0, -1.62)))
    assert root.tag == "mujoco" and root.get("model") == "figure"
    assert root.find("compiler").get("angle") == "radian"
    assert _floats(root.find("option").get("gravity")).tolist() == [0.0, 0.0, -1.62]
    joints = list(root.iter("joint"))
    names = [j.get("name") for j in joints]
    # Document order is depth-first; it equals the DOF order for chains.
    assert sorted(names) == sorted(body.names)
    if body.parent == tuple(range(-1, body.n_dof - 1)):
        assert names == list(body.names)
    parent_of = {child: parent for parent in root.iter("body") for child in parent}
    for joint in joints:
        i = body.index(joint.get("name"))
        element = parent_of[joint]
        assert element.get("name") == f"{body.names[i]}_link"
        assert joint.get("type") == "hinge" and joint.get("limited") == "true"
        np.testing.assert_array_equal(_floats(joint.get("axis")), body.axis[i])
        assert _floats(joint.get("range")).tolist() == [body.lower[i], body.upper[i]]
        np.testing.assert_array_equal(_floats(element.get("pos")), body.origin[i])
        enclosing = parent_of[element].get("name")
        assert enclosing == (
            "base" if body.parent[i] < 0 else f"{body.names[body.parent[i]]}_link"
        )
        inertial = element.find("inertial")
        assert float(inertial.get("mass")) == body.mass[i]
        np.testing.assert_array_equal(_floats(inertial.get("pos")), body.com[i])
        expected = [body.inertia[i][rc] for rc in MJCF_INERTIA]
        np.testing.assert_array_equal(_floats(inertial.get("fullinertia")), expected)
    sites = {s.get("name"): s for s in root.iter("site")}
    for point, (link, offset) in body.points.items():
        assert parent_of[sites[point]].get("name") == f"{body.names[link]}_link"
        np.testing.assert_array_equal(_floats(sites[point].get("pos")), offset)


def test_batched_body_needs_an_index():
    rng = np.random.default_rng(21)
    bodies = random_tree(rng, batch=(3,))
    with pytest.raises(ValueError, match="index="):
        to_urdf(bodies)
    with pytest.raises(ValueError, match="index="):
        to_mjcf(bodies)
    root = ET.fromstring(to_urdf(bodies, index=2))
    masses = [float(m.get("value")) for m in root.iter("mass")][1:]  # skip the base
    assert masses == bodies.mass[2].tolist()
    assert to_mjcf(bodies, index=1) == to_mjcf(bodies.member(1))


def test_name_collisions_are_rejected():
    rng = np.random.default_rng(22)
    body = random_sagittal_chain(rng)
    clash = dataclasses.replace(body, points={"base": (0, np.zeros(3))})
    with pytest.raises(ValueError, match=r"link names collide in the export: \['base'\]"):
        to_urdf(clash)
