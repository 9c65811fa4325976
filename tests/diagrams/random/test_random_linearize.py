"""Random legal continuous diagrams (strategies.py, some inputs exposed, every output exposed): ``linearize``
gives the central differences of the right-hand side the blocks themselves give (point.py: an evaluation of
the blocks that shares no code with ``diagrams.analysis``).

Each column of A, B, C, D is differenced over steps h = 1e-5 max(1, |v|) and h/2; their difference
bounds the truncation error of the first (h^2 f'''/6, quartered at h/2) and the rounding (eps |f| / h,
about 1e-11 here). ``linearize`` takes exact Jacobians where a block has equations and differences of its
own (step 6e-6) elsewhere: entries may differ by 10 times the estimated error of ours plus 1e-7 (1 + the
largest entry), room for the error of its differences (the same order as ours). Drawn without the blocks
that have no derivative everywhere (kinks, jumps, tables), without sampled blocks and loops, which
``linearize`` refuses, and without TransportDelay (not rational).
"""

import numpy as np
from hypothesis import given, strategies as st

from diagrams import linearize
from tests.diagrams.random.known_defects import dodge
from tests.diagrams.random.point import Point
from tests.diagrams.random.profiles import drawn
from tests.diagrams.random.strategies import diagrams, with_options

OPTIONS = with_options(discrete=False, loops=False, smooth=True, records=False, expose_inputs=True,
                       expose_outputs=True)
TIMES = st.floats(0.0, 1.0).map(lambda v: round(v, 3))


def _differences(point, t, x, u, h_scale):
    """(A, B, C, D) by central differences of ``point`` at (t, x, u), steps ``h_scale`` max(1, |v|)."""
    sizes = [len(v) for v in u]
    flat_u = np.concatenate(u) if u else np.zeros(0)

    def split(v):
        return [v[a:b] for a, b in zip(np.cumsum([0] + sizes[:-1]), np.cumsum(sizes))]

    f0, y0 = point.evaluate(t, x, u)
    cols = {"x": ([], []), "u": ([], [])}
    for which, base in (("x", x), ("u", flat_u)):
        for j in range(base.size):
            h = h_scale * max(1.0, abs(base[j]))
            plus, minus = base.copy(), base.copy()
            plus[j] += h
            minus[j] -= h
            fp, yp = point.evaluate(t, plus, u) if which == "x" else point.evaluate(t, x, split(plus))
            fm, ym = point.evaluate(t, minus, u) if which == "x" else point.evaluate(t, x, split(minus))
            cols[which][0].append((fp - fm) / (2 * h))
            cols[which][1].append((yp - ym) / (2 * h))

    def matrix(columns, rows):
        return np.column_stack(columns) if columns else np.zeros((rows, 0))

    return (matrix(cols["x"][0], f0.size), matrix(cols["u"][0], f0.size), matrix(cols["x"][1], y0.size),
            matrix(cols["u"][1], y0.size))


def check_linearize(spec, t, seed):
    dodge("linearize", spec.build())
    point = Point(spec.build())
    rng = np.random.default_rng(seed)
    u = [np.round(rng.uniform(-1, 1, n), 3) for n in point.in_sizes]
    d = spec.build()
    sys = linearize(d, t=t, u={name: list(v) for name, v in zip(d.exposed_inputs, u)})
    assert list(sys.state_labels) == point.state_names
    x = point.initial_state()
    coarse, fine = _differences(point, t, x, u, 1e-5), _differences(point, t, x, u, 0.5e-5)
    for name, got, a, b in zip("ABCD", (sys.A, sys.B, sys.C, sys.D), coarse, fine):
        got = np.asarray(got, dtype=float).reshape(b.shape)
        bound = 10.0 * np.abs(a - b) + 1e-7 * (1.0 + np.max(np.abs(b), initial=0.0))
        err = np.abs(got - b)
        if np.any(err > bound):
            i, j = np.unravel_index(np.argmax(err - bound), err.shape)
            raise AssertionError(f"{name}[{i}, {j}] = {got[i, j]!r}, central differences {b[i, j]!r} (at h: "
                                 f"{a[i, j]!r}); off by {err[i, j]:.3g} > {bound[i, j]:.3g} ({sys.jacobians})")


PROPERTY = ({"spec": diagrams(OPTIONS), "t": TIMES, "seed": st.integers(0, 2**32 - 1)}, check_linearize)


@drawn(100)
@given(spec=diagrams(OPTIONS), t=TIMES, seed=st.integers(0, 2**32 - 1))
def test_linearize_gives_the_central_differences_of_the_blocks(spec, t, seed):
    check_linearize(spec, t, seed)
