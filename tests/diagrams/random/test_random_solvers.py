"""Random legal diagrams (strategies.py) run by SciPy's solvers agree with RK4 at a fine step, within the
tolerance the solver was given and the error RK4 itself makes.

The reference is the master's RK4 at dt/8, logged at every dt; its own error is bounded by its distance to
RK4 at dt/4 (the error of a method of order p >= 1 at h/2 is at most its change from h to h/2, for p = 1
exactly that: a step over a source's jump, a kink, is first order). The solver, given ``rtol`` and
``atol = rtol / 100``, may be off by a multiple of them: its error control holds the error of each step
within them, and the global error of a run of a second or less grows to some tens of that (:data:`GROWTH`
is 1000: room for the dense output the log points are read from, still 1e3 or more below what a master's
mistake costs, a stale or missed input, of the order of a step's change, 1e-3 or more here).

Events: a relay's switching or a drawn hybrid block's event, located by each run on its own trajectory,
falls at times a tolerance apart; a log point between the two sees the value before in one run and after in
the other. Points within half a step of any event of either run are left out of the comparison (the states
agree again once both are past it). Drawn without the blocks for which the comparison is not fair: static
maps that jump with their input (a Sign, a Switch, a quantizer in a feedback chatter at the solver's steps)
and TransportDelay (its memory is the inputs at the solver's own steps); sources jump on the base grid only
(``grid_jumps``: RK4's error at a jump inside its step is not bounded by its change from dt/4 to dt/8).
"""

import numpy as np
from hypothesis import given, strategies as st

from tests.diagrams.random.profiles import drawn
from tests.diagrams.random.running import event_times, run, settle
from tests.diagrams.random.strategies import diagrams, runs, with_options

GROWTH = 1000.0  # the solver's global error, in units of its tolerance (module docstring)
OPTIONS = with_options(chattering=False, records=False, grid_jumps=True)
METHODS = st.sampled_from(["RK45", "DOP853", "LSODA", "Radau", "BDF", "RK23"])
TOLERANCES = st.sampled_from([1e-8, 1e-6, 1e-10])


def check_solvers(spec, timing, method, rtol):
    dt, t_end = timing.dt, timing.t_end
    fine = [run(spec, t_end, dt / f, solver="rk4", log_interval=dt, backend="python") for f in (4, 8)]
    scipy = run(spec, t_end, dt, solver=method, rtol=rtol, atol=rtol / 100, backend="python")
    coarse, ref, got = settle(*fine, scipy)
    assert np.allclose(got.time, ref.time, rtol=0, atol=1e-12) and got.names == ref.names
    events = np.array(sorted(event_times(fine[0].diagram) + event_times(fine[1].diagram)
                             + event_times(scipy.diagram)))
    far = np.ones(len(ref.time), bool)
    if events.size:
        near = np.abs(ref.time[:, None] - events[None, :]).min(axis=1) <= dt / 2
        far &= ~near
    for name in ref.names:
        r, c, g = ref[name][far], coarse[name][far], got[name][far]
        scale = max(1.0, float(np.max(np.abs(ref[name]))) if ref[name].size else 1.0)
        bound = 2.0 * np.abs(r - c) + GROWTH * (rtol * scale + rtol / 100)
        err = np.abs(g - r)
        if np.any(err > bound):
            i = np.unravel_index(np.argmax(err - bound), err.shape)
            raise AssertionError(f"{method} (rtol {rtol:g}): {name} at t = {ref.time[far][i[0]]!r} is {g[i]!r}, "
                                 f"RK4 at dt/8 {r[i]!r} (at dt/4 {c[i]!r}): off by {err[i]:.3g} > {bound[i]:.3g}")


PROPERTY = ({"spec": diagrams(OPTIONS), "timing": runs(), "method": METHODS, "rtol": TOLERANCES}, check_solvers)


@drawn(100)
@given(spec=diagrams(OPTIONS), timing=runs(), method=METHODS, rtol=TOLERANCES)
def test_scipy_solvers_agree_with_rk4_at_a_fine_step_within_their_tolerance(spec, timing, method, rtol):
    check_solvers(spec, timing, method, rtol)
