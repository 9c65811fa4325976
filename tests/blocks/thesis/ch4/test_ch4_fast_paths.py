"""The per-sample paths of chapter 4 (error model, DPSM's matrices and QP, reaching law) against the
array versions they replaced (``ch4_array_versions``): equal bit for bit at random inputs, and the
same errors for bad ones."""

import math

import numpy as np
import pytest

from blocks.thesis.ch4.dpsm import DiscretePredictiveSlidingMode, _clip
from blocks.thesis.ch4.dsm import reference_sliding_trajectory
from blocks.thesis.ch4.error_model import desired_motion, formation_error
from blocks.thesis.ch4.parameters import THESIS_GAINS as G, check_vector, vector_floats

from tests.blocks.thesis.ch4 import ch4_array_versions as old

RNG = np.random.default_rng(20261221)


def _forms(a):
    """The shapes the callers pass: an array, a list, a tuple, a list with an int."""
    return [a, a.tolist(), tuple(a.tolist()), [int(round(a[0]))] + a.tolist()[1:]]


def test_vector_floats_is_check_vector_as_floats():
    for n in (2, 3):
        for _ in range(200):
            for value in _forms(RNG.normal(size=n) * 10):
                out = vector_floats(value, n, "q")
                assert out == check_vector(value, n, "q").tolist() and all(type(v) is float for v in out)
    for value in (np.arange(3), np.float32([1, 2, 3]), [np.float32(1), 2, 3], (True, 0.0, 1.0)):  # the numpy path
        assert vector_floats(value, 3, "q") == [float(v) for v in value]


@pytest.mark.parametrize("value, message", [
    ([1.0, 2.0], r"q_f must have shape \(3,\), got shape \(2,\)"),
    (np.zeros((3, 1)), r"q_f must have shape \(3,\), got shape \(3, 1\)"),
    ([1.0, math.nan, 0.0], "q_f must be finite, got"),
    (np.array([1.0, 0.0, math.inf]), "q_f must be finite, got"),
    ((1.0, -math.inf, 0), "q_f must be finite, got"),
])
def test_vector_floats_refuses_what_check_vector_refuses(value, message):
    for check in (vector_floats, check_vector, old.check_vector):
        with pytest.raises(ValueError, match=message):
            check(value, 3, "q_f")


def test_formation_error_and_desired_motion_equal_the_array_versions():
    for k in range(400):
        q_l, u_l, q_f, du_l = RNG.normal(size=3) * 3, RNG.normal(size=2), RNG.normal(size=3) * 3, RNG.normal(size=2)
        L_d, psi_d, reverse = RNG.uniform(0.1, 2.0), RNG.uniform(-7.0, 7.0), bool(k % 2)
        e, v_d, w_d, q_d = old.formation_error(q_l, u_l, q_f, L_d, psi_d, du_l, reverse)
        for ql, ul, qf, du in zip(*(_forms(a) for a in (q_l, u_l, q_f, du_l))):
            if isinstance(ql, list) and isinstance(ql[0], int):  # the int form of q_l changes the pose
                continue
            fe = formation_error(ql, ul, qf, L_d, psi_d, du, reverse)
            assert np.array_equal(fe.e, e) and np.array_equal(fe.q_d, q_d)
            assert (fe.v_d, fe.w_d) == (v_d, w_d) and type(fe.v_d) is float and type(fe.w_d) is float
        for new, ref in zip(desired_motion(q_l, u_l, L_d, psi_d, du_l), old.desired_motion(q_l, u_l, L_d, psi_d, du_l)):
            assert new.shape == (2,) and np.array_equal(new, ref)


def test_formation_error_names_its_bad_inputs():
    with pytest.raises(ValueError, match=r"u_l must have shape \(2,\)"):
        formation_error([0, 0, 0], [1.0], [1, 1, 0], 1.0, 0.0)
    with pytest.raises(ValueError, match="du_l must be finite"):
        formation_error([0, 0, 0], [1.0, 0.0], [1, 1, 0], 1.0, 0.0, [math.nan, 0.0])
    with pytest.raises(ValueError, match="L_d must be a finite number"):
        formation_error([0, 0, 0], [1.0, 0.0], [1, 1, 0], math.inf, 0.0)


