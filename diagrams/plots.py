"""Figures: signals against time, and robot trajectories with their outlines."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["figure", "plot_signals", "draw_robot", "save", "plot_loop"]


def figure(rows: int = 1, cols: int = 1, size=(7.0, 4.0), **kw):
    """A matplotlib figure on the non-interactive Agg backend."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt.subplots(rows, cols, figsize=size, squeeze=False, **kw)


def save(fig, path) -> Path:
    """Lay ``fig`` out tightly, write it as a PNG at 110 dpi and close it."""
    import matplotlib.pyplot as plt

    path = Path(path)
    fig.tight_layout()
    # tight_layout leaves a placeholder layout engine, for which savefig would lay the figure out
    # (a whole draw without rendering) before drawing it; there is nothing left to lay out
    fig.set_layout_engine(None)
    fig.savefig(path, dpi=110)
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
