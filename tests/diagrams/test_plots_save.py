"""plots.save writes the PNG that tight_layout + savefig writes, legends and all, with less work;
its long time series thinned to the samples M4 keeps (drawn the same to within antialiasing)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("matplotlib")
from PIL import Image  # noqa: E402  (matplotlib's own dependency)

from diagrams.line_thinning import m4_indices, thin_lines  # noqa: E402
from diagrams.plots import figure, save  # noqa: E402


def reference(fig, path, thin=True):
    """What save did before: tight_layout, then savefig at 110 dpi (of the thinned lines)."""
    import matplotlib.pyplot as plt

    if thin:
        thin_lines(fig, 110)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def pixels(path):
    return np.asarray(Image.open(path).convert("RGBA"))


def noisy_lines():
    """Two stacked axes sharing x, 'best' legend among many points, a title."""
    fig, axes = figure(2, 1, size=(4.0, 3.0), sharex=True)
    t = np.linspace(0, 10, 3000)
    for k in range(3):
        axes[0, 0].plot(t, np.sin(t + k) + 0.1 * np.cos(37 * t), lw=0.8, label=f"line {k}")
        axes[1, 0].plot(t, np.cos(t * (k + 1)), lw=0.8)
    axes[0, 0].legend(fontsize=7)
    axes[0, 0].set_title("title")
    axes[1, 0].set_xlabel("t [s]")
    return fig


def legend_outside():
    """A legend beside the axes: the layout must make room for it."""
    fig, axes = figure(1, 1, size=(4.0, 3.0))
    axes[0, 0].plot([0, 1, 2], [1, 0, 2], label="a rather long legend label")
    axes[0, 0].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return fig


def equal_aspect():
    """A trajectory with equal aspect (the axes shrink when drawn) and a 'best' legend."""
    fig, axes = figure(1, 1, size=(5.0, 3.0))
    a = np.linspace(0, 2 * np.pi, 400)
    axes[0, 0].plot(np.cos(a), np.sin(a), "k-", label="leader")
    axes[0, 0].plot(2 * np.cos(a), 2 * np.sin(a) + 0.5, label="follower")
    axes[0, 0].set_aspect("equal")
    axes[0, 0].legend(fontsize=8)
    return fig


@pytest.mark.parametrize("make", [noisy_lines, legend_outside, equal_aspect])
def test_save_writes_the_pixels_of_tight_layout_and_savefig(tmp_path, make):
    ours = save(make(), tmp_path / "ours.png")
    theirs = reference(make(), tmp_path / "theirs.png")
    assert ours == tmp_path / "ours.png"
    np.testing.assert_array_equal(pixels(ours), pixels(theirs))


def test_save_keeps_the_legend_where_the_search_put_it(tmp_path):
    fig = equal_aspect()
    legend = fig.axes[0].get_legend()
    save(fig, tmp_path / "f.png")
    assert legend.get_in_layout()  # put back as it was
    if hasattr(legend, "set_loc"):
        assert isinstance(legend._loc, tuple)  # fixed: the drawing did not search again


def ink(path):
    """The pixels where a line is drawn (darker than half grey in some channel)."""
    return (pixels(path)[..., :3] < 128).any(axis=2)


def test_thinning_draws_the_same_pixels_to_within_antialiasing(tmp_path):
    fig = noisy_lines()
    assert sum(len(line.get_xdata()) for line in fig.axes[0].get_lines()) == 9000
    thinned, whole = reference(fig, tmp_path / "thin.png"), reference(noisy_lines(), tmp_path / "whole.png", thin=False)
    kept = sum(len(line.get_xdata()) for line in fig.axes[0].get_lines())
    assert kept < 0.8 * 9000  # something was left out
    a, b = ink(thinned), ink(whole)
    assert a.sum() > 0.9 * b.sum()
    assert not (a & ~grown(b)).any() and not (b & ~grown(a)).any()  # each one's ink within a pixel of the other's


def grown(mask):
    """``mask`` and its 8 neighbours."""
    padded = np.pad(mask, 1)
    h, w = mask.shape
    return np.any([padded[i:i + h, j:j + w] for i in range(3) for j in range(3)], axis=0)


def test_thinning_leaves_markers_unordered_x_non_finite_dates_and_short_lines_alone():
    fig, axes = figure(1, 1)
    t = np.linspace(0, 1, 20000)
    y = np.sin(50 * t)
    walk = np.cos(9 * t)  # x goes back and forth
    nan = y.copy()
    nan[5] = np.nan
    lines = [axes[0, 0].plot(t, y, "o")[0], axes[0, 0].plot(walk, y)[0], axes[0, 0].plot(t, nan)[0],
             axes[0, 0].plot(t[:100], y[:100])[0], axes[0, 0].plot(t, y)[0]]
    _, dated = figure(1, 1)
    days = np.datetime64("2026-01-01") + np.arange(20000).astype("timedelta64[m]")
    lines.append(dated[0, 0].plot(days, y)[0])
    thin_lines(fig, 110)
    thin_lines(dated[0, 0].figure, 110)
    assert [len(line.get_xdata()) for line in lines[:4]] == [20000, 20000, 20000, 100]
    assert len(lines[4].get_xdata()) < 20000 and len(lines[5].get_xdata()) == 20000


@settings(max_examples=80, deadline=None)
@given(st.integers(5, 3000), st.integers(1, 100), st.integers(0, 2**32 - 1), st.booleans())
def test_m4_keeps_each_columns_first_last_lowest_and_highest(n, bins, seed, ties):
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(0, 1, n) * (rng.uniform(size=n) > 0.1))  # repeats allowed
    y = rng.integers(-3, 3, n).astype(float) if ties else rng.normal(size=n)
    keep = m4_indices(x, y, bins)
    assert np.all(np.diff(keep) > 0) and keep[0] == 0 and keep[-1] == n - 1
    if n <= 4 * bins or not x[-1] > x[0]:
        assert len(keep) == n
        return
    column = np.minimum(((x - x[0]) * (bins / (x[-1] - x[0]))).astype(int), bins - 1)
    assert len(keep) <= 4 * len(np.unique(column))
    for c in np.unique(column):
        inside, kept = np.flatnonzero(column == c), keep[column[keep] == c]
        assert kept[0] == inside[0] and kept[-1] == inside[-1]
        assert y[kept].min() == y[inside].min() and y[kept].max() == y[inside].max()
