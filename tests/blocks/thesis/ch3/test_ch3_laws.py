"""Tests of blocks.thesis.ch3.laws: (3.1)-(3.10) robot model, (3.12)-(3.25) laws."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra import numpy as hnp
from scipy.integrate import solve_ivp

from blocks.thesis.ch3 import laws as cl

from tests.blocks.robots import dynamics_oracle as dyn
from blocks.thesis.ch3.topology import CommunicationGraph, chain, figure_3_1, random_spanning_tree, star

P = dyn.RobotParameters()
FAST = settings(max_examples=60, deadline=None)
finite = st.floats(-5, 5, allow_nan=False, allow_infinity=False)

# section 3.4: hexagon offsets and initial positions (robot 6 = leader)
F_HEX = np.array([[-0.125, 0.2165], [-0.375, 0.2165], [-0.5, 0.0], [-0.375, -0.2165], [-0.125, -0.2165]])
Z0 = np.array([[0.10, 0.4], [-0.25, 0.5], [-0.50, 0.45], [-0.4, -0.3], [-0.1, -0.5]])
ZL0 = np.array([0.25, 0.0])


# ---------------------------------------------------------------- robot model
def test_thesis_parameters_and_reduced_inertia():
    assert (P.d, P.R, P.r, P.m, P.I) == (0.04, 0.0265, 0.02, 0.032, 1.7e-4)
    assert P.reduced_inertia == pytest.approx(1.7e-4 - 0.032 * 0.04**2)


def test_torques_hand_values_at_rest():
    # theta = 0, nu = omega = 0: sigma = 0, H = diag(1, d)
    np.testing.assert_allclose(dyn.torques_from_acceleration([1.0, 0.0], 0.0, 0.0, 0.0, P),
                               [P.r * P.m / 2, P.r * P.m / 2], rtol=1e-14)
    t = 0.5 * P.r * (1.7e-4 - 0.032 * 0.0016) * 25.0 / P.R  # a_w = 1/d = 25 rad/s^2
    np.testing.assert_allclose(dyn.torques_from_acceleration([0.0, 1.0], 0.0, 0.0, 0.0, P), [t, -t], rtol=1e-14)
    assert t == pytest.approx(1.120754717e-3)


def test_drift_is_dH_dt_times_velocity():
    th, nu, om, h = 0.7, 0.3, -1.1, 1e-6
    Hdot = (dyn.head_jacobian(th + h * om, P.d) - dyn.head_jacobian(th - h * om, P.d)) / (2 * h)
    np.testing.assert_allclose(dyn.drift_acceleration(th, nu, om, P.d), Hdot @ [nu, om], rtol=1e-8)


def _random_states(rng, n):
    return (rng.uniform(-np.pi, np.pi, n), rng.normal(0, 0.5, n), rng.normal(0, 3, n),
            rng.normal(0, 2, (n, 2)), rng.uniform(-0.025, 0.025, (n, 3)))


def test_transformation_3_8_on_the_euler_lagrange_robot_gives_the_double_integrator():
    """(3.8) applied to (3.2) with its constraint force gives (3.9)-(3.10), to 1e-12."""
    rng = np.random.default_rng(20240611)
    for th, nu, om, u, D in zip(*_random_states(rng, 200)):
        tau = dyn.torques_from_acceleration(u, th, nu, om, P)
        M, V, B = dyn.dynamic_matrices(th, om, P)
        qd = dyn.kinematic_matrix(th, P.d) @ [nu, om]
        a = np.array([-np.sin(th), np.cos(th), -P.d])  # (2.1): A(q) dq/dt = 0
        a_dot = om * np.array([-np.cos(th), -np.sin(th), 0.0])
        kkt = np.zeros((4, 4))
        kkt[:3, :3], kkt[:3, 3], kkt[3, :3] = M, a, a
        qdd = np.linalg.solve(kkt, np.r_[B @ tau - V @ qd - D, -a_dot @ qd])[:3]
        assert abs(a @ qdd + a_dot @ qd) < 1e-12  # constraint kept
        np.testing.assert_allclose(qdd[:2], u + dyn.equivalent_disturbance(D, th, P), rtol=0, atol=1e-12)
        np.testing.assert_allclose(qdd[:2], dyn.acceleration_from_torques(tau, th, nu, om, P, D),
                                   rtol=0, atol=1e-12)
        dz, dv = dyn.double_integrator_derivative(dyn.head_velocity(th, nu, om, P.d), u,
                                                 dyn.equivalent_disturbance(D, th, P))
        np.testing.assert_allclose(dv, qdd[:2], atol=1e-12)
        np.testing.assert_allclose(dz, qd[:2], atol=1e-15)


def test_reduced_matrices_of_3_3_from_the_matrices_of_3_2():
    rng = np.random.default_rng(1)
    th, nu, om, _, _ = _random_states(rng, 50)
    M, V, B = dyn.dynamic_matrices(th, om, P)
    J = dyn.kinematic_matrix(th, P.d)
    Jdot = om[:, None, None] * np.stack([np.stack([-np.sin(th), -P.d * np.cos(th)], -1),
                                        np.stack([np.cos(th), -P.d * np.sin(th)], -1),
                                        np.zeros((50, 2))], -2)
    Jt = np.swapaxes(J, -1, -2)
    Mbar, Bbar = Jt @ M @ J, Jt @ B
    np.testing.assert_allclose(Mbar, np.broadcast_to(np.diag([P.m, P.reduced_inertia]), Mbar.shape), atol=1e-17)
    np.testing.assert_allclose(Jt @ (M @ Jdot + V @ J), 0.0, atol=1e-15)  # Vbar_m = 0 (3.3)
    G = dyn.head_jacobian(th, P.d) @ np.linalg.solve(Mbar, Bbar)
    np.testing.assert_allclose(dyn.input_gain(th, P), G, rtol=1e-12)
    assert np.all(np.abs(np.linalg.det(M) - P.m**2 * P.reduced_inertia) < 1e-18)


@FAST
@given(finite, finite, finite, hnp.arrays(float, 2, elements=finite))
def test_torques_and_acceleration_are_inverse(th, nu, om, u):
    tau = dyn.torques_from_acceleration(u, th, nu, om, P)
    np.testing.assert_allclose(dyn.acceleration_from_torques(tau, th, nu, om, P), u,
                               atol=1e-10 * (1 + abs(nu * om) + om**2))
    np.testing.assert_allclose(dyn.torques_from_acceleration(dyn.acceleration_from_torques(tau, th, nu, om, P),
                                                            th, nu, om, P), tau, atol=1e-12)
    nu2, om2 = dyn.body_velocity(dyn.head_velocity(th, nu, om, P.d), th, P.d)
    np.testing.assert_allclose([nu2, om2], [nu, om], atol=1e-12)


def test_disturbance_scale_through_3_10():
    # |D_theta| = 0.025 alone, theta = 0: delta = -(0, d D_theta / (I - m d^2))
    np.testing.assert_allclose(dyn.equivalent_disturbance([0, 0, 0.025], 0.0, P),
                               [0.0, -0.04 * 0.025 / P.reduced_inertia], rtol=1e-14)


def test_robot_shapes_broadcast():
    th = np.zeros((4, 3))
    assert dyn.torques_from_acceleration(np.ones((4, 3, 2)), th, th, th, P).shape == (4, 3, 2)
    assert dyn.dynamic_matrices(th, th, P)[0].shape == (4, 3, 3, 3)


@pytest.mark.parametrize("kwargs, match", [
    (dict(m=0.0), r"RobotParameters.m must be finite and > 0, got 0.0"),
    (dict(I=1e-5), r"I - m d\^2 = .* must be > 0"),
])
def test_bad_robot_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        dyn.RobotParameters(**kwargs)


def test_bad_robot_shapes():
    with pytest.raises(ValueError, match=r"u must have shape \(\.\.\., 2\)"):
        dyn.torques_from_acceleration([1.0, 2.0, 3.0], 0.0, 0.0, 0.0, P)
    with pytest.raises(ValueError, match=r"disturbance must have shape \(\.\.\., 3\)"):
        dyn.equivalent_disturbance([1.0, 2.0], 0.0, P)


# ------------------------------------------------------------ formation error
def test_formation_error_of_the_hexagon_at_t0_hand_values():
    g = figure_3_1()
    e = cl.formation_error(g, Z0, F_HEX, ZL0)
    # robot 1 <- leader; 2, 3 <- 1; 4 <- 2, 5; 5 <- 3
    expected = [[-0.025, 0.1835], [-0.1, 0.1], [-0.225, 0.2665], [-0.2, -0.167], [0.025, -0.7335]]
    np.testing.assert_allclose(e, expected, atol=1e-12)
    # E(0) of (3.33)
    assert np.abs(e).sum() == pytest.approx(2.0255)
    # the local form, follower by follower
    for i in range(5):
        ei = cl.local_disagreement(Z0[i] - F_HEX[i], Z0 - F_HEX, g.adjacency[i], ZL0, g.pinning[i])
        np.testing.assert_allclose(ei, e[i], atol=1e-15)


def test_formation_error_is_the_kronecker_form_and_zero_in_formation():
    g = figure_3_1()
    M = g.pinned_laplacian
    z = np.random.default_rng(2).normal(size=(5, 2))
    zl = np.array([0.3, -0.2])
    stacked = np.kron(M, np.eye(2)) @ (z - F_HEX).ravel() - np.kron(g.pinning, np.eye(2)).T @ zl
    np.testing.assert_allclose(cl.formation_error(g, z, F_HEX, zl).ravel(), stacked, atol=1e-14)
    # (3.32): z - f = 1 z_n  <=>  e = 0
    np.testing.assert_allclose(cl.formation_error(g, F_HEX + zl, F_HEX, zl), 0.0, atol=1e-15)
    v = np.random.default_rng(3).normal(size=(5, 2))
    np.testing.assert_allclose(cl.formation_error_rate(g, v, zl).ravel(),
                               np.kron(M, np.eye(2)) @ v.ravel() - np.kron(g.pinning, np.eye(2)).T @ zl)
    # batched over time
    assert cl.formation_error(g, np.stack([z, z, z]), F_HEX, np.stack([zl] * 3)).shape == (3, 5, 2)


graphs = st.one_of(
    st.just(figure_3_1()),
    st.builds(random_spanning_tree, st.integers(1, 7), seed=st.integers(0, 2**31)),
    st.builds(chain, st.integers(1, 6), bidirectional=st.booleans()),
)


@st.composite
def scenes(draw):
    g = draw(graphs)
    n = g.n_followers
    arr = lambda shape: draw(hnp.arrays(float, shape, elements=finite))
    return g, arr((n, 2)), arr((n, 2)), arr(2), arr((n, 2)), arr(2)


@FAST
@given(scenes(), hnp.arrays(float, 2, elements=finite), st.floats(-np.pi, np.pi))
def test_formation_error_translation_invariant_and_rotation_equivariant(scene, c, phi):
    g, z, f, zl, v, vl = scene
    e = cl.formation_error(g, z, f, zl)
    np.testing.assert_allclose(cl.formation_error(g, z + c, f, zl + c), e, atol=1e-9)
    R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    np.testing.assert_allclose(cl.formation_error(g, z @ R.T, f @ R.T, R @ zl), e @ R.T, atol=1e-9)
    np.testing.assert_allclose(cl.soca(e @ R.T, v @ R.T), cl.soca(e, v) @ R.T, atol=1e-9)


@FAST
@given(scenes())
def test_network_solve_satisfies_every_local_equation(scene):
    g, r, _, ul, _, _ = scene
    u = cl.solve_inputs(g, r, ul)
    for i in range(g.n_followers):
        ui = cl.local_input(r[i], u, g.adjacency[i], ul, g.pinning[i])
        np.testing.assert_allclose(ui, u[i], atol=1e-9 * (1 + np.abs(u).max()))
    # (3.14) without disturbance: d2e/dt2 = (L + B) u - b u_n = r
    np.testing.assert_allclose(g.pinned_laplacian @ u - g.pinning[:, None] * ul, r, atol=1e-9 * (1 + np.abs(u).max()))


def test_solve_refuses_a_graph_without_spanning_tree():
    g = CommunicationGraph([[0, 0], [0, 0]], [1, 0], require_spanning_tree=False)
    with pytest.raises(ValueError, match=r"robots 2 \(follower indices 1\)"):
        cl.solve_inputs(g, np.zeros((2, 2)), np.zeros(2))
    with pytest.raises(ValueError, match="d_i \\+ b_i = 0.0"):
        cl.local_input([0, 0], np.zeros((1, 2)), [0.0], [0, 0], 0.0)


# ------------------------------------------------------------------ SOCA/DSMC
def test_soca_and_dsmc_hand_values():
    e, ed = np.array([[0.2, -0.4]]), np.array([[1.0, 0.5]])
    np.testing.assert_allclose(cl.soca(e, ed, kp=3.0, kv=0.5), [[-0.6 - 0.5, 1.2 - 0.25]])
    S = cl.dsmc_surface(e, ed, lam=2.0)
    np.testing.assert_allclose(S, [[1.4, -0.3]])
    ul = np.array([0.1, 0.2])
    u = cl.dsmc_control(star(1), e, ed, ul, lam=2.0, k=0.7)  # L + B = [[1]]
    np.testing.assert_allclose(u, [[0.1 - 2.0 - 0.7, 0.2 - 1.0 + 0.7]])
    ub = cl.dsmc_control(star(1), e, ed, ul, lam=2.0, k=0.7, boundary_layer=1.0)  # sat(S)
    np.testing.assert_allclose(ub, [[0.1 - 2.0 - 0.7, 0.2 - 1.0 + 0.7 * 0.3]])


# ----------------------------------------------------------------- ADFOFTSMC
def test_signed_power_is_the_real_odd_root():
    e = np.array([-8.0, -1.0, -0.3, 0.0, 0.3, 1.0, 8.0])
    ninth_root_of_e7 = np.cbrt(np.cbrt(e**7))  # real root, defined for e < 0
    np.testing.assert_allclose(cl.signed_power(e, 7 / 9), ninth_root_of_e7, rtol=1e-13)
    assert cl.signed_power(-1.0, 7 / 9) == -1.0


def test_no_nan_or_complex_at_zero_error():
    g = figure_3_1()
    z = np.zeros((5, 2))
    ed = np.ones((5, 2))
    with np.errstate(all="raise"):
        S = cl.adfoftsmc_surface(z, z)
        rate = cl.fast_terminal_rate(z, ed)
        u = cl.adfoftsmc_control(g, z, ed, z, np.ones((5, 2)), np.zeros(2))
        for out in (S, rate, u, cl.adaptive_bound_rate(S, 10.0, g, coupling="inverse")):
            assert out.dtype == np.float64 and np.all(np.isfinite(out))
    np.testing.assert_array_equal(S, 0.0)
    np.testing.assert_allclose(rate, (7 / 9) * 1e-6 ** (-2 / 9))  # the guard
    with pytest.raises(ValueError, match="eps must be a finite number > 0, got 0"):
        cl.fast_terminal_rate(z, ed, eps=0)


@FAST
@given(st.floats(1e-3, 10).flatmap(lambda a: st.sampled_from([a, -a])), st.floats(-3, 3))
def test_fast_terminal_rate_is_the_derivative_of_the_odd_power(e, ed):
    h = 1e-6 * abs(e)
    fd = (cl.signed_power(e + h, 7 / 9) - cl.signed_power(e - h, 7 / 9)) / (2 * h) * ed
    rate = cl.fast_terminal_rate(np.array([e, e]), np.array([ed, ed]))
    np.testing.assert_allclose(rate, fd, rtol=1e-6, atol=1e-9)


def test_adfoftsmc_hand_values_one_follower():
    e, ed, fe = np.array([[1.0, -1.0]]), np.array([[0.5, 0.5]]), np.array([[0.2, -0.3]])
    S = cl.adfoftsmc_surface(e, fe)  # a1 = 1/2, a2 = 1, beta = 7/9
    np.testing.assert_allclose(S, [[0.2 + 0.5 + 1.0, -0.3 - 0.5 - 1.0]])
    ul, K = np.array([0.1, -0.1]), np.array([[2.0, 3.0]])
    u = cl.adfoftsmc_control(star(1), e, ed, fe, K, ul)
    eq = -0.5 * 0.5 - (7 / 9) * 0.5
    np.testing.assert_allclose(u, [[0.1 + eq - 2.0, -0.1 + eq + 3.0]], rtol=1e-14)


def test_adfoftsmc_two_follower_chain_inverse_vs_thesis_switching():
    g = chain(2)  # L + B = [[1, 0], [-1, 1]], inverse [[1, 0], [1, 1]]
    e = np.array([[0.0, 0.0], [0.0, 0.0]])
    fe = np.array([[1.0, -1.0], [-2.0, 2.0]])  # S = D^alpha e here
    K = np.array([[1.0, 1.0], [0.5, 0.5]])
    ul = np.zeros(2)
    u_inv = cl.adfoftsmc_control(g, e, np.zeros((2, 2)), fe, K, ul)
    np.testing.assert_allclose(u_inv, [[-1.0, 1.0], [-1.0 + 0.5, 1.0 - 0.5]])
    u_th = cl.adfoftsmc_control(g, e, np.zeros((2, 2)), fe, K, ul, switching="thesis")
    np.testing.assert_allclose(u_th, [[-1.0, 1.0], [0.5, -0.5]])


def test_closed_loop_sliding_dynamics_with_inverse_switching():
    """(3.14) with u from (3.25)+(3.22): d2e/dt2 + a1 de/dt + a2 d/dt sig(e)^b = -K sgn(S)."""
    g = figure_3_1()
    rng = np.random.default_rng(4)
    e, ed, fe, K, ul = rng.normal(size=(5, 2)), rng.normal(size=(5, 2)), rng.normal(size=(5, 2)), \
        rng.uniform(0, 2, (5, 2)), rng.normal(size=2)
    u = cl.adfoftsmc_control(g, e, ed, fe, K, ul)
    edd = g.pinned_laplacian @ u - g.pinning[:, None] * ul
    S = cl.adfoftsmc_surface(e, fe)
    np.testing.assert_allclose(edd + 0.5 * ed + cl.fast_terminal_rate(e, ed), -K * np.sign(S), atol=1e-12)


@FAST
@given(scenes(), st.booleans())
def test_sliding_laws_are_odd_and_commute_with_swapping_axes(scene, thesis_switching):
    g, e, ed, ul, fe, _ = scene
    K = np.abs(fe) + 0.1
    sw = "thesis" if thesis_switching else "inverse"
    u = cl.adfoftsmc_control(g, e, ed, fe, K, ul, switching=sw)
    np.testing.assert_allclose(cl.adfoftsmc_control(g, -e, -ed, -fe, K, -ul, switching=sw), -u, atol=1e-9)
    sw_ax = lambda a: a[..., ::-1]
    np.testing.assert_allclose(cl.adfoftsmc_control(g, sw_ax(e), sw_ax(ed), sw_ax(fe), sw_ax(K), sw_ax(ul),
                                                    switching=sw), sw_ax(u), atol=1e-9)
    d = cl.dsmc_control(g, e, ed, ul)
    np.testing.assert_allclose(cl.dsmc_control(g, -e, -ed, -ul), -d, atol=1e-9)
    S = cl.adfoftsmc_surface(e, fe)
    np.testing.assert_allclose(cl.adfoftsmc_surface(-e, -fe), -S, atol=1e-12)
    np.testing.assert_allclose(cl.adaptive_bound_rate(-S, 3.0), cl.adaptive_bound_rate(S, 3.0))


@FAST
@given(scenes(), st.randoms(use_true_random=False))
def test_laws_are_equivariant_under_relabelling_followers(scene, rnd):
    g, e, ed, ul, fe, _ = scene
    n = g.n_followers
    p = list(range(n))
    rnd.shuffle(p)
    Pm = np.eye(n)[p]
    h = CommunicationGraph(Pm @ g.adjacency @ Pm.T, Pm @ g.pinning)
    K = np.abs(fe) + 0.1
    u = cl.adfoftsmc_control(g, e, ed, fe, K, ul)
    np.testing.assert_allclose(cl.adfoftsmc_control(h, e[p], ed[p], fe[p], K[p], ul), u[p], atol=1e-8)
    S = cl.adfoftsmc_surface(e, fe)
    r = cl.adaptive_bound_rate(S, 2.0, g, coupling="inverse")
    np.testing.assert_allclose(cl.adaptive_bound_rate(S[p], 2.0, h, coupling="inverse"), r[p], atol=1e-8)


# -------------------------------------------------------------- adaptive law
def test_adaptive_rate_couplings_on_figure_3_1():
    g = figure_3_1()
    S = np.zeros((5, 2))
    S[0] = [1.0, -2.0]  # only follower 1 (robot 1) is off its surface
    gamma = 10.0
    np.testing.assert_allclose(cl.adaptive_bound_rate(S, gamma), np.abs(S) * 10)
    # (3.24) as printed: robots 2 and 3 (rows [-1, 1, ...]) get a negative rate
    th = cl.adaptive_bound_rate(S, gamma, g, coupling="thesis", factor=2.0)
    np.testing.assert_allclose(th[1], [-20.0, -40.0])
    assert np.all(th[[1, 2]] < 0)
    inv = cl.adaptive_bound_rate(S, gamma, g, coupling="inverse", factor=2.0)
    # (L+B)^{-1} column 1 is all ones: every follower's bound grows
    np.testing.assert_allclose(inv, 20 * np.abs(S[0]) * np.ones((5, 1)))
    per = cl.adaptive_bound_rate(S, np.arange(1.0, 6.0))
    np.testing.assert_allclose(per[0], [1.0, 2.0])


@FAST
@given(scenes())
def test_identity_and_inverse_rates_never_decrease_the_bound(scene):
    g, S, _, _, _, _ = scene
    assert np.all(cl.adaptive_bound_rate(S, 10.0) >= 0)
    assert np.all(cl.adaptive_bound_rate(S, 10.0, g, coupling="inverse") >= -1e-12)


# --------------------------------------------------------------- Lemma 3.3
def test_reaching_time_hand_value():
    # e0 = 1, a1 = 1/2, a2 = 1, 7/9: t_f = 9 / (0.5 * 2) ln(1.5)
    assert cl.terminal_reaching_time(1.0) == pytest.approx(9 * np.log(1.5), rel=1e-14)
    assert cl.terminal_reaching_time(-1.0) == cl.terminal_reaching_time(1.0)
    assert cl.terminal_reaching_time(0.0) == 0.0


@settings(max_examples=8, deadline=None)
@given(st.floats(0.05, 3.0), st.floats(0.2, 2.0), st.floats(0.2, 2.0))
def test_reaching_time_matches_integration_of_the_surface(e0, a1, a2):
    # on S = 0 (3.16): de/dt = -a1 e - a2 sig(e)^(7/9), integrated down to e1 > 0; the
    # time from e0 to e1 must be t_f(e0) - t_f(e1) (the last bit is non-Lipschitz)
    tf = cl.terminal_reaching_time(e0, alpha1=a1, alpha2=a2)
    e1 = 1e-6
    hit = lambda t, e: e[0] - e1
    hit.terminal = True
    sol = solve_ivp(lambda t, e: -a1 * e - a2 * cl.signed_power(e, 7 / 9), (0, tf * 1.5), [e0],
                    events=hit, rtol=1e-11, atol=1e-14)
    assert sol.t_events[0][0] == pytest.approx(tf - cl.terminal_reaching_time(e1, alpha1=a1, alpha2=a2),
                                               rel=1e-6)


# ------------------------------------------------------------- bad arguments
@pytest.mark.parametrize("call, match", [
    (lambda: cl.adfoftsmc_surface(np.zeros((5, 2)), np.zeros((5, 3))), r"d_alpha_e must have the shape of e, \(5, 2\)"),
    (lambda: cl.adfoftsmc_surface(np.zeros((5, 3)), np.zeros((5, 3))), r"e must have shape \(\.\.\., 2\)"),
    (lambda: cl.adfoftsmc_surface(np.zeros(2), np.zeros(2), alpha1=0.0), "alpha1 must be a finite number > 0, got 0.0"),
    (lambda: cl.adfoftsmc_surface(np.zeros(2), np.zeros(2), alpha2=-1), "alpha2 must be a finite number > 0, got -1"),
    (lambda: cl.adfoftsmc_surface(np.zeros(2), np.zeros(2), beta1=8), "beta1 must be a positive odd integer"),
    (lambda: cl.adfoftsmc_surface(np.zeros(2), np.zeros(2), beta1=9, beta2=7), "beta1 < beta2 < 2 beta1"),
    (lambda: cl.adfoftsmc_surface(np.zeros(2), np.zeros(2), beta1=3, beta2=7), "got beta1 = 3, beta2 = 7"),
    (lambda: cl.adfoftsmc_control(figure_3_1(), np.zeros((4, 2)), np.zeros((4, 2)), np.zeros((4, 2)), 1.0,
                                  np.zeros(2)), r"e must have shape \(\.\.\., 5, 2\) for 5 followers"),
    (lambda: cl.adfoftsmc_control(figure_3_1(), *[np.zeros((5, 2))] * 3, np.ones((5, 3)), np.zeros(2)),
     "bound must broadcast"),
    (lambda: cl.adfoftsmc_control(figure_3_1(), *[np.zeros((5, 2))] * 3, 1.0, np.zeros(2), switching="x"),
     "switching must be 'inverse' or 'thesis', got 'x'"),
    (lambda: cl.adfoftsmc_command(*[np.zeros(2)] * 3, 1.0, boundary_layer=-1.0), "boundary_layer must be"),
    (lambda: cl.adaptive_bound_rate(np.zeros((5, 2)), -1.0), "gamma must be > 0, got -1.0"),
    (lambda: cl.adaptive_bound_rate(np.zeros((5, 2)), np.ones(4)), r"gamma must be a scalar or have shape \(5,\)"),
    (lambda: cl.adaptive_bound_rate(np.zeros((5, 2)), 1.0, coupling="thesis"), "needs the graph"),
    (lambda: cl.adaptive_bound_rate(np.zeros((5, 2)), 1.0, figure_3_1(), coupling="L"), "coupling must be"),
    (lambda: cl.soca(np.zeros(2), np.zeros(2), kp=np.nan), "kp must be a finite number > 0, got nan"),
    (lambda: cl.dsmc_command(np.zeros(2), np.zeros(2), k=0), "k must be a finite number > 0, got 0"),
    (lambda: cl.local_disagreement(np.zeros(2), np.zeros((3, 2)), np.ones(2)), r"weights must have shape \(\.\.\., K\) with K = 3"),
    (lambda: cl.local_disagreement(np.zeros(2), np.zeros((3, 2)), np.ones(3), pin=1.0), "no leader value"),
])
def test_bad_arguments_raise_naming_them(call, match):
    with pytest.raises(ValueError, match=match):
        call()
