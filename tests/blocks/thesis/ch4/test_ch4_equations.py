"""Chapter 4 written as equations: the sympy error (4.4)-(4.9) and the DSM model against the numeric
path (formation_error, DiscreteSlidingMode), exact Jacobians against central differences."""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from blocks.core import ParameterError
from blocks.thesis.ch4 import DSMFormation
from blocks.thesis.ch4.dsm import DiscreteSlidingMode
from blocks.thesis.ch4.dsm_model import dsm_formation_model
from blocks.thesis.ch4.error_equations import formation_error_equations
from blocks.thesis.ch4.error_model import feedforward, formation_error
from blocks.thesis.ch4.parameters import DEFAULT_TS, THESIS_GAINS as G

L_D, PSI_D = 1.0, 4 * math.pi / 3

q_l, U_l, dU_l, q_f = (sp.symbols(n, real=True) for n in ("xl yl thl", "vl wl", "dvl dwl", "xf yf thf"))
L, psi = sp.symbols("L psi", real=True)
_ARGS = (list(q_l), list(U_l), list(dU_l), list(q_f), L, psi)
_ERR = {rev: sp.lambdify(_ARGS, [list(err.e), err.v_d, err.w_d, list(err.u_d)], modules="math")
        for rev in (False, True)
        for err in [formation_error_equations(q_l, U_l, dU_l, q_f, L, psi, rev)]}

poses = st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3)


@settings(max_examples=200, deadline=None)
@given(poses, st.floats(0.05, 1.0), st.floats(-1.0, 1.0), st.lists(st.floats(-0.5, 0.5), min_size=2, max_size=2),
       poses, st.floats(0.1, 2.0), st.floats(-4.0, 4.0), st.booleans())
def test_error_equations_are_the_numeric_formation_error(ql, v, w, dU, qf, L_d, psi_d, reverse):
    fe = formation_error(ql, (v, w), qf, L_d, psi_d, dU, reverse)
    e, v_d, w_d, u_d = _ERR[reverse](ql, (v, w), dU, qf, L_d, psi_d)
    np.testing.assert_allclose(e[:2], fe.e[:2], rtol=1e-12, atol=1e-12)
    dth = (e[2] - fe.e[2] + math.pi) % (2 * math.pi) - math.pi  # equal up to the branch cut +-pi
    assert abs(dth) < 1e-12 and -math.pi <= e[2] <= math.pi
    assert v_d == pytest.approx(fe.v_d, rel=1e-12, abs=1e-12)
    assert w_d == pytest.approx(fe.w_d, rel=1e-10, abs=1e-10)
    np.testing.assert_allclose(u_d, feedforward(fe.e, fe.v_d, fe.w_d), rtol=1e-12, atol=1e-12)


def _sample(rng):
    q_l = rng.uniform(-1, 1, 3)
    return (q_l, np.array([rng.uniform(0.1, 0.5), rng.uniform(-0.5, 0.5)]), rng.uniform(-0.1, 0.1, 2),
            q_l + rng.uniform(-0.8, 0.8, 3))


@pytest.mark.parametrize("seed", range(3))
def test_dsm_jacobians_are_central_differences(seed):
    blk = DSMFormation(L_D, PSI_D, DEFAULT_TS)  # the model test_ch4_blocks builds too (cached)
    rng = np.random.default_rng(seed)
    num = blk.num
    for _ in range(5):
        u = np.concatenate(_sample(rng))
        x = list(rng.uniform(-0.5, 0.5, 2))
        J = np.asarray(num.dgdu(x, list(u)))
        h = 1e-6
        fd = np.column_stack([(np.asarray(num.outputs(x, list(u + h * d))) - np.asarray(num.outputs(x, list(u - h * d))))
                              / (2 * h) for d in np.eye(len(u))])
        np.testing.assert_allclose(J, fd, rtol=1e-6, atol=1e-6)
        assert np.allclose(num.dgdx(x, list(u)), 0.0)  # relinearised: the held point is not used
        fd_update = np.column_stack([(np.asarray(num.update(x, list(u + h * d))) - np.asarray(num.update(x, list(u - h * d))))
                                     / (2 * h) for d in np.eye(len(u))])
        np.testing.assert_allclose(num.dfdu(x, list(u)), fd_update, rtol=1e-6, atol=1e-6)  # (v*, w*) = (v_d, w_d)


