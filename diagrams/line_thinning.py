"""Long time series drawn as the pixels show them: M4 thinning (Jugel et al., "M4: a
visualization-oriented time series data aggregation", VLDB 2014).

A line of 15 000 samples on an axes 600 pixels wide costs Agg most of a figure's drawing time
(0.64 s against 0.24 s thinned, a two-axes figure of ten such lines). Per column of width one
half pixel (``bins`` = twice the axes' width in pixels), M4 keeps the column's first, last,
lowest and highest sample, in their order: the polyline through them crosses each column over the
same vertical span as the whole line, enters and leaves it at the same points, so the rasterised
line is the same to within antialiasing, and the data limits (autoscaling, ticks) are unchanged.
"""

from __future__ import annotations

import numpy as np

__all__ = ["m4_indices", "thin_lines"]


def m4_indices(x: np.ndarray, y: np.ndarray, bins: int) -> np.ndarray:
    """Increasing indices of the samples M4 keeps of ``(x, y)`` (``x`` non-decreasing) in ``bins``
    equal columns over ``[x[0], x[-1]]``."""
    n = len(x)
    if n <= 4 * bins or not x[-1] > x[0]:
        return np.arange(n)
    column = np.minimum(((x - x[0]) * (bins / (x[-1] - x[0]))).astype(np.int64), bins - 1)
    starts = np.flatnonzero(np.r_[True, column[1:] != column[:-1]])  # the columns are runs of indices
    ends = np.r_[starts[1:], n] - 1
    keep = [starts, ends]
    for extreme in (np.minimum, np.maximum):
        at = np.flatnonzero(y == np.repeat(extreme.reduceat(y, starts), ends - starts + 1))
        keep.append(at[np.r_[True, column[at[1:]] != column[at[:-1]]]])  # the first of each column
    return np.unique(np.concatenate(keep))


def _thinnable(line) -> bool:
    marker = line.get_marker()
    return marker in (None, "", " ", "None", "none")


def thin_lines(fig, dpi: float) -> None:
    """Replace the data of ``fig``'s long lines (no markers, real numbers, ``x`` non-decreasing, finite) by their
    M4 samples for axes of their width at ``dpi``."""
    for ax in fig.axes:
        width = ax.get_position().width * fig.get_figwidth() * dpi
        bins = max(int(2 * width), 1)
        for line in ax.get_lines():
            x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
            if x.dtype.kind not in "fiu" or y.dtype.kind not in "fiu":  # dates, categories, units: as given
                continue
            x, y = x.astype(float, copy=False), y.astype(float, copy=False)
            if len(x) <= 4 * bins or x.shape != y.shape or x.ndim != 1 or not _thinnable(line):
                continue
            if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(np.diff(x) >= 0)):
                continue
            keep = m4_indices(x, y, bins)
            line.set_data(x[keep], y[keep])
