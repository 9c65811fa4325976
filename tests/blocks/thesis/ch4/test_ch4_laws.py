"""Tests of blocks.thesis.ch4: error model (4.4)-(4.13), DSM (4.17), DPSM (4.25)."""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from blocks.robots.models import unicycle
from blocks.thesis.ch4.disturbance import input_disturbance
from blocks.thesis.ch4.dpsm import DiscretePredictiveSlidingMode, QPFailure
from blocks.thesis.ch4.dsm import DiscreteSlidingMode, reaching_law_step
from blocks.thesis.ch4.error_model import discrete_error_model, discretise, error_dynamics, feedforward, formation_error, linearise
from blocks.thesis.ch4.parameters import DEFAULT_TS, THESIS_GAINS

G = THESIS_GAINS
TS = DEFAULT_TS
# Scenario 4.4.2 at the speed of (4.29): leader on a unit circle about (-1, 0),
# w_l = 2 pi / 50; follower reference at L_d = 1, psi_d = 4 pi / 3.
W_L = 2 * math.pi / 50
L_D, PSI_D = 1.0, 4 * math.pi / 3


def circle_leader(t):
    a = W_L * t
    return np.array([-1 + math.cos(a), math.sin(a), math.pi / 2 + a]), (W_L, W_L)


def eight_leader(t):
    """Leader on the 8 of (4.26): pose, (v, w) and (dv, dw) by (4.8)."""
    c = 2 * math.pi / 50
    d1 = np.array([1.5 * c * math.cos(c * t), 0.5 * 2 * c * math.cos(2 * c * t)])
    d2 = np.array([-1.5 * c**2 * math.sin(c * t), -0.5 * 4 * c**2 * math.sin(2 * c * t)])
    d3 = np.array([-1.5 * c**3 * math.cos(c * t), -0.5 * 8 * c**3 * math.cos(2 * c * t)])
    sp2 = d1 @ d1
    v = math.sqrt(sp2)
    num = d1[0] * d2[1] - d1[1] * d2[0]
    w = num / sp2
    dv = (d1 @ d2) / v
    dw = (d1[0] * d3[1] - d1[1] * d3[0]) / sp2 - 2 * num * (d1 @ d2) / sp2**2
    q = np.array([1.5 * math.sin(c * t), 0.5 * math.sin(2 * c * t), math.atan2(d1[1], d1[0])])
    return q, (v, w), (dv, dw)


def circle_reference():
    q_l, u_l = circle_leader(0.0)
    fe = formation_error(q_l, u_l, [1.2, -1.1, math.pi / 4], L_D, PSI_D)
    return fe.v_d, fe.w_d


V_D, W_D = circle_reference()


def dpsm(**kw):
    args = dict(v_ref=V_D, w_ref=W_D)
    args.update(kw)
    return DiscretePredictiveSlidingMode(
        args.pop("Ts", TS), G["C"], G["q_s"], G["eps"], G["Np"], G["Nc"], G["Q"], G["R"], **args
    )


def dsm(**kw):
    args = dict(v_ref=V_D, w_ref=W_D)
    args.update(kw)
    return DiscreteSlidingMode(args.pop("Ts", TS), G["C"], G["q_s"], G["eps"], **args)


