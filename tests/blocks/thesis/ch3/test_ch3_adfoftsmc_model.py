"""Chapter 3's ADFOFTSMC written as equations (controller_model): its own functions against the
block's numpy fast path on the model's states, at random states and inputs; the block against
the hand-written numpy path (hidden SOE history; kept for N > SYMBOLIC_MAX_ROBOTS) along random
sample sequences; short closed loops both ways, on the Python backend and fused in C."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks.core import BlockError
from blocks.symbolic import SymbolicBlock
from blocks.thesis.ch3 import FormationController, controller as controller_module
from blocks.thesis.ch3.topology import CommunicationGraph, LEADER
from diagrams import compile_diagram, simulate
from diagrams.scenarios.registry import get
from diagrams.engine.native import find_compiler
from diagrams.scenarios.thesis.ch3 import formation_diagram, hexagon_diagram

try:
    find_compiler()
    HAVE_CC = True
except Exception:  # noqa: BLE001
    HAVE_CC = False

H = 1e-2  # a coarse sample time and a short horizon: an SOE of 11-12 exponentials
SHORT_SOE = {"t_max": 0.2, "tol": 1e-3}
N = 3


def graph():
    """Three followers, the leader pinned to 1 and 3, a cycle 1 -> 2 -> 3 -> 2 (weights != 1)."""
    return CommunicationGraph.from_edges(N, [(LEADER, 0), (LEADER, 2), (0, 1), (1, 2), (2, 1)],
                                         weights=[1.0, 0.5, 2.0, 1.0, 0.7])


def on_numpy_path(build, *args, **kw):
    """``build(*args, **kw)`` with the controller on its numpy path (as for N > SYMBOLIC_MAX_ROBOTS)."""
    with pytest.MonkeyPatch.context() as m:
        m.setattr(controller_module, "wants_equations", lambda n: False)
        return build(*args, **kw)


def both(**kw):
    args = (graph(), np.array([[-0.2, 0.1], [-0.4, 0.0], [-0.2, -0.1]]), "ADFOFTSMC", H)
    kw = dict(fractional_options=SHORT_SOE, **kw)
    sym, fast = FormationController(*args, **kw), on_numpy_path(FormationController, *args, **kw)
    assert sym.model is not None and fast.model is None
    return sym, fast


VARIANTS = [dict(), dict(switching="thesis"), dict(coupling="inverse"), dict(coupling="thesis", factor=2.0),
            dict(boundary_layer=0.3, bound0=0.2)]


@pytest.mark.parametrize("gains", VARIANTS, ids=lambda g: ",".join(f"{k}={v}" for k, v in g.items()) or "default")
@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_block_is_the_hidden_history_numpy_path_along_random_samples(gains, seed):
    rng = np.random.default_rng(seed)
    gains = dict(gains, alpha1=rng.uniform(0.2, 2.0), alpha2=rng.uniform(0.2, 2.0), gamma=rng.uniform(1.0, 20.0),
                 alpha=rng.uniform(0.3, 0.9))
    sym, fast = both(**gains)
    n_exp = len(sym._dop._w)
    assert n_exp <= 12 and sym.n_dstates == 2 * N * (n_exp + 2) + 1
    xs, xf = sym.initial_state(), fast.initial_state()
    np.testing.assert_array_equal(xs[:2 * N], xf)
    sym.start(0.0)
    fast.start(0.0)
    for k in range(12):  # random bus values at every sample (not a trajectory: any state is reached)
        u = (rng.normal(size=2 * N), rng.normal(size=2 * N), rng.normal(size=2), rng.normal(size=2),
             rng.normal(size=2))
        ys, yf = sym.compute_outputs(k * H, xs, u), fast.compute_outputs(k * H, xf, u)
        for name, a, b in zip(("u", "e", "S", "bound"), ys, yf):
            b = np.asarray(b)
            np.testing.assert_allclose(np.asarray(a, float), b, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(b).max()),
                                       err_msg=f"{name} at sample {k}")
        xs, xf = np.asarray(sym.update(k * H, xs, u), float), np.asarray(fast.update(k * H, xf, u), float)
        np.testing.assert_allclose(xs[:2 * N], xf, rtol=1e-12, atol=1e-12, err_msg=f"Delta_hat after sample {k}")
        e = np.asarray(ys[1], float)
        np.testing.assert_array_equal(xs[2 * N:4 * N], e)  # the previous sample of e
    assert xs[-1] == 1.0


@pytest.mark.parametrize("gains", VARIANTS, ids=lambda g: ",".join(f"{k}={v}" for k, v in g.items()) or "default")
@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_fast_path_is_the_model_at_random_states(gains, seed):
    rng = np.random.default_rng(seed)
    sym = both(**gains)[0]
    n = sym.n_dstates
    x = rng.normal(size=n) * np.r_[np.ones(4 * N), 0.1 * np.ones(n - 4 * N - 1), 0.0]
    x[-1] = rng.integers(0, 2)  # the flag s: 0 (first sample) or 1
    u = (rng.normal(size=2 * N), rng.normal(size=2 * N), rng.normal(size=2), rng.normal(size=2), rng.normal(size=2))
    fast, model = sym.compute_outputs(0.0, x, u), SymbolicBlock.compute_outputs(sym, 0.0, x, u)
    for name, a, b in zip(("u", "e", "S", "bound"), fast, model):
        b = np.asarray(b, float)
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-13 * max(1.0, np.abs(b).max()), err_msg=name)
    b = np.asarray(sym._f(0.0, x, sym._flat(u), sym.params_values), float)
    np.testing.assert_allclose(sym.update(0.0, x, u), b, rtol=1e-12, atol=1e-13 * max(1.0, np.abs(b).max()))


@pytest.mark.parametrize("robot", ["double_integrator", "dynamic"])
def test_short_closed_loop_is_the_numpy_path(robot):
    kw = dict(robot=robot, controller="ADFOFTSMC", offsets=np.array([[-0.2, 0.1], [-0.4, 0.0], [-0.2, -0.1]]),
              z0=np.array([[0.1, 0.3], [-0.3, 0.2], [0.0, -0.3]]), sample_time=H, uncertainty=0.01, seed=3,
              fractional_options=SHORT_SOE, boundary_layer=0.05)
    sym = simulate(formation_diagram(graph(), **kw), 1.0, H, backend="python")
    fast_diagram = on_numpy_path(formation_diagram, graph(), **kw)
    assert fast_diagram.blocks["ctrl"].model is None
    fast = simulate(fast_diagram, 1.0, H, backend="python")
    for sig in ("robots.z", "robots.v", "ctrl.u", "ctrl.S", "ctrl.bound"):
        scale = max(1.0, np.abs(fast[sig]).max())
        np.testing.assert_allclose(sym[sig], fast[sig], rtol=0, atol=1e-11 * scale, err_msg=sig)
    assert np.abs(fast["ctrl.bound"]).max() > 0 and np.abs(np.diff(fast["ctrl.S"], axis=0)).max() > 0


@pytest.mark.skipif(not HAVE_CC, reason="needs a C compiler")
def test_fused_closed_loop_is_the_numpy_path(tmp_path, monkeypatch):
    """The whole loop in C, the seeded uncertainty too (its PCG64 draws in C): the model's equations,
    against the numpy path."""
    monkeypatch.setenv("DIAGRAMS_CACHE", str(tmp_path))
    kw = dict(robot="dynamic", controller="ADFOFTSMC", offsets=np.array([[-0.2, 0.1], [-0.4, 0.0], [-0.2, -0.1]]),
              z0=np.array([[0.1, 0.3], [-0.3, 0.2], [0.0, -0.3]]), sample_time=H, uncertainty=0.01, seed=3,
              fractional_options=SHORT_SOE, boundary_layer=0.05)
    sym_diagram = formation_diagram(graph(), **kw)
    compiled = compile_diagram(sym_diagram, H, backend="c")
    assert compiled.native.whole and len(compiled.native.fused) == len(compiled.blocks)
    sym = simulate(compiled, 1.0, H)
    fast = simulate(on_numpy_path(formation_diagram, graph(), **kw), 1.0, H, backend="python")
    for sig in ("robots.z", "robots.v", "ctrl.u", "ctrl.S", "ctrl.bound"):
        scale = max(1.0, np.abs(fast[sig]).max())
        np.testing.assert_allclose(sym[sig], fast[sig], rtol=0, atol=1e-11 * scale, err_msg=sig)


def test_hexagon_scenario_is_the_numpy_path():
    """thesis.ch3.hexagon's ADFOFTSMC (pure sign(S), 52 exponentials), 0.05 s both ways."""
    p = get("thesis.ch3.hexagon").params()
    sym_diagram = hexagon_diagram(p, "ADFOFTSMC")
    fast_diagram = on_numpy_path(hexagon_diagram, p, "ADFOFTSMC")
    assert sym_diagram.blocks["ctrl"].n_dstates == 2 * 5 * (52 + 2) + 1 and fast_diagram.blocks["ctrl"].model is None
    sym = simulate(sym_diagram, 0.05, p["dt"], backend="python")
    fast = simulate(fast_diagram, 0.05, p["dt"], backend="python")
    for sig in ("robots.z", "robots.v", "ctrl.e", "ctrl.bound", "tf.tau"):
        scale = max(1.0, np.abs(fast[sig]).max())
        np.testing.assert_allclose(sym[sig], fast[sig], rtol=0, atol=1e-9 * scale, err_msg=sig)


def test_bad_fractional_options_are_refused_by_name():
    with pytest.raises(BlockError, match=r"FormationController \(ADFOFTSMC\): D\^alpha \('soe'.*tol"):
        FormationController(graph(), np.zeros((N, 2)), "ADFOFTSMC", fractional_options={"tol": -1.0})
    with pytest.raises(BlockError, match=r"FormationController \(ADFOFTSMC\).*unexpected keyword.*order"):
        FormationController(graph(), np.zeros((N, 2)), "ADFOFTSMC", fractional_options={"order": 3})
