"""measured_once: each axis' ticks computed once per state and each text laid out once per state
while a figure is laid out and drawn; the same pixels as without; matplotlib as it was after."""

import numpy as np
import pytest

pytest.importorskip("matplotlib")
from matplotlib.axis import Axis  # noqa: E402
from matplotlib.text import Text  # noqa: E402
from PIL import Image  # noqa: E402  (matplotlib's own dependency)

from diagrams.measured_once import measured_once  # noqa: E402
from diagrams.plots import figure  # noqa: E402


@pytest.fixture
def counted(monkeypatch):
    """How often matplotlib itself computed ticks and text layouts."""
    calls = {"ticks": 0, "layouts": 0}
    ticks, layout = Axis._update_ticks, Text._get_layout

    def count_ticks(self):
        calls["ticks"] += 1
        return ticks(self)

    def count_layout(self, renderer):
        calls["layouts"] += 1
        return layout(self, renderer)

    monkeypatch.setattr(Axis, "_update_ticks", count_ticks)
    monkeypatch.setattr(Text, "_get_layout", count_layout)
    return calls


def stacked():
    """Three axes sharing x (an offset text on y: values near 1e5), a title, rotated and wrapped
    text."""
    fig, axes = figure(3, 1, size=(4.0, 4.0), sharex=True)
    t = np.linspace(0, 10, 200)
    for k, ax in enumerate(axes[:, 0]):
        ax.plot(t, 1e5 + np.sin(t + k), lw=0.8, label=f"line {k}")
        ax.set_ylabel(f"y{k} [m]")
        ax.grid(alpha=0.3)
    axes[0, 0].set_title("a title")
    axes[0, 0].legend(fontsize=7)
    axes[2, 0].set_xlabel("t [s]")
    axes[1, 0].text(1, 1e5, "a long note that wraps around at the figure's edge " * 2, wrap=True)
    for label in axes[2, 0].get_xticklabels():
        label.set_rotation(30)
    return fig


def test_ticks_and_layouts_are_computed_once_per_state(counted):
    fig = stacked()
    counted.update(ticks=0, layouts=0)  # (asking for the rotated labels computed the ticks once)
    with measured_once(fig):
        fig.tight_layout()  # once per axis, at the first places
        assert counted["ticks"] == 6
        fig.canvas.draw()  # once per axis at the places the layout gave them, the texts laid out at 100 dpi already not
        first = dict(counted)
        assert first["ticks"] == 12
        fig.canvas.draw()  # nothing changed: nothing computed again but the wrapped text (placed lines)
        assert counted["ticks"] == first["ticks"] and counted["layouts"] == first["layouts"] + 1
        fig.axes[0].set_xlim(0, 5)  # the shared x axes' ticks are computed again, the y axes' not
        fig.canvas.draw()
        assert counted["ticks"] - first["ticks"] == 3


def test_without_it_ticks_are_computed_at_each_ask(counted):
    fig = stacked()
    fig.tight_layout()
    fig.canvas.draw()
    first = counted["ticks"]
    fig.canvas.draw()
    assert counted["ticks"] - first > 2 * 6  # several asks per axis


def test_a_changed_text_is_laid_out_again():
    fig, axes = figure(1, 1)
    text = axes[0, 0].text(0.5, 0.5, "ab")
    renderer = fig.canvas.get_renderer()
    with measured_once(fig):
        short = text.get_window_extent(renderer).width
        text.set_text("abab")
        long = text.get_window_extent(renderer).width
        text.set_fontsize(2 * text.get_fontsize())
        larger = text.get_window_extent(renderer).width
        text.set_rotation(90)
        turned = text.get_window_extent(renderer)
    assert short < long < larger
    assert turned.height == pytest.approx(larger, abs=1) and turned.width < larger / 2


def test_a_shared_formatter_is_put_back_as_the_axis_left_it():
    fig, axes = figure(2, 1, sharex=True)
    axes[0, 0].plot([1e5, 1e5 + 1], [0, 1])
    formatter = axes[0, 0].xaxis.get_major_formatter()
    assert axes[1, 0].xaxis.get_major_formatter() is formatter
    with measured_once(fig):
        fig.canvas.draw()
        axis = axes[0, 0].xaxis
        ticks = axis._update_ticks()
        left = formatter.get_offset(), list(formatter.format_ticks(axis.get_majorticklocs()))
        formatter.set_locs([0.0, 1.0])  # as another axis sharing it might
        assert formatter.get_offset() != left[0]
        assert axis._update_ticks() == ticks  # remembered
        assert formatter.get_offset() == left[0]


def pixels(path):
    return np.asarray(Image.open(path).convert("RGBA"))


def same_drawing_with_and_without_the_memo(tmp_path):
    """Two stacked figures, laid out and written, one within the memo: the same pixels."""
    ours, theirs = stacked(), stacked()
    with measured_once(ours):
        ours.tight_layout()
        ours.savefig(tmp_path / "ours.png", dpi=110)
    theirs.tight_layout()
    theirs.savefig(tmp_path / "theirs.png", dpi=110)
    np.testing.assert_array_equal(pixels(tmp_path / "ours.png"), pixels(tmp_path / "theirs.png"))


def test_the_drawing_is_the_one_without_the_memo(tmp_path):
    same_drawing_with_and_without_the_memo(tmp_path)


def test_matplotlib_is_as_it_was_after_nested_contexts_and_an_error():
    layout = Text._get_layout
    fig, other = stacked(), stacked()
    with pytest.raises(ZeroDivisionError):
        with measured_once(fig):
            with measured_once(other):
                assert Text._get_layout is not layout
            assert Text._get_layout is not layout  # the outer one still open
            1 / 0
    assert Text._get_layout is layout
    axes = [axis for f in (fig, other) for ax in f.axes for axis in ax._axis_map.values()]
    assert all("_update_ticks" not in vars(axis) for axis in axes)


def test_a_3d_axes_is_left_to_place_its_ticks_itself(tmp_path):
    def cube():
        fig, _ = figure(1, 1, size=(3.0, 3.0))
        fig.delaxes(fig.axes[0])
        ax = fig.add_subplot(projection="3d")
        ax.plot([0, 1, 2], [0, 2, 1], [1, 0, 2])
        return fig, ax

    ours, ax = cube()
    with measured_once(ours):
        assert all("_update_ticks" not in vars(axis) for axis in ax._axis_map.values())
        ours.savefig(tmp_path / "ours.png", dpi=60)
    theirs, _ = cube()
    theirs.savefig(tmp_path / "theirs.png", dpi=60)
    np.testing.assert_array_equal(pixels(tmp_path / "ours.png"), pixels(tmp_path / "theirs.png"))


def test_a_matplotlib_whose_internals_differ_draws_without_the_memo(tmp_path, monkeypatch):
    """The memo reads matplotlib's private attributes; where a version keeps others (AttributeError
    when the state is read), every ask is computed as without it: the same pixels, no error."""
    import diagrams.measured_once as memo

    def missing(*args):
        raise AttributeError("'Text' object has no attribute '_linespacing'")

    monkeypatch.setattr(memo, "_tick_state", missing)
    monkeypatch.setattr(memo, "_layout_state", missing)
    same_drawing_with_and_without_the_memo(tmp_path)
    assert not memo._layouts  # nothing was remembered


def test_an_artist_before_matplotlib_3_10_has_one_figure():
    from diagrams.measured_once import _root_figure

    class Old:  # get_figure() without root=, as before 3.10
        figure = "the figure"

        def get_figure(self):
            return self.figure

    assert _root_figure(Old()) == "the figure"
