"""Random legal diagrams (strategies.py) on the C backend give the Python backend's bits: every signal at
every logged point, with RK4 and Euler, on the grid, with a shortened last step and with a log interval.

Where the diagram has blocks with equations the C backend fuses them (a mixed diagram calls its fused
runs around the Python blocks; a wholly fused one steps in C), and nothing may change a bit: the same
operations in the same order, IEEE doubles without contraction. A run that stops at a non-finite value
stops at the same point with the same message on both."""

import warnings

from hypothesis import given

from diagrams import AlgebraicLoopWarning, compile_diagram
from tests.diagrams.random.known_defects import dodge
from tests.diagrams.random.profiles import drawn
from tests.diagrams.random.running import assert_same_bits, run, settle
from tests.diagrams.random.strategies import diagrams, runs


def check_backends(spec, timing):
    dodge("backends", spec.build(), timing.dt)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AlgebraicLoopWarning)  # the drawn loops are meant
        compiled = compile_diagram(spec.build(), timing.dt, backend="c")
    looped = {b if isinstance(b, str) else b[1] for comp, loop in compiled.components if loop for b in comp}
    equations = {b for b, blk in compiled.blocks.items() if blk.as_symbolic() is not None and not blk.hybrid}
    if equations - looped - set(compiled.timing):  # a continuous or static block to fuse: C runs
        assert compiled.backend == "c"
    if equations == set(compiled.blocks) and not looped:  # every block has equations: the whole loop in C
        assert compiled.native is not None and compiled.native.whole
    outcomes = []
    for solver in ("rk4", "euler"):
        for t_end, log in ((timing.t_end, None), (timing.t_short, None), (timing.t_end, timing.log_interval)):
            py = run(spec, t_end, timing.dt, solver=solver, log_interval=log, backend="python")
            c = run(spec, t_end, timing.dt, solver=solver, log_interval=log, backend="c")
            what = f"{solver}, t_end = {t_end!r}, log_interval = {log!r}"
            assert py.stop == c.stop, what
            assert_same_bits(py.result, c.result, what)
            outcomes += [py, c]
    settle(*outcomes)


PROPERTY = ({"spec": diagrams(), "timing": runs()}, check_backends)


@drawn(80)
@given(spec=diagrams(), timing=runs())
def test_the_c_backend_gives_the_bits_of_the_python_backend(spec, timing):
    check_backends(spec, timing)
