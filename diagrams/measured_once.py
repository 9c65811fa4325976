"""A figure's ticks placed and its texts laid out once per state while it is laid out and drawn.

``tight_layout`` and ``savefig`` ask each axis for its ticks about ten times (its tight box, each
spine's box, the axis label's place, the drawing) and each text for its layout three or four
times (its box for the layout, for the axis label's place, for the drawing): for the 29 thesis
figures 1319 tick computations and 4406 text layouts, of which 374 and 1198 differ. Within
:func:`measured_once` an axis' ticks are computed again only when its view or data limits, its
place in pixels (and that of the axes its shared locator measures), the dpi, its tickers, lists
of ticks or tick settings changed; a text's layout only when its string, font, alignment,
rotation, line spacing or the dpi did (wrapped text always). The drawing is the one without:
the same ticks, labels and extents, the same pixels.
"""

from __future__ import annotations

import threading
from contextlib import contextmanager

__all__ = ["measured_once"]

_lock = threading.Lock()
_active = 0  # contexts open (the text memo is shared by all of them)
_layouts: dict = {}
_unmemoised_layout = None


def _root_figure(artist):
    """The figure ``artist`` is drawn in (``get_figure(root=True)`` from matplotlib 3.10 on)."""
    try:
        return artist.get_figure(root=True)
    except TypeError:  # before 3.10 an artist has one figure
        return artist.figure


def _tick_state(axis) -> tuple:
    """What ``axis._update_ticks()`` reads, the lists of ticks it fills (its own making of ticks
    only lengthens them) by identity."""
    fig = _root_figure(axis)
    major, minor = axis.major, axis.minor
    measured = getattr(major.locator, "axis", None)
    measured_box = measured.axes.bbox.bounds if getattr(measured, "axes", None) is not None else None
    ticks = axis.__dict__.get("majorTicks"), axis.__dict__.get("minorTicks")
    return (tuple(axis.get_view_interval()), tuple(axis.get_data_interval()), axis.axes.bbox.bounds, measured_box,
            fig.dpi, id(major.locator), id(major.formatter), id(minor.locator), id(minor.formatter),
            id(axis._scale), *(id(t) for t in ticks),
            repr(sorted(axis._major_tick_kw.items())), repr(sorted(axis._minor_tick_kw.items())))


def _tickers(axis) -> tuple:
    return axis.major.locator, axis.major.formatter, axis.minor.locator, axis.minor.formatter


def _memoised_ticks(axis):
    """``axis._update_ticks`` remembering its last answer, the state it was computed in and the
    state it left its locators and formatters in: an axis sharing them (``sharex``) may have set
    them since (a ScalarFormatter's offset, say), and they are put back as this axis left them."""
    compute = axis._update_ticks
    last = []

    def update_ticks():
        try:
            state = _tick_state(axis)
        except AttributeError:  # a matplotlib whose axes keep other attributes: no memory
            return compute()
        if last and last[0] == state:
            for ticker, left in zip(_tickers(axis), last[2]):
                vars(ticker).update(left)
            return list(last[1])
        ticks = compute()  # the state it leaves (the first call makes the lists of ticks)
        if all(hasattr(ticker, "__dict__") for ticker in _tickers(axis)):  # else not remembered
            last[:] = [_tick_state(axis), list(ticks), [dict(vars(ticker)) for ticker in _tickers(axis)]]
        return ticks

    return update_ticks


def _layout_state(text, renderer) -> tuple | None:
    """What ``Text._get_layout`` reads; None for wrapped text (its lines depend on its place)."""
    if text.get_wrap():
        return None
    fig = _root_figure(text)
    return (type(renderer), getattr(renderer, "dpi", None), None if fig is None else fig.dpi, text.get_text(),
            tuple(vars(text._fontproperties).items()), text.get_usetex(), text._parse_math, text._linespacing,
            text._multialignment, text._horizontalalignment, text._verticalalignment, text.get_rotation(),
            text.get_rotation_mode(), getattr(text, "_features", None), getattr(text, "_language", None))


def _memoised_layout(text, renderer):
    try:
        state = _layout_state(text, renderer)
        found = None if state is None else _layouts.get(state)
    except TypeError:  # a font property that cannot be a key (a list, say)
        state = None
    except AttributeError:  # a matplotlib whose texts keep other attributes: no memory
        state = None
    if state is None:
        return _unmemoised_layout(text, renderer)
    if found is None:
        found = _layouts[state] = _unmemoised_layout(text, renderer)
    bbox, lines, box = found
    return bbox.frozen(), list(lines), box


@contextmanager
def measured_once(fig):
    """Within, ``fig``'s (2-D) axes compute their ticks and all texts their layout once per state
    (see the module's docstring); on leaving, matplotlib is as it was."""
    global _active, _unmemoised_layout
    from matplotlib.text import Text

    with _lock:
        if _active == 0 and hasattr(Text, "_get_layout"):  # (else a matplotlib without it: no memory)
            _unmemoised_layout = Text._get_layout
            Text._get_layout = _memoised_layout
        _active += 1
    # 2-D axes only: a 3-D axis places its ticks itself when drawn, after asking for them
    axes = [axis for ax in fig.axes if ax.name == "rectilinear" for axis in getattr(ax, "_axis_map", {}).values()
            if hasattr(axis, "_update_ticks")]  # (matplotlib's own names; without them, no memory)
    for axis in axes:
        axis._update_ticks = _memoised_ticks(axis)
    try:
        yield fig
    finally:
        for axis in axes:
            del axis._update_ticks
        with _lock:
            _active -= 1
            if _active == 0 and _unmemoised_layout is not None:
                Text._get_layout = _unmemoised_layout
                _unmemoised_layout = None
                _layouts.clear()
