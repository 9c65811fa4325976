"""plots.save writes the PNG that tight_layout + savefig writes, legends and all, with less work."""

import numpy as np
import pytest

pytest.importorskip("matplotlib")
from PIL import Image  # noqa: E402  (matplotlib's own dependency)

from diagrams.plots import figure, save  # noqa: E402


def reference(fig, path):
    """What save did before: tight_layout, then savefig at 110 dpi."""
    import matplotlib.pyplot as plt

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