def rk4(f, x, h):
    k1 = f(x)
    k2 = f(x + 0.5 * h * k1)
    k3 = f(x + 0.5 * h * k2)
    k4 = f(x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


# ------------------------------------------------------------- error model


@pytest.mark.parametrize("reverse", [False, True])
@pytest.mark.parametrize("leader", ["circle", "eight"])
def test_error_dynamics_match_derivative_of_formation_error(leader, reverse):
    """(4.7) with cos/sin(theta_e) is the time derivative of (4.6) along
    (4.2)-(4.3); w_d of (4.8) uses the leader's accelerations."""
    u = np.array([0.3, -0.4])
    d = np.array([0.02, -0.01])

    def err(t, q_f):
        if leader == "circle":
            q_l, u_l = circle_leader(t)
            du_l = (0.0, 0.0)
        else:
            q_l, u_l, du_l = eight_leader(t)
        return formation_error(q_l, u_l, q_f, L_D, PSI_D, du_l, reverse=reverse)

    t0, h = 7.0, 1e-5
    q0 = np.array([0.4, -0.7, 0.3])
    robot = unicycle().numeric()  # the one unicycle model (4.2)-(4.3): dq/dt = J(q)(u + Delta)
    qp = rk4(lambda q: np.asarray(robot.derivatives(q, u + d)), q0, h)
    qm = rk4(lambda q: np.asarray(robot.derivatives(q, u + d)), q0, -h)
    de = (err(t0 + h, qp).e - err(t0 - h, qm).e) / (2 * h)
    fe = err(t0, q0)
    np.testing.assert_allclose(error_dynamics(fe.e, fe.v_d, fe.w_d, u, d), de, atol=1e-7)
    if reverse:
        assert fe.v_d < 0


def test_desired_pose_and_feedforward_on_circle():
    """(4.4): the desired point rides on the leader's circle at radius |p_d - c|."""
    q_l, u_l = circle_leader(0.0)
    fe = formation_error(q_l, u_l, [1.2, -1.1, math.pi / 4], L_D, PSI_D)
    np.testing.assert_allclose(fe.q_d[:2], [math.cos(11 * math.pi / 6), math.sin(11 * math.pi / 6)])
    radius = math.hypot(fe.q_d[0] + 1.0, fe.q_d[1])
    assert fe.v_d == pytest.approx(radius * W_L)
    assert fe.w_d == pytest.approx(W_L)
    np.testing.assert_allclose(feedforward(fe.e, fe.v_d, fe.w_d), [fe.v_d * math.cos(fe.e[2]), fe.w_d])


def test_formation_error_rejects_leader_at_rest():
    with pytest.raises(ValueError, match="at rest"):
        formation_error([0, 0, 0], [0, 0], [1, 1, 0], 0.0, 0.0)


def test_linearisation_is_jacobian_of_4_10():
    v, w = 0.3, -0.7
    A_c, B_c = linearise(v, w)

    def f(z):  # (4.10), z = (e, u_c)
        x, y, th, u1, u2 = z
        return np.array([w * y - u1 + u2 * y, v * math.sin(th) - w * x - u2 * x, -u2])

    h = 1e-6
    J = np.column_stack([(f(h * np.eye(5)[i]) - f(-h * np.eye(5)[i])) / (2 * h) for i in range(5)])
    np.testing.assert_allclose(J, np.hstack([A_c, B_c]), atol=1e-9)


def test_discretisation_euler_and_zoh():
    A_c, B_c = linearise(0.3, -0.7)
    A, B = discretise(A_c, B_c, 0.05, "euler")
    np.testing.assert_allclose(A, np.eye(3) + 0.05 * A_c, rtol=0, atol=1e-15)
    np.testing.assert_allclose(B, 0.05 * B_c, rtol=0, atol=1e-15)
    A, B = discretise(A_c, B_c, 0.05, "zoh")
    M = expm(0.05 * np.block([[A_c, B_c], [np.zeros((2, 5))]]))
    np.testing.assert_allclose(A, M[:3, :3], atol=1e-12)
    np.testing.assert_allclose(B, M[:3, 3:], atol=1e-12)


def test_input_disturbance_4_28():
    np.testing.assert_allclose(input_disturbance(1.0), [0.01 * math.sin(1.0), 0.01 * math.cos(1.0)])


# ------------------------------------------------------------------- DSM


@pytest.mark.parametrize("method", ["euler", "zoh"])
@pytest.mark.parametrize("relinearise", [False, True])
def test_dsm_sliding_variable_follows_reaching_law(method, relinearise):
    """On (4.13), S(k+1) - S(k) = -q_s Ts S(k) - eps Ts sign(S(k)) exactly."""
    c = dsm(discretisation=method, relinearise=relinearise)
    q_s, eps = np.array(G["q_s"]), np.array(G["eps"])
    e = np.array([0.19, 0.66, 0.52])
    for k in range(200):
        v, w = (V_D, W_D) if not relinearise else (V_D + 0.1 * math.sin(0.1 * k), 0.3 * math.cos(0.07 * k))
        u_c = c.control(e, v, w)
        A, B = discrete_error_model(*c.linearisation_point, TS, method)
        s = c.sliding(e)
        e = A @ e + B @ u_c
        np.testing.assert_allclose(c.sliding(e), reaching_law_step(s, q_s, eps, TS), rtol=1e-12, atol=1e-15)
        assert c.linearisation_point == ((v, w) if relinearise else (V_D, W_D))
    assert np.abs(c.sliding(e)).max() < 1e-3


def test_dsm_command_adds_feedforward():
    c = dsm()
    e = np.array([0.1, -0.2, 0.3])
    np.testing.assert_allclose(c.command(e, V_D, W_D), feedforward(e, V_D, W_D) + c.control(e, V_D, W_D))


# ------------------------------------------------------------------ DPSM


def simulated_cost(c, U, e, v, w):
    """(4.24) by simulating (4.13) with the last move held, independent of F, H."""
    A, B = discrete_error_model(v, w, c.Ts, c.discretisation)
    U = np.asarray(U).reshape(c.Nc, 2)
    q_s, eps = np.array(G["q_s"]), np.array(G["eps"])
    CB_inv = np.linalg.inv(c.C @ B)
    u_eq = -CB_inv @ c.C @ (A - np.eye(3)) @ e
    s_r = c.C @ e
    x = e.copy()
    J = 0.0
    for p in range(c.Np):
        x = A @ x + B @ U[min(p, c.Nc - 1)]
        s_r = reaching_law_step(s_r, q_s, eps, c.Ts)
        ds = c.C @ x - s_r
        J += ds @ np.array(G["Q"]) @ ds
    for i in range(c.Nc):
        du = U[i] - u_eq
        J += du @ np.array(G["R"]) @ du
    return J


def test_qp_is_the_cost_4_24():
    c = dpsm(u_max=G["u_max"])
    rng = np.random.default_rng(1)
    e = np.array([0.4, -0.3, 0.8])
    qp = c.qp(e, V_D, W_D)
    J0 = simulated_cost(c, np.zeros(6), e, V_D, W_D)
    for _ in range(5):
        U = rng.normal(size=6)
        J = simulated_cost(c, U, e, V_D, W_D)
        assert J - J0 == pytest.approx(U @ qp.G @ U + 2 * qp.f @ U, rel=1e-10, abs=1e-14)
        assert c.cost(U, e, V_D, W_D) == pytest.approx(J, rel=1e-12)


@pytest.mark.parametrize("method", ["euler", "zoh"])
@pytest.mark.parametrize("equivalent", ["hold", "deadbeat"])
def test_dpsm_qp_without_limits_equals_closed_form(method, equivalent):
    closed = dpsm(discretisation=method, equivalent=equivalent, solver="closed_form")
    viaqp = dpsm(discretisation=method, equivalent=equivalent, solver="qp")
    assert closed.solver == "closed_form" and viaqp.solver == "qp"
    rng = np.random.default_rng(2)
    for _ in range(50):
        e = rng.uniform([-1, -1, -math.pi], [1, 1, math.pi])
        U = closed.plan(e, V_D, W_D)
        np.testing.assert_allclose(viaqp.plan(e, V_D, W_D), U, rtol=0, atol=1e-8)
        qp = closed.qp(e, V_D, W_D)
        np.testing.assert_allclose(qp.G @ U.ravel() + qp.f, 0, atol=1e-12)


def test_relinearised_qp_tracks_closed_form():
    """With ``relinearise`` the daqp Hessian is updated in place, not rebuilt."""
    closed = dpsm(solver="closed_form", relinearise=True)
    viaqp = dpsm(solver="qp", relinearise=True)
    model = viaqp._daqp
    rng = np.random.default_rng(4)
    for _ in range(20):
        e = rng.uniform(-1, 1, 3)
        v, w = rng.uniform(-0.5, 0.5, 2)
        np.testing.assert_allclose(viaqp.plan(e, v, w), closed.plan(e, v, w), rtol=0, atol=1e-8)
    assert viaqp._daqp is model


def test_solver_failure_is_reported():
    c = dpsm(u_max=G["u_max"], qp_settings={"iter_limit": 1})
    with pytest.raises(QPFailure, match=r"exitflag=-4 \(iteration limit\).*lb=\["):
        c.command(np.array([1.0, -1.2, 1.4]), V_D, W_D)


def test_equivalent_control_readings():
    """(4.23) 'hold' keeps S(k+1) = S(k); 'deadbeat' gives S(k+1) = 0."""
    e = np.array([0.3, -0.2, 0.5])
    for reading, target in (("hold", lambda s: s), ("deadbeat", lambda s: 0 * s)):
        c = dpsm(equivalent=reading)
        u = c.equivalent_control(e, V_D, W_D)
        np.testing.assert_allclose(c.C @ (c.A @ e + c.B @ u), target(c.C @ e), atol=1e-14)


def assert_kkt(qp, U, tol=1e-9):
    """KKT of min 0.5 U'GU + f'U, lb <= U <= ub, multipliers from the gradient."""
    U = np.asarray(U).ravel()
    grad = qp.G @ U + qp.f
    lam_lo = np.maximum(grad, 0.0)  # G U + f - lam_lo + lam_up = 0
    lam_up = np.maximum(-grad, 0.0)
    scale = 1.0 + np.abs(qp.f).max()
    assert np.all(U >= qp.lb) and np.all(U <= qp.ub), "primal feasibility"
    assert np.all(lam_lo * (U - qp.lb) <= tol * scale), "complementarity (lower)"
    assert np.all(lam_up * (qp.ub - U) <= tol * scale), "complementarity (upper)"
    return lam_lo, lam_up


@pytest.mark.parametrize("relinearise", [False, True])
def test_dpsm_with_limits_satisfies_kkt(relinearise):
    c = dpsm(u_max=G["u_max"], relinearise=relinearise)
    rng = np.random.default_rng(3)
    active = 0
    for _ in range(200):
        e = rng.uniform([-1.5, -1.5, -math.pi], [1.5, 1.5, math.pi])
        v, w = rng.uniform(-0.3, 0.3), rng.uniform(-0.5, 0.5)
        U = c.plan(e, v, w)
        qp = c.qp(e, v, w)
        assert c.linearisation_point == ((v, w) if relinearise else (V_D, W_D))
        lam_lo, lam_up = assert_kkt(qp, U)
        active += int(np.any(lam_lo > 0) or np.any(lam_up > 0))
        u = c.command(e, v, w)
        assert np.all(u >= c.u_min) and np.all(u <= c.u_max)
        np.testing.assert_allclose(u, feedforward(e, v, w) + U[0], atol=1e-15)
    assert active > 100  # the limits do bind


def test_clipping_the_unconstrained_optimum_is_not_the_constrained_optimum():
    """Clipping (4.25) to the box differs from the QP optimum (here v = +0.40
    against -0.35 m/s: the wrong direction), costs more, and violates KKT."""
    c = dpsm(u_max=G["u_max"])
    e, v, w = np.array([-0.9, 0.56, 2.64]), 0.24, 0.126
    qp = c.qp(e, v, w)
    U = c.plan(e, v, w)
    clipped = np.clip(c.unconstrained_plan(e, v, w).ravel(), qp.lb, qp.ub)
    u_qp = c.command(e, v, w)
    u_clip = feedforward(e, v, w) + clipped[:2]
    assert u_clip[0] == pytest.approx(0.4) and u_qp[0] < -0.3
    assert np.abs(u_qp - u_clip).max() > 0.7
    assert c.cost(U, e, v, w) < c.cost(clipped, e, v, w) - 1e-4
    with pytest.raises(AssertionError):
        assert_kkt(qp, clipped)


@pytest.mark.parametrize("start", ["4.4.2", "4.4.1-like"])
def test_closed_loop_on_nonlinear_error_model_respects_limits(start):
    """1200 samples of (4.7) (RK4, ZOH input, disturbance (4.28)): every
    commanded velocity lies within (4.27) and the error converges."""
    c = dpsm(u_max=G["u_max"])
    e = {"4.4.2": np.array([0.188, 0.660, 0.524]), "4.4.1-like": np.array([1.03, -1.27, 1.37])}[start]
    n_sub, h = 4, TS / 4
    u_hist = []
    for k in range(1200):
        u = c.command(e, V_D, W_D)
        u_hist.append(u)
        for j in range(n_sub):
            d = input_disturbance(k * TS + j * h)
            e = rk4(lambda x: error_dynamics(x, V_D, W_D, u, d), e, h)
    u_hist = np.array(u_hist)
    assert np.all(u_hist >= c.u_min) and np.all(u_hist <= c.u_max)
    assert np.any(u_hist == c.u_max) or np.any(u_hist == c.u_min)  # limits were hit
    assert np.linalg.norm(e) < 0.02


# ------------------------------------------------------------ bad parameters

EXTRA = ("u_max", "u_min", "solver", "discretisation", "equivalent", "v_ref", "qp_settings")



@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(Ts=0.0), r"Ts must be a positive finite number, got 0\.0"),
        (dict(Ts=-0.1), r"Ts .*-0\.1"),
        (dict(Ts=float("nan")), r"Ts"),
        (dict(Ts=0.2), r"q_s=.*Ts=0\.2"),
        (dict(Np=3, Nc=4), r"Nc=4 must not exceed Np=3"),
        (dict(Np=0), r"Np must be a positive integer, got 0"),
        (dict(Nc=2.5), r"Nc must be a positive integer, got 2\.5"),
        (dict(Q=[[1.0, 0.0], [0.0, -1.0]]), r"Q must be positive semidefinite"),
        (dict(Q=[[1.0, 2.0], [0.0, 1.0]]), r"Q must be symmetric"),
        (dict(R=-1e-3), r"R must be positive semidefinite"),
        (dict(R=0.0, Q=0.0), r"H'QH \+ R is not positive definite"),
        (dict(q_s=[[3.0, 0.0], [0.0, -6.0]]), r"q_s must be positive semidefinite"),
        (dict(eps=-1.0), r"eps must be positive semidefinite"),
        (dict(C=np.ones((3, 3))), r"C must have shape \(2, 3\), got shape \(3, 3\)"),
        (dict(C=[[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]), r"C B is singular"),
        (dict(Q=np.eye(3)), r"Q must be .*got shape \(3, 3\)"),
        (dict(R=np.eye(8)), r"R must be .*got shape \(8, 8\)"),
        (dict(u_max=[0.4, 1.8], u_min=[0.5, -1.8]), r"u_min < u_max.*u_min=\[0\.5, -1\.8\]"),
        (dict(u_max=[0.4]), r"u_max must be 2 numbers"),
        (dict(u_max=[0.4, 1.8], solver="closed_form"), r"solver='closed_form' cannot respect"),
        (dict(solver="osqp"), r"solver must be .*'osqp'"),
        (dict(discretisation="tustin"), r"discretisation must be .*'tustin'"),
        (dict(equivalent="printed"), r"equivalent must be .*'printed'"),
        (dict(v_ref=float("inf")), r"v_ref must be a finite number"),
        (dict(qp_settings=[("iter_limit", 5)]), r"qp_settings must be a dict"),
    ],
)
def test_dpsm_bad_parameters(kw, match):
    args = dict(Ts=TS, C=G["C"], q_s=G["q_s"], eps=G["eps"], Np=G["Np"], Nc=G["Nc"], Q=G["Q"], R=G["R"])
    args.update(kw)
    extra = {k: args.pop(k) for k in list(args) if k in EXTRA}
    extra.setdefault("v_ref", V_D)
    with pytest.raises(ValueError, match=match):
        DiscretePredictiveSlidingMode(*args.values(), w_ref=W_D, **extra)


