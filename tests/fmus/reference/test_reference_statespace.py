"""StateSpace (FMI 3.0): der(x) = A x + B u, y = C x + D u (its readme), with arrays sized by the structural
parameters m (inputs), n (states) and r (outputs), which only Configuration Mode may set: they size the ports.

References others wrote: ``StateSpace_out.csv`` for its defaults (test_reference_cases); for other matrices the
matrix exponential (scipy.linalg.expm) in model exchange, and in co-simulation the FMU's own algorithm as its
sources state it, forward Euler steps of FIXED_SOLVER_STEP = 1e-3 s (``StateSpace/config.h``,
``src/cosimulation.c``: ``doFixedStep``), in numpy here.

Sizes other than the defaults do not run in this version of the sources: ``StateSpace/model.c``'s ``setUInt64``
reads its value (``values[(*index)++]``) before ``ASSERT_NVALUES(1)``, so every ``fmi3SetUInt64`` of m, n or r
fails ("Expected nValues >= 2 but was 1"), whoever calls it (FMPy's simulate_fmu cannot set them at all: it
sets start values outside Configuration Mode). That run is an expected failure, strict, so that it is seen when
the sources are fixed; its refusal is one line quoting the FMU. Likewise ``x0``, "the initial value of x"
(the readme), is not: ``setStartValues`` sets ``x = x0`` and then ``x = 0``, at instantiation, before any
``x0`` is set; the other matrices are tested from x0 = 0, and x0 itself as a strict expected failure.
"""

import re

import numpy as np
import pytest
from scipy.linalg import expm

from blocks import FromArray
from blocks.errors import ParameterError
from diagrams import Diagram, SimulationError, simulate
from fmus import FmuBlock

A = np.array([[-0.5, 1.0, 0.0], [0.0, -0.3, 0.2], [0.1, 0.0, -1.0]])
B = np.array([[1.0, 0.0, 0.5], [0.0, 1.0, 0.0], [0.5, 0.5, -1.0]])
C = np.array([[1.0, 2.0, -1.0], [0.5, -1.0, 2.0], [0.0, 0.0, 1.0]])
D = np.array([[0.25, -0.75, 0.0], [1.0, 0.5, 0.0], [0.0, 0.0, 0.0]])
X0 = np.zeros(3)  # what the FMU starts from whatever x0 is (see the module docstring)
U = np.array([1.0, -2.0, 0.5])


def _parameters(m=3, n=3, r=3):
    params = {"A": A[:n, :n], "B": B[:n, :m], "C": C[:r, :n], "D": D[:r, :m], "x0": X0[:n]}
    sizes = {k: v for k, v in {"m": m, "n": n, "r": r}.items() if v != 3}
    return {**sizes, **{k: v.ravel().tolist() for k, v in params.items() if v.size}}


def _run(blk, **kw):
    d = Diagram()
    d.add("ss", blk)
    if blk.inputs:
        m = blk.inputs[0].size
        d.add("u", FromArray([0.0], [U[:m].tolist()], interpolation="hold"))
        d.connect("u.y", "ss.u")
    return simulate(d, 10.0, 1.0, **kw)


def test_the_structural_parameters_size_the_ports(reference_fmus):
    path = reference_fmus.path("StateSpace", "3.0")
    default = FmuBlock(path, interface="me", observe=["x"])
    assert [(p.name, p.size) for p in default.inputs + default.outputs] == [("u", 3), ("y", 3), ("x", 3)]
    blk = FmuBlock(path, interface="me", parameters=_parameters(2, 1, 1), observe=["x", "der(x)"])
    assert [(p.name, p.size) for p in blk.inputs] == [("u", 2)] and blk.n_states == 1
    assert [(p.name, p.size) for p in blk.outputs] == [("y", 1), ("x", 1), ("der(x)", 1)]
    collapsed = FmuBlock(path, interface="cs", parameters=_parameters(0, 2, 2))  # an array of size 0 is no port
    assert collapsed.inputs == () and [(p.name, p.size) for p in collapsed.outputs] == [("y", 2)]
    with pytest.raises(ParameterError, match=r"structural parameter 'n' shapes the ports; give it in "
                                             r"FmuBlock\(\.\.\., parameters=\{\.\.\.\}\)"):
        blk.set_parameter("n", 3)
    with pytest.raises(ParameterError, match=r"^FMU 'StateSpace.fmu': A holds 4 values \(its dimensions\), got 9$"):
        FmuBlock(path, parameters={"n": 2, "A": A.ravel().tolist()})


