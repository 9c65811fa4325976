"""Figures: signals against time, and robot trajectories with their outlines."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .line_thinning import thin_lines

__all__ = ["figure", "plot_signals", "draw_robot", "save", "plot_loop"]


def figure(rows: int = 1, cols: int = 1, size=(7.0, 4.0), **kw):
    """A matplotlib figure drawn by Agg and its ``(rows, cols)`` array of axes; ``kw`` as
    ``Figure.subplots``' (``sharex``, ``gridspec_kw``...). Not known to pyplot (nothing to close)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    FigureCanvasAgg(fig)
    return fig, fig.subplots(rows, cols, squeeze=False, **kw)


# zlib's fastest level: the same pixels, written in 60 % of the time of the default (6) for
# files 14 % larger (the 29 thesis figures: 0.63 s against 1.03 s, 2.2 MB against 1.95 MB)
_PNG_COMPRESSION = 1

_SUBPLOT_PARAMETERS = ("left", "bottom", "right", "top", "wspace", "hspace")


def _inside(box, outer) -> bool:
    return box.x0 >= outer.x0 and box.x1 <= outer.x1 and box.y0 >= outer.y0 and box.y1 <= outer.y1


def _pin(legend, box) -> None:
    """Fix ``legend`` where it is (``box``, its extent): a "best" place is not searched again
    (matplotlib >= 3.8; before, the drawing searches it). A legend anchored at a point is kept
    as it is: its place is not searched."""
    anchor = legend.get_bbox_to_anchor()
    if hasattr(legend, "set_loc") and anchor.width > 0 and anchor.height > 0:
        legend.set_loc(((box.x0 - anchor.x0) / anchor.width, (box.y0 - anchor.y0) / anchor.height))


def _legend_boxes(fig, dpi, legends) -> list:
    """The figure at ``dpi``, each axes at the place its aspect gives it (as drawing does): the
    extents of ``legends``."""
    fig.set_dpi(dpi)
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        locator = ax.get_axes_locator()
        ax.apply_aspect(locator(ax, renderer) if locator else None)
    return [leg.get_window_extent(renderer) for _, leg in legends]


def _lay_out_and_write(fig, path: Path, dpi: int) -> None:
    """``tight_layout(); savefig(path, dpi=dpi)``, legends inside their axes left out of the layout."""
    legends = [(ax, ax.get_legend()) for ax in fig.axes if ax.get_legend() is not None]
    legends = [(ax, leg) for ax, leg in legends if leg.get_in_layout()]
    for _, leg in legends:
        leg.set_in_layout(False)
    layout_dpi, start = fig.dpi, {k: getattr(fig.subplotpars, k) for k in _SUBPLOT_PARAMETERS}
    fig.tight_layout()
    boxes = _legend_boxes(fig, dpi, legends)
    if not all(_inside(box, ax.bbox) for (ax, _), box in zip(legends, boxes)):
        for _, leg in legends:  # one sticks out: the layout makes room for them
            leg.set_in_layout(True)
        fig.set_dpi(layout_dpi)
        fig.subplots_adjust(**start)  # the layout from where the first one started
        fig.tight_layout()
        boxes = _legend_boxes(fig, dpi, legends)
    for (_, leg), box in zip(legends, boxes):
        _pin(leg, box)
        leg.set_in_layout(True)
    # tight_layout leaves a placeholder layout engine, for which savefig would lay the figure out
    # (a whole draw without rendering) before drawing it; there is nothing left to lay out
    fig.set_layout_engine(None)
    fig.savefig(path, dpi=dpi, pil_kwargs={"compress_level": _PNG_COMPRESSION})


def save(fig, path, dpi: int = 110) -> Path:
    """Lay ``fig`` out tightly, write it as a PNG and close it.

    The axes' legends are left out of the layout where they lie inside their axes (a "best" place
    does, if the legend fits), as they then do not change it; their place, searched once (at the
    PNG's dpi, where the drawing would search it again), is kept for the drawing. The PNG has the
    pixels ``tight_layout(); savefig(path, dpi=dpi)`` writes, long time series drawn from their M4
    samples (:mod:`.line_thinning`: the same pixels, a third of the drawing time), the PNG compressed
    at zlib's fastest level."""
    path = Path(path)
    thin_lines(fig, dpi)
    _lay_out_and_write(fig, path, dpi)
    if fig.canvas.manager is not None:  # a pyplot figure: pyplot lets it go
        import matplotlib.pyplot as plt

        plt.close(fig)
    return path


def plot_signals(results: dict, signal: str, path, labels=None, title: str = "", ylabel: str = "") -> Path:
    """One subplot per component of ``signal``, one line per variant in ``results``."""
    first = next(iter(results.values()))
    size = first[signal].shape[1]
    fig, axes = figure(size, 1, size=(7.0, 2.2 * size + 0.6), sharex=True)
    for vname, res in results.items():
        for i in range(size):
            axes[i, 0].plot(res.time, res[signal][:, i], label=vname, lw=1.0)
    for i in range(size):
        axes[i, 0].set_ylabel(labels[i] if labels else f"{signal}[{i + 1}]")
        axes[i, 0].grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    if len(results) > 1:
        axes[0, 0].legend(fontsize=8, ncol=min(4, len(results)))
    if title:
        axes[0, 0].set_title(title)
    return save(fig, path)


def draw_robot(ax, q, size: float = 0.25, color="C0") -> None:
    """A differential-drive outline (body triangle pointing along theta) at pose ``q``."""
    x, y, th = q
    pts = np.array([[1.0, 0.0], [-0.6, 0.55], [-0.6, -0.55], [1.0, 0.0]]) * size
    c, s = np.cos(th), np.sin(th)
    R = np.array([[c, -s], [s, c]])
    p = pts @ R.T + [x, y]
    ax.fill(p[:, 0], p[:, 1], color=color, alpha=0.35, lw=0.8, ec=color)


def plot_loop(results: dict, setpoint: str, response: str, command: str, path, response_label: str,
              command_label: str, limits=None, title: str = "", extra: dict | None = None) -> Path:
    """A control loop as an engineer reads it: the setpoint (dashed) and each variant's response on one
    axis, the commands below with the saturation ``limits`` (lower, upper) drawn; a legend and units
    (in the labels, e.g. ``"speed [rad/s]"``). ``extra`` adds ``{label: (time, values)}`` lines on the
    response axis (a closed form, say)."""
    fig, axes = figure(2, 1, size=(7.5, 5.6), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    top, bottom = axes[0, 0], axes[1, 0]
    first = next(iter(results.values()))
    top.plot(first.time, first[setpoint][:, 0], "k--", lw=1.2, label="setpoint")
    for vname, res in results.items():
        top.plot(res.time, res[response][:, 0], lw=1.3, label=vname)
        bottom.plot(res.time, res[command][:, 0], lw=1.0, label=vname)
    for label, (t, v) in (extra or {}).items():
        top.plot(t, v, ":", lw=1.5, label=label)
    if limits is not None:
        for k, lim in enumerate(limits):
            if lim is not None:
                bottom.axhline(lim, color="C3", ls=":", lw=1.2, label="saturation limits" if k == 0 else None)
    top.set_ylabel(response_label)
    bottom.set_ylabel(command_label)
    bottom.set_xlabel("t [s]")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    if title:
        top.set_title(title)
    return save(fig, path)
