"""Biovision Hierarchy (BVH) files: reading any rig, writing a sized figure.

A BVH file has a ``HIERARCHY`` (``ROOT``/``JOINT`` blocks, each with an ``OFFSET`` from its
parent and its ``CHANNELS``, ``End Site`` leaves) and a ``MOTION`` section (``Frames:``,
``Frame Time:`` and one line of channel values per frame). Rotation channels are Euler angles
in degrees, applied in the order listed (``Zrotation Xrotation Yrotation`` gives
``R = Rz·Rx·Ry``, the usual convention); position channels are in the offsets' unit. The file
does not state that unit: we read centimetres when the rig is taller than 5 units and metres
otherwise (a human rig is 1-2 m, 100-200 cm tall).

Written files use the figure's joints as BVH joints, Y up and the figure facing +Z (Blender's
importer turns this into Z up, facing −Y): BVH (X, Y, Z) = our (y, z, x), that is left, up,
anterior. Every joint has the channels ``Zrotation Xrotation Yrotation``; a sagittal figure
turns about X only. The root (the first joint, the ankle) also has ``Xposition Yposition
Zposition``, in cm; offsets are the sized body's, in cm.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sass.write import write_atomic

from .errors import MotionFileError

__all__ = ["BVH_FROM_SGM", "Bvh", "read_bvh", "write_bvh"]

#: Our axes (x anterior, y left, z up) as BVH axes (X left, Y up, Z anterior): v_bvh = M v.
BVH_FROM_SGM = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
_KINDS = ("position", "rotation")
_AXES = {"X": 0, "Y": 1, "Z": 2}


@dataclass(frozen=True, eq=False)
class Bvh:
    """A BVH file's skeleton and frames.

    Attributes
    ----------
    path
        The file read.
    names
        Joint names; end sites are named ``<parent>.end``.
    parent
        Parent index of each joint (−1 for the root).
    offset
        (J, 3) offsets from the parent [m] (converted from cm when the rig is in cm).
    channels
        Each joint's channel names (end sites: none).
    frames
        (F, C) channel values, positions converted to [m], rotations in degrees.
    frame_time
        Seconds per frame [s].
    unit
        ``"cm"`` or ``"m"``: the unit the file was read in.
    """

    path: str
    names: tuple[str, ...]
    parent: tuple[int, ...]
    offset: np.ndarray
    channels: tuple[tuple[str, ...], ...]
    frames: np.ndarray
    frame_time: float
    unit: str

    @property
    def t(self) -> np.ndarray:
        """Frame times [s], from 0."""
        return np.arange(len(self.frames)) * self.frame_time

    def channel_index(self, joint: str, channel: str) -> int:
        """Column of ``channel`` (``Xrotation``) of ``joint`` in ``frames``."""
        start = 0
        for name, ch in zip(self.names, self.channels, strict=True):
            if name == joint:
                return start + ch.index(channel)
            start += len(ch)
        raise KeyError(joint)

    def world(self) -> tuple[np.ndarray, np.ndarray]:
        """World positions (F, J, 3) [m] and rotations (F, J, 3, 3) of every joint, BVH axes."""
        f = len(self.frames)
        pos = np.zeros((f, len(self.names), 3))
        rot = np.zeros((f, len(self.names), 3, 3))
        col = 0
        for j, (p, ch) in enumerate(zip(self.parent, self.channels, strict=True)):
            local = np.broadcast_to(np.eye(3), (f, 3, 3)).copy()
            trans = np.broadcast_to(self.offset[j], (f, 3)).copy()
            for c in ch:
                v = self.frames[:, col]
                col += 1
                axis = _AXES[c[0].upper()]
                if c[1:].lower() == "position":
                    trans[:, axis] = v + (self.offset[j, axis] if p >= 0 else 0.0)
                else:
                    local = local @ _rotation(axis, np.radians(v))
            if p < 0:
                pos[:, j], rot[:, j] = trans, local
            else:
                pos[:, j] = pos[:, p] + np.einsum("fij,fj->fi", rot[:, p], trans)
                rot[:, j] = rot[:, p] @ local
        return pos, rot


def _rotation(axis: int, angle: np.ndarray) -> np.ndarray:
    """Rotation matrices (F, 3, 3) by ``angle`` [rad] about axis 0, 1 or 2."""
    c, s = np.cos(angle), np.sin(angle)
    r = np.zeros((*np.shape(angle), 3, 3))
    i, k = [a for a in range(3) if a != axis]
    r[..., axis, axis] = 1.0
    r[..., i, i], r[..., k, k] = c, c
    r[..., i, k], r[..., k, i] = -s, s
    return r


class _Tokens:
    """Whitespace tokens of the hierarchy with their line numbers."""

    def __init__(self, path: Path, lines: list[str]):
        self.path = path
        self.items = [(w, n + 1) for n, ln in enumerate(lines) for w in ln.split()]
        self.i = 0

    def next(self, what: str) -> tuple[str, int]:
        if self.i >= len(self.items):
            line = self.items[-1][1] if self.items else 1
            raise MotionFileError(self.path, line, f"the file ends where {what} was expected")
        self.i += 1
        return self.items[self.i - 1]

    def expect(self, word: str) -> int:
        w, n = self.next(repr(word))
        if w.upper() != word.upper():
            raise MotionFileError(self.path, n, f"found {w!r}; expected {word!r}")
        return n

    def number(self, what: str) -> float:
        w, n = self.next(what)
        try:
            v = float(w)
        except ValueError:
            raise MotionFileError(self.path, n, f"{what} is {w!r}; expected a number") from None
        if not np.isfinite(v):
            raise MotionFileError(self.path, n, f"{what} is {w!r}; expected a finite number")
        return v


def read_bvh(path: str | Path) -> Bvh:
    """Read a BVH file (any rig, any channel order).

    Raises
    ------
    MotionFileError
        Naming the file and line: a malformed hierarchy, an unknown channel, a frame line
        with the wrong number of values, a value that is not a finite number, fewer frame
        lines than ``Frames:`` says (a truncated file).
    """
    path = Path(path)
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    try:
        motion_at = next(i for i, ln in enumerate(lines) if ln.strip().upper() == "MOTION")
    except StopIteration:
        raise MotionFileError(path, None, "no MOTION section; expected a BVH file") from None
    names, parent, offset, channels = _hierarchy(_Tokens(path, lines[:motion_at]))
    n_channels = sum(len(c) for c in channels)
    frames, frame_time = _motion(path, lines, motion_at, n_channels)
    off, unit = _in_metres(np.array(offset, dtype=float), parent, channels, frames)
    return Bvh(
        str(path), tuple(names), tuple(parent), off, tuple(channels), frames, frame_time, unit
    )


def _channels(tok: _Tokens, name: str) -> tuple[str, ...]:
    """The CHANNELS line of joint ``name``: each channel checked and spelled ``Xrotation``."""
    tok.expect("CHANNELS")
    count = tok.number(f"the channel count of {name}")
    out = []
    for _ in range(int(count)):
        c, cn = tok.next(f"a channel of {name}")
        if len(c) < 2 or c[0].upper() not in _AXES or c[1:].lower() not in _KINDS:
            raise MotionFileError(
                tok.path,
                cn,
                f"unknown channel {c!r} of {name}; expected X/Y/Z position or rotation",
            )
        out.append(c[0].upper() + c[1:].lower())
    return tuple(out)


def _hierarchy(tok: _Tokens):
    """The HIERARCHY section: joint names, parents, offsets (file units) and channels."""
    tok.expect("HIERARCHY")
    names: list[str] = []
    parent: list[int] = []
    offset: list[list[float]] = []
    channels: list[tuple[str, ...]] = []
    stack: list[int] = []
    word, n = tok.next("ROOT")
    if word.upper() != "ROOT":
        raise MotionFileError(tok.path, n, f"found {word!r}; expected ROOT")
    while True:
        if word.upper() in ("ROOT", "JOINT", "END"):
            if word.upper() == "END":
                tok.expect("Site")
                name = f"{names[stack[-1]]}.end"
            else:
                name, _ = tok.next("a joint name")
            tok.expect("{")
            names.append(name)
            parent.append(stack[-1] if stack else -1)
            tok.expect("OFFSET")
            offset.append([tok.number(f"OFFSET of {name}") for _ in range(3)])
            channels.append(() if word.upper() == "END" else _channels(tok, name))
            stack.append(len(names) - 1)
        elif word == "}":
            stack.pop()
            if not stack:
                return names, parent, offset, channels
        else:
            raise MotionFileError(tok.path, n, f"found {word!r}; expected JOINT, End Site or }}")
        word, n = tok.next("JOINT, End Site or }")


def _motion(path: Path, lines: list[str], motion_at: int, n_channels: int):
    """The MOTION section: the frames (F, channels) and the frame time [s]."""
    rest = [
        (i + 1, lines[i].strip()) for i in range(motion_at + 1, len(lines)) if lines[i].strip()
    ]
    n_frames = frame_time = None
    k = 0
    for key in ("frames:", "frame time:"):
        if k >= len(rest) or not rest[k][1].lower().startswith(key):
            line = rest[k][0] if k < len(rest) else motion_at + 1
            raise MotionFileError(path, line, f"expected '{key[:-1].title()}:' here")
        value = rest[k][1][len(key) :].strip()
        try:
            if key == "frames:":
                n_frames = int(value)
            else:
                frame_time = float(value)
        except ValueError:
            raise MotionFileError(path, rest[k][0], f"{key} {value!r} is not a number") from None
        k += 1
    if not frame_time or frame_time <= 0 or not np.isfinite(frame_time):
        raise MotionFileError(path, rest[k - 1][0], "Frame Time must be a positive number")
    data = [_frame(path, line, text, n_channels) for line, text in rest[k:]]
    if len(data) < n_frames:
        last = rest[-1][0] if rest else motion_at + 1
        raise MotionFileError(
            path, last, f"{len(data)} frame lines; Frames: says {n_frames} (truncated?)"
        )
    if len(data) > n_frames:
        raise MotionFileError(
            path, rest[k + n_frames][0], f"more frame lines than Frames: {n_frames}"
        )
    return np.array(data, dtype=float).reshape(len(data), n_channels), frame_time


def _frame(path: Path, line: int, text: str, n_channels: int) -> list[float]:
    """One frame line's values, checked: their count and that each is a finite number."""
    values = text.split()
    if len(values) != n_channels:
        raise MotionFileError(
            path,
            line,
            f"{len(values)} values; expected {n_channels} (the channels of the hierarchy)",
        )
    try:
        row = [float(v) for v in values]
    except ValueError as exc:
        raise MotionFileError(path, line, f"not a number: {exc}") from None
    if not np.all(np.isfinite(row)):
        raise MotionFileError(path, line, "not a finite number (NaN or infinity)")
    return row