def test_model_exchange_with_other_matrices_equals_the_matrix_exponential(reference_fmus):
    blk = FmuBlock(reference_fmus.path("StateSpace", "3.0"), interface="me", parameters=_parameters(), observe=["x"])
    res = _run(blk, solver="DOP853", rtol=1e-11, atol=1e-13)
    aug = np.zeros((6, 6))
    aug[:3, :3], aug[:3, 3:] = A, B
    x = np.array([(expm(aug * t) @ np.r_[X0, U])[:3] for t in res.time])
    np.testing.assert_allclose(res["ss.x"], x, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(res["ss.y"], x @ C.T + D @ U, rtol=1e-8, atol=1e-10)


def test_co_simulation_with_other_matrices_equals_its_forward_euler_steps(reference_fmus):
    blk = FmuBlock(reference_fmus.path("StateSpace", "3.0"), interface="cs", parameters=_parameters(), observe=["x"])
    res = _run(blk)
    x, expected = X0.copy(), []
    for _ in res.time:
        expected.append(x.copy())
        for _ in range(1000):
            x = x + 1e-3 * (A @ x + B @ U)
    expected = np.array(expected)
    np.testing.assert_allclose(res["ss.x"], expected, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(res["ss.y"], expected @ C.T + D @ U, rtol=1e-11, atol=1e-12)


def test_the_fmus_refusal_of_its_structural_parameters_is_one_line_quoting_it(reference_fmus):
    blk = FmuBlock(reference_fmus.path("StateSpace", "3.0"), interface="cs", parameters=_parameters(2, 2, 2))
    with pytest.raises(SimulationError) as err:
        _run(blk)
    text = str(err.value)
    assert "\n" not in text and "FMU 'ss': fmi3SetUInt64 returned Error at t = 0 s" in text
    assert re.search(r"FMU log: \[Error\] logStatusError: Expected nValues >= \d but was \d\.", text), text
    assert blk.fmu is None and not blk.unpacked.closed  # freed; the unpacked FMU kept


@pytest.mark.xfail(strict=True, raises=SimulationError,
                   reason="StateSpace/model.c: setUInt64 reads its value before ASSERT_NVALUES(1) (see the module)")
@pytest.mark.parametrize("interface", ["me", "cs"])
def test_other_sizes_run_as_their_equations_say(reference_fmus, interface):
    m, n, r = 2, 2, 2
    blk = FmuBlock(reference_fmus.path("StateSpace", "3.0"), interface=interface, parameters=_parameters(m, n, r),
                   observe=["x"])
    res = _run(blk, solver="DOP853", rtol=1e-11, atol=1e-13)
    aug = np.zeros((n + m, n + m))
    aug[:n, :n], aug[:n, n:] = A[:n, :n], B[:n, :m]
    x = np.array([(expm(aug * t) @ np.r_[X0[:n], U[:m]])[:n] for t in res.time])
    np.testing.assert_allclose(res["ss.x"], x, rtol=1e-2 if interface == "cs" else 1e-8)


@pytest.mark.xfail(strict=True, reason="StateSpace/model.c: setStartValues sets x = 0 after x = x0 (see the module)")
def test_x0_is_the_initial_state(reference_fmus):
    x0 = [1.0, -1.0, 0.5]
    blk = FmuBlock(reference_fmus.path("StateSpace", "3.0"), interface="me", parameters={"x0": x0}, observe=["x"])
    res = _run(blk, solver="DOP853", rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(res["ss.x"][0], x0)