def test_dsm_bad_parameters_and_inputs():
    with pytest.raises(ValueError, match=r"Ts must be a positive finite number, got -1"):
        dsm(Ts=-1)
    with pytest.raises(ValueError, match=r"q_s=.*violates 1 - q_s Ts > 0"):
        dsm(Ts=0.5)
    c = dsm()
    with pytest.raises(ValueError, match=r"e must have shape \(3,\), got shape \(2,\)"):
        c.control([0.1, 0.2], V_D, W_D)
    with pytest.raises(ValueError, match=r"w_d must be a finite number, got nan"):
        c.control([0.1, 0.2, 0.3], V_D, float("nan"))
    p = dpsm(u_max=G["u_max"])
    with pytest.raises(ValueError, match=r"e must be finite"):
        p.command([0.1, float("nan"), 0.3], V_D, W_D)


def test_weights_accept_flat_thesis_form():
    """q_s = diag[3,0,0,6], Q = diag[5,0,0,5] as written flat in section 4.4."""
    a = dpsm(u_max=G["u_max"])
    b = DiscretePredictiveSlidingMode(
        TS, G["C"], [3, 0, 0, 6], 1e-3, 4, 3, [5, 0, 0, 5], 1e-3, v_ref=V_D, w_ref=W_D, u_max=(0.4, 1.8)
    )
    e = np.array([0.3, 0.2, -0.4])
    np.testing.assert_array_equal(a.command(e, V_D, W_D), b.command(e, V_D, W_D))
