"""Shape-preserving piecewise cubic Hermite interpolation (PCHIP), vectorised.

The slopes are those of :class:`scipy.interpolate.PchipInterpolator` (Fritsch & Carlson 1980,
with scipy's one-sided end conditions), so results agree with scipy to rounding; unlike scipy,
the values may differ per query (``y`` of shape ``(..., k)``), which makes the second stage of a
tensor-product 2-D interpolation a single vectorised call. The interpolant is exact at the
nodes and C¹ between them; queries outside the nodes are clamped to the end values.
"""

from __future__ import annotations

import numpy as np


def _edge(h0, h1, m0, m1):
    d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    d = np.where(np.sign(d) != np.sign(m0), 0.0, d)
    big = (np.sign(m0) != np.sign(m1)) & (np.abs(d) > 3.0 * np.abs(m0))
    return np.where(big, 3.0 * m0, d)


def pchip_slopes(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Node slopes of the PCHIP interpolant; ``x`` (k,) increasing, ``y`` (..., k)."""
    h = np.diff(x)
    m = np.diff(y, axis=-1) / h
    if x.size == 2:
        return np.repeat(m, 2, axis=-1)
    w1 = 2.0 * h[1:] + h[:-1]
    w2 = h[1:] + 2.0 * h[:-1]
    flat = (np.sign(m[..., 1:]) != np.sign(m[..., :-1])) | (m[..., 1:] == 0) | (m[..., :-1] == 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        inner = (w1 + w2) / (w1 / m[..., :-1] + w2 / m[..., 1:])
    inner = np.where(flat, 0.0, inner)
    first = _edge(h[0], h[1], m[..., 0], m[..., 1])
    last = _edge(h[-1], h[-2], m[..., -1], m[..., -2])
    return np.concatenate([first[..., None], inner, last[..., None]], axis=-1)


def pchip(x: np.ndarray, y: np.ndarray, xq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Evaluate PCHIP through ``(x, y)`` at ``xq``, clamping outside ``[x[0], x[-1]]``.

    Parameters
    ----------
    x
        Nodes, shape (k,), strictly increasing, k ≥ 1.
    y
        Values, shape (..., k); the leading axes broadcast against ``xq``.
    xq
        Query points, any shape that broadcasts with ``y[..., 0]``.

    Returns
    -------
    values, clamped
        The interpolated values and a boolean array, True where ``xq`` lay outside the nodes.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    xq = np.asarray(xq, dtype=float)
    clamped = (xq < x[0]) | (xq > x[-1])
    if x.size == 1:
        return np.broadcast_to(y[..., 0], np.broadcast_shapes(y.shape[:-1], xq.shape)), clamped
    xc = np.clip(xq, x[0], x[-1])
    d = pchip_slopes(x, y)
    k = np.clip(np.searchsorted(x, xc, side="right") - 1, 0, x.size - 2)
    h = x[k + 1] - x[k]
    t = (xc - x[k]) / h
    yb, kb = np.broadcast_arrays(y, k[..., None])
    db, _ = np.broadcast_arrays(d, k[..., None])
    y0 = np.take_along_axis(yb, kb, axis=-1)[..., 0]
    y1 = np.take_along_axis(yb, kb + 1, axis=-1)[..., 0]
    d0 = np.take_along_axis(db, kb, axis=-1)[..., 0]
    d1 = np.take_along_axis(db, kb + 1, axis=-1)[..., 0]
    t2, t3 = t * t, t * t * t
    value = (
        (2 * t3 - 3 * t2 + 1) * y0
        + (t3 - 2 * t2 + t) * h * d0
        + (-2 * t3 + 3 * t2) * y1
        + (t3 - t2) * h * d1
    )
    return value, clamped