def _in_metres(off: np.ndarray, parent, channels, frames: np.ndarray):
    """Offsets and position channels in metres (``frames`` converted in place), and the
    file's unit: centimetres when the rig at rest is taller than 5 units."""
    rest_pos = np.zeros_like(off)
    for j, p in enumerate(parent):
        rest_pos[j] = off[j] + (rest_pos[p] if p >= 0 else 0.0)
    height = float(np.ptp(rest_pos, axis=0).max()) if len(off) > 1 else 0.0
    if height <= 5.0:
        return off, "m"
    col = 0
    for ch in channels:
        for c in ch:
            if c.endswith("position"):
                frames[:, col] /= 100.0
            col += 1
    return off / 100.0, "cm"


def write_bvh(path: str | Path, fig, t, q, fps: float = 30.0) -> Path:
    """Write joint angles ``q`` [rad] (S, n) at times ``t`` [s] (S,) of a sized figure (a
    batch of one) as BVH, resampled by linear interpolation to ``fps`` frames per second.

    The frames run from ``t[0]`` to ``t[-1]``: ``floor(duration·fps) + 1`` of them, the last
    at or before the end.
    """
    path = Path(path)
    body = fig.body
    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    duration = float(t[-1] - t[0])
    tf = t[0] + np.arange(int(np.floor(duration * fps + 1e-9)) + 1) / fps
    qf = np.column_stack([np.interp(tf, t, q[:, j]) for j in range(q.shape[1])])
    origin = np.asarray(body.origin).reshape(-1, body.n_dof, 3)[0]
    axis = np.asarray(body.axis)
    children: dict[int, list[int]] = {i: [] for i in range(body.n_dof)}
    for i, p in enumerate(body.parent):
        if p >= 0:
            children[p].append(i)
    ends: dict[int, np.ndarray] = {}
    for _name, (link, off) in body.points.items():
        if not children[link] and link not in ends:
            ends[link] = np.asarray(off).reshape(-1, 3)[0]

    def cm(v):
        return " ".join(f"{100.0 * x:.4f}" for x in BVH_FROM_SGM @ v)

    out: list[str] = ["HIERARCHY"]

    def block(i: int, depth: int) -> None:
        pad = "  " * depth
        kind = "ROOT" if body.parent[i] < 0 else "JOINT"
        out.append(f"{pad}{kind} {body.names[i]}")
        out.append(f"{pad}{{")
        out.append(f"{pad}  OFFSET {cm(origin[i] if kind == 'JOINT' else np.zeros(3))}")
        if kind == "ROOT":
            out.append(
                f"{pad}  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
            )
        else:
            out.append(f"{pad}  CHANNELS 3 Zrotation Xrotation Yrotation")
        for c in children[i]:
            block(c, depth + 1)
        if not children[i]:
            out.append(f"{pad}  End Site")
            out.append(f"{pad}  {{")
            out.append(f"{pad}    OFFSET {cm(ends.get(i, np.zeros(3)))}")
            out.append(f"{pad}  }}")
        out.append(f"{pad}}}")

    roots = [i for i, p in enumerate(body.parent) if p < 0]
    if len(roots) != 1:
        raise ValueError(f"write_bvh: the figure has {len(roots)} root joints; expected one")
    block(roots[0], 0)
    out += ["MOTION", f"Frames: {len(tf)}", f"Frame Time: {1.0 / fps:.8f}"]
    # each joint turns about its axis: in BVH axes, a rotation about X (left) by ±q
    bvh_axis = axis @ BVH_FROM_SGM.T
    order = []

    def walk(i: int) -> None:
        order.append(i)
        for c in children[i]:
            walk(c)

    walk(roots[0])
    root_pos = 100.0 * (BVH_FROM_SGM @ origin[roots[0]])
    for k in range(len(tf)):
        vals: list[float] = []
        for i in order:
            if body.parent[i] < 0:
                vals += list(root_pos)
            rot = np.degrees(qf[k, i]) * bvh_axis[i]  # (X, Y, Z) rotation of a single axis
            vals += [rot[2], rot[0], rot[1]]
        out.append(" ".join(f"{v:.6f}" for v in vals))
    text = "\n".join(out) + "\n"
    # atomically, into a folder made if need be, as every output of the toolkit
    write_atomic(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    return path