@pytest.mark.parametrize("diagonal", [True, False])
def test_reference_trajectory_equals_the_reaching_law_iterated(diagonal):
    """Diagonal gains (the thesis') take the Python-float path, others numpy's."""
    for k in range(300):
        if diagonal:
            q_s, eps = np.diag(RNG.uniform(0, 10, size=2)), np.diag(RNG.uniform(0, 1e-2, size=2))
        else:
            q_s = (lambda m: m @ m.T)(RNG.normal(size=(2, 2))) * RNG.uniform(0, 5)
            eps = np.diag(RNG.uniform(0, 1e-2, size=2)) if k % 2 else (lambda m: m @ m.T)(RNG.normal(size=(2, 2)))
        s = RNG.normal(size=2) * RNG.choice([1e-5, 1e-3, 1.0])
        s[RNG.random(2) < 0.1] = 0.0  # sign(0) = 0
        Ts, Np = RNG.uniform(0.01, 0.1), int(RNG.integers(1, 6))
        assert np.array_equal(reference_sliding_trajectory(s, q_s, eps, Ts, Np),
                              old.reference_sliding_trajectory(s, q_s, eps, Ts, Np))


def _controller(Np, Nc, disc, equivalent, limited, rng):
    Q = G["Q"] if rng.random() < 0.5 else (lambda m: m @ m.T + np.eye(2 * Np))(rng.normal(size=(2 * Np, 2 * Np)))
    R = G["R"] if rng.random() < 0.5 else rng.uniform(1e-4, 1e-1)
    return DiscretePredictiveSlidingMode(0.05, G["C"], G["q_s"], G["eps"], Np, Nc, Q, R, v_ref=0.3, w_ref=0.2,
                                         u_max=G["u_max"] if limited else None, discretisation=disc,
                                         equivalent=equivalent, relinearise=True)


@pytest.mark.parametrize("disc", ["euler", "zoh"])
@pytest.mark.parametrize("Np, Nc", [(4, 3), (1, 1), (3, 1), (5, 2), (3, 3)])
def test_dpsm_matrices_equal_the_old_rebuild_at_every_relinearisation(disc, Np, Nc):
    """F, H, G, K_eq, M_e, M_s (and the closed-form gains P_e, P_s) at random operating points, with
    (CB)^-1 kept while B is unchanged (Euler) or recomputed (ZOH): the old loops' values exactly."""
    for equivalent, limited in (("hold", True), ("deadbeat", False)):
        c = _controller(Np, Nc, disc, equivalent, limited, RNG)
        for _ in range(6):
            e, v, w = RNG.normal(size=3) * 0.3, RNG.normal() * 0.5, RNG.normal() * 2.0
            c.command(e, v, w)  # relinearises at (v, w)
            CB_inv = np.linalg.inv(c.C @ c.B)
            assert np.array_equal(c._CB_inv, CB_inv)
            ref = old.dpsm_matrices(c.A, c.B, c.C, c.Q, c.R, CB_inv, Np, Nc, equivalent)
            P_e, P_s = c._closed_form_gains()
            got = dict(F=c.F, H=c.H, G=c.G, K_eq=c._K_eq, M_e=c._M_e, M_s=c._M_s, P_e=P_e, P_s=P_s)
            for key, value in ref.items():
                assert np.array_equal(got[key], value), key
            qp = c.qp(e, v, w)
            s_r = old.reference_sliding_trajectory(c.C @ e, c.q_s, c.eps, c.Ts, Np).ravel()
            assert np.array_equal(qp.f, ref["M_e"] @ e - ref["M_s"] @ s_r)


def test_clip_is_np_clip():
    for _ in range(300):
        x, lo = RNG.normal(size=6), RNG.normal(size=6) - 0.5
        hi = lo + RNG.uniform(0, 1, size=6)
        want = np.clip(x, lo, hi)
        assert _clip(x, lo, hi) is x and np.array_equal(x, want)


@pytest.mark.parametrize("reverse", [False, True])
def test_formation_errors_are_formation_error_at_every_sample_to_the_bit(reverse):
    from blocks.thesis.ch4.error_model import formation_errors

    n = 500
    q_l, q_f = RNG.normal(size=(n, 3)) * [2, 2, 4], RNG.normal(size=(n, 3)) * [2, 2, 4]
    u_l = RNG.normal(size=(n, 2)) + [0.3, 0.0]
    L_d, psi_d = 0.8, -2.1
    got = formation_errors(q_l, u_l, q_f, L_d, psi_d, reverse=reverse)
    want = np.array([formation_error(a, b, c, L_d, psi_d, reverse=reverse).e for a, b, c in zip(q_l, u_l, q_f)])
    assert got.shape == (n, 3) and np.array_equal(got, want)


def test_formation_errors_name_the_sample_at_rest():
    from blocks.thesis.ch4.error_model import formation_errors

    q = np.zeros((3, 3))
    u = np.array([[0.5, 0.0], [0.0, 0.0], [0.2, 0.1]])  # the leader stopped at sample 1
    with pytest.raises(ValueError, match=r"desired point is at rest at sample 1 \(q_l=\[0.0, 0.0, 0.0\], "
                                         r"u_l=\[0.0, 0.0\]\): theta_d and w_d"):
        formation_errors(q, u, q, 0.5, 0.0)