def test_limited_dsm_is_the_clipped_unlimited_one():
    lim = np.array(G["u_max"])
    free, clipped = DSMFormation(L_D, PSI_D, use_dU=False), DSMFormation(L_D, PSI_D, use_dU=False, u_max=lim)
    rng = np.random.default_rng(5)
    hits = 0
    for _ in range(40):
        q_l, U, _, q_f = _sample(rng)
        u = (q_l, U, q_f)
        a = free.compute_outputs(0.0, free.initial_state(), u)[0]
        b = clipped.compute_outputs(0.0, clipped.initial_state(), u)[0]
        np.testing.assert_array_equal(b, np.clip(a, -lim, lim))
        hits += np.any(np.abs(a) > lim)
    assert hits > 5


def test_zoh_dsm_equations_are_the_numeric_law():
    model = dsm_formation_model(True, False, False, "zoh", True, DEFAULT_TS)
    syms = (list(model.input_symbols), list(model.state_symbols), list(model.parameter_symbols))
    g = sp.lambdify(syms, list(model.output_expressions[:2]), modules="math", cse=True)
    p = [model.defaults[n] for n in model.parameter_names]
    p[model.parameter_names.index("psi_d")] = PSI_D
    law = DiscreteSlidingMode(DEFAULT_TS, G["C"], G["q_s"], G["eps"], v_ref=1.0, w_ref=0.0,
                              discretisation="zoh", relinearise=True)
    rng = np.random.default_rng(7)
    for _ in range(30):
        q_l, U, dU, q_f = _sample(rng)
        fe = formation_error(q_l, U, q_f, L_D, PSI_D, dU)
        got = g(list(np.concatenate([q_l, U, dU, q_f])), [0.0, 0.0], p)
        np.testing.assert_allclose(got, law.command(fe.e, fe.v_d, fe.w_d), rtol=1e-11, atol=1e-11)


def test_dsm_gain_errors_name_the_block():
    with pytest.raises(ParameterError, match=r"DSMFormation: C B is singular for C=\[\[1.0, 0.0, 0.0\], \[2.0, 0.0, 0.0\]\]"):
        DSMFormation(L_D, PSI_D, C=((1, 0, 0), (2, 0, 0)))
    with pytest.raises(ParameterError, match=r"DSMFormation: q_s must be symmetric"):
        DSMFormation(L_D, PSI_D, q_s=((1, 2), (0, 1)))


@settings(max_examples=100, deadline=None)
@given(st.floats(-100.0, 100.0), st.floats(0.0, 1.0), st.floats(-5.0, 5.0))
def test_disturbance_equations_are_4_28(t, amplitude, frequency):
    """The fast Python path against the equations (the model's lambdified outputs)."""
    from blocks.thesis.ch4.disturbance import KinematicDisturbance, disturbance_model
    y = KinematicDisturbance(amplitude, frequency).compute_outputs(t, None, ())[0]
    ref = disturbance_model().numeric({"a": amplitude, "f": frequency}).outputs([], [], t)
    np.testing.assert_allclose(y, ref, rtol=1e-15, atol=1e-300)


def test_disturbance_parameter_errors_name_the_block():
    from blocks.thesis.ch4.disturbance import KinematicDisturbance
    with pytest.raises(ParameterError, match=r"KinematicDisturbance: parameter frequency = nan must be finite"):
        KinematicDisturbance(0.01, math.nan)
