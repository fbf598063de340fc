"""Shape-preserving piecewise cubic Hermite interpolation (PCHIP), vectorised.

The slopes are those of :class:`scipy.interpolate.PchipInterpolator` (Fritsch & Carlson 1980,
with scipy's one-sided end conditions), so results agree with scipy to rounding; unlike scipy,
the values may differ per query (``y`` of shape ``(..., k)``), which makes the second stage of a
tensor-product 2-D interpolation a single vectorised call. The interpolant is exact at the
nodes and C¹ between them; queries outside the nodes are clamped to the end values.
"""

from __future__ import annotations

from dataclasses import dataclass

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
    yb, kb = np.broadcast_arrays(y, k[..., None])
    db, _ = np.broadcast_arrays(d, k[..., None])
    y0 = np.take_along_axis(yb, kb, axis=-1)[..., 0]
    y1 = np.take_along_axis(yb, kb + 1, axis=-1)[..., 0]
    d0 = np.take_along_axis(db, kb, axis=-1)[..., 0]
    d1 = np.take_along_axis(db, kb + 1, axis=-1)[..., 0]
    return hermite(x[k], x[k + 1], y0, y1, d0, d1, xc), clamped


def hermite(x0, x1, y0, y1, d0, d1, xc) -> np.ndarray:
    """The cubic Hermite interpolant of one interval ``[x0, x1]`` at ``xc`` inside it.

    Parameters
    ----------
    x0, x1
        Interval ends, broadcasting arrays.
    y0, y1, d0, d1
        Values and slopes at the ends.
    xc
        Query points inside the interval.
    """
    h = x1 - x0
    t = (xc - x0) / h
    t2, t3 = t * t, t * t * t
    return (
        (2 * t3 - 3 * t2 + 1) * y0
        + (t3 - 2 * t2 + t) * h * d0
        + (-2 * t3 + 3 * t2) * y1
        + (t3 - t2) * h * d1
    )


@dataclass(frozen=True, eq=False)
class PchipTables:
    """Many 1-D PCHIP interpolants, of different node counts, evaluated in one call.

    Built once from ``(x, y)`` pairs (:meth:`build`); the slopes are computed there, so an
    evaluation is only a gather and the Hermite cubic. Each query names the table it reads,
    so one call evaluates every neighbour factor and grid row of a figure. Values and clamp
    flags equal :func:`pchip` of each table to the last bit.

    Attributes
    ----------
    x, y, d
        Nodes, values and slopes, shape (n_tables, k_max); rows shorter than ``k_max`` are
        padded (nodes with ``+inf`` in ``inner``, which the interval search never passes).
    inner
        The interior nodes ``x[1 : n - 1]`` of each row, ``+inf`` beyond, (n_tables, k_max - 1).
    lo, hi
        First and last node of each row, (n_tables,).
    """

    x: np.ndarray
    y: np.ndarray
    d: np.ndarray
    inner: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    @classmethod
    def build(cls, tables) -> PchipTables:
        """Tables from a sequence of ``(x, y)``, each ``x`` (k,) increasing and ``y`` (k,)."""
        tables = [(np.asarray(x, float).ravel(), np.asarray(y, float).ravel()) for x, y in tables]
        k = max([2, *(x.size for x, _ in tables)])
        n = len(tables)
        x_, y_, d_ = np.zeros((n, k)), np.zeros((n, k)), np.zeros((n, k))
        inner = np.full((n, k - 1), np.inf)
        for i, (x, y) in enumerate(tables):
            if x.size == 1:  # a constant: one interval [x0, x0 + 1] with equal ends, slope 0
                x_[i, :2], y_[i, :2] = (x[0], x[0] + 1.0), y[0]
                continue
            x_[i, : x.size], y_[i, : x.size] = x, y
            d_[i, : x.size] = pchip_slopes(x, y)
            inner[i, : x.size - 2] = x[1:-1]
        lo = np.array([x[0] for x, _ in tables]) if tables else np.zeros(0)
        hi = np.array([x[-1] for x, _ in tables]) if tables else np.zeros(0)
        for a in (x_, y_, d_, inner, lo, hi):
            a.setflags(write=False)
        return cls(x_, y_, d_, inner, lo, hi)

    def at(self, table) -> PchipQuery:
        """The tables ``table`` (an integer array), bound for evaluation at many points."""
        table = np.asarray(table, dtype=int)
        return PchipQuery(
            self.lo[table],
            self.hi[table],
            self.inner[table],
            table * self.x.shape[1],
            self.x.ravel(),
            self.y.ravel(),
            self.d.ravel(),
        )

    def __call__(self, table, xq) -> tuple[np.ndarray, np.ndarray]:
        """Evaluate table ``table[...]`` at ``xq[...]`` (broadcasting integer and float arrays).

        Returns
        -------
        values, clamped
            As :func:`pchip`: the values, and True where ``xq`` lay outside the table's nodes.
        """
        return self.at(table)(xq)


@dataclass(frozen=True, eq=False)
class PchipQuery:
    """Rows of a :class:`PchipTables` chosen once (:meth:`PchipTables.at`), evaluated often.

    The attributes are the chosen rows' first and last nodes, interior nodes, offsets into
    the flattened tables, and those flattened nodes, values and slopes.
    """

    lo: np.ndarray
    hi: np.ndarray
    inner: np.ndarray
    base: np.ndarray
    x: np.ndarray
    y: np.ndarray
    d: np.ndarray

    def __call__(self, xq) -> tuple[np.ndarray, np.ndarray]:
        """Values and clamp flags at ``xq`` [any unit of the nodes], broadcasting with the rows.

        Returns
        -------
        values, clamped
            As :func:`pchip`: the values, and True where ``xq`` lay outside the row's nodes.
        """
        xq = np.asarray(xq, dtype=float)
        clamped = (xq < self.lo) | (xq > self.hi)
        xc = np.minimum(np.maximum(xq, self.lo), self.hi)
        i0 = self.base + np.sum(self.inner <= xc[..., None], axis=-1)
        i1 = i0 + 1
        x, y, d = self.x, self.y, self.d
        return hermite(x[i0], x[i1], y[i0], y[i1], d[i0], d[i1], xc), clamped
