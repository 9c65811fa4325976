"""Chapter 2 blocks alone: formation error/law, disturbances, sliding torque laws."""

import math

import numpy as np
import pytest

from blocks import UniformNoise
from blocks.thesis.ch2.disturbances import ParametricUncertainty, SinusoidalTorque
from blocks.thesis.ch2.formation import FormationError, lyapunov_v1
from blocks.symbolic import PlantBlock
from blocks.robots.models import differential_drive
from blocks.thesis.ch2.sliding import nominal_H, torque_law
from blocks import Constant
from blocks.robots.trajectories import Circle
from blocks.units import ACCELERATION
from diagrams import Diagram
from diagrams import simulate

PI = math.pi


def test_formation_error_hand_values():
    # leader at origin heading 0, follower exactly at the desired posture: zero error
    f = FormationError(L_d=2.0, psi_d=PI, k1=10, k2=2, k3=5, d=0.1, d_leader=0.1, theta_d0=0.0)
    xd = 0.0 - 0.1 + 2.0 * math.cos(PI)
    out = f.evaluate(0.0, x=[0.0], q_l=[0, 0, 0], U_l=[1.0, 0.0], dU_l=[0, 0], q=[xd, 0.0, 0.0], U=[1.0, 0.0])
    np.testing.assert_allclose(out["q_d"], [-2.1, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(out["e"], [0, 0, 0], atol=1e-12)
    # (2.15) at zero error: v_c = v_i cos(0) - L w_i sin(psi) = 1, w_c = (0 + L w_i cos(psi))/d = 0
    np.testing.assert_allclose(out["U_c"], [1.0, 0.0], atol=1e-12)
    # follower displaced by +0.3 in y, heading pi/2: e = R(pi/2)(q_d - q) = [-0.3, 2.1 + ... ]
    out = f.evaluate(0.0, x=[0.2], q_l=[0, 0, 0], U_l=[1.0, 0.5], dU_l=[0, 0], q=[-2.1, 0.3, PI / 2], U=[0, 0])
    np.testing.assert_allclose(out["e"], [-0.3, 0.0, 0.2 - PI / 2], atol=1e-12)
    tij, phi = -PI / 2, PI - PI / 2
    vc = 10 * -0.3 + 1.0 * math.cos(tij) - 2.0 * 0.5 * math.sin(phi)
    wc = (1.0 * math.sin(tij) + 2.0 * 0.5 * math.cos(phi) + 0.0 + 5 * (0.2 - PI / 2)) / 0.1
    np.testing.assert_allclose(out["U_c"], [vc, wc], atol=1e-12)
    dth = f.eval_derivatives(0.0, x=[0.2], q_l=[0, 0, 0], U_l=[1.0, 0.5], dU_l=[0, 0], q=[-2.1, 0.3, PI / 2], U=[0, 0])
    np.testing.assert_allclose(dth, [(math.sin(tij) + 2.0 * 0.5 * math.cos(phi)) / 0.1], atol=1e-12)
    assert out["V1"][0] == pytest.approx(lyapunov_v1(out["e"], 2, 5, 0.1))


def test_lyapunov_derivative_negative_along_kinematic_run():
    # a hand-rolled RK4 of the closed loop (2.2) + (2.15), U = U_c
    f = FormationError(L_d=2.0, psi_d=4 * PI / 3, d=0.1, d_leader=0.0, theta_d0=PI / 2)
    leader = Circle(radius=1.0, omega=1.0)
    d = 0.1

    def rhs(t, s):
        q, thd = s[:3], s[3:]
        ql, Ul = leader.compute_outputs(t, None, None)
        _, _, Uc, _, _ = f.compute_outputs(t, thd, (ql, Ul, [0, 0], q, [0, 0]))
        vc, wc = Uc
        # U enters (2.12) only through U_l; derivatives() ignores U
        dthd = f.derivatives(t, thd, (ql, Ul, [0, 0], q, Uc))[0]
        th = q[2]
        return np.array([vc * math.cos(th) - d * wc * math.sin(th), vc * math.sin(th) + d * wc * math.cos(th), wc, dthd])

    s, h, t = np.array([2.5, -0.75, PI / 2, PI / 2]), 1e-3, 0.0
    V, Vdot_pred = [], []
    for k in range(3000):
        ql, Ul = leader.compute_outputs(t, None, None)
        out = f.compute_outputs(t, s[3:], (ql, Ul, [0, 0], s[:3], [0, 0]))
        xe, ye, the = out[0]
        V.append(out[4][0])
        Vdot_pred.append(-10 * xe**2 - 2 * ye**2 - 25 / 2 * the**2)   # (2.35), re-derived k3^2/k2
        k1 = rhs(t, s); k2 = rhs(t + h / 2, s + h / 2 * k1); k3 = rhs(t + h / 2, s + h / 2 * k2); k4 = rhs(t + h, s + h * k3)
        s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += h
    V = np.array(V)
    Vdot = np.gradient(V, h)
    assert np.all(np.diff(V) < 0) or np.all(np.diff(V)[V[1:] > 1e-12] < 0)
    np.testing.assert_allclose(Vdot[5:-5], np.array(Vdot_pred)[5:-5], rtol=1e-3, atol=1e-9)
    assert V[-1] < 1e-6 * V[0]


def test_disturbance_blocks():
    t = 0.7
    np.testing.assert_allclose(SinusoidalTorque().evaluate(t)["tau_d"], [0.1 * math.cos(1.4), 0.1 * math.sin(1.4)])
    np.testing.assert_allclose(ParametricUncertainty().evaluate(t)["Delta_H"],
                               [0.2 * math.sin(t), 0.1 * math.cos(t), 0.2 * math.sin(t), 0.3 * math.cos(t)])
    n1, n2 = UniformNoise(-0.5, 0.5, size=3, seed=7, sample_time=0.01), UniformNoise(-0.5, 0.5, size=3, seed=7, sample_time=0.01)
    a = [n1.evaluate(k * 0.01)["y"] for k in range(50)]
    b = [n2.evaluate(k * 0.01)["y"] for k in reversed(range(50))][::-1]
    assert all(np.array_equal(x, y) for x, y in zip(a, b))          # same seed, same bits, any order
    arr = np.array(a)
    assert arr.min() >= -0.5 and arr.max() <= 0.5 and arr.std() > 0.1
    assert not np.array_equal(a[0], UniformNoise(-0.5, 0.5, size=3, seed=8).evaluate(0.0)["y"])
    # held between hits, inside a diagram
    d = Diagram()
    d.add("n", UniformNoise(-1, 1, seed=3, sample_time=0.05))
    res = simulate(d, 0.2, 0.01)
    y = res["n.y"][:, 0]
    assert np.all(y[0:5] == y[0]) and y[5] != y[0]


def test_sliding_hand_values():
    H = nominal_H()
    assert H[0][0] == pytest.approx(1 / 0.12) and H[1][0] == pytest.approx(0.15 / (3.66 * 0.03))
    law = torque_law("ISM")
    # e = U - U_c = [0.1, -0.2], z = [0.4, 0.0]: S = e + 0.05 z
    out = law.evaluate(0.0, x=[0.4, 0.0], U=[1.1, 0.3], U_c=[1.0, 0.5], dU_c=[0.2, -0.1])
    np.testing.assert_allclose(out["S"], [0.1 + 0.02, -0.2])
    a = np.array([0.2 - 0.05 * 0.1 - 10.0, -0.1 - 0.05 * -0.2 + 2.0])
    np.testing.assert_allclose(out["tau"], np.linalg.solve(np.array(H), a), rtol=1e-12)
    ismc = torque_law("ISMC", boundary_layer=0.5).evaluate(0.0, x=[0.4, 0.0], U=[1.1, 0.3], U_c=[1.0, 0.5], dU_c=[0.2, -0.1])
    a = np.array([0.2 - 0.005 - 10 * math.tanh(0.12 / 0.5), -0.1 + 0.01 - 2 * math.tanh(-0.2 / 0.5)])
    np.testing.assert_allclose(ismc["tau"], np.linalg.solve(np.array(H), a), rtol=1e-12)
    fism = torque_law("FISM", fuzzy_s_max=[0.3, 0.1], fuzzy_peak=[6.0, 3.0])
    out = fism.evaluate(0.0, x=[0.4, 0.0], U=[1.1, 0.3], U_c=[1.0, 0.5], dU_c=[0.2, -0.1])
    np.testing.assert_allclose(out["K"], [6.0 * 0.12 / 0.3, 3.0])    # saturation of |S| (Table 2.1)
    np.testing.assert_allclose(fism.schedulers[0].gain(0.12), 6.0 * 0.12 / 0.3)
    np.testing.assert_allclose(law.eval_derivatives(0.0, x=[0.4, 0.0], U=[1.1, 0.3], U_c=[1.0, 0.5], dU_c=[0, 0]), [0.1, -0.2])


def test_ffoism_fractional_integral_of_constant():
    # D^-0.2 of a unit step through the block's states (slow modes + quasi-static fast ones)
    law = torque_law("FFOISM")
    n = law.n_states
    x, h = np.zeros(n), 1e-3
    f = lambda x: np.asarray(law.derivatives(0, x, ([1.0, 1.0], [0.0, 0.0], [0, 0])))
    for _ in range(1000):
        k1 = f(x); k2 = f(x + h / 2 * k1); k3 = f(x + h / 2 * k2); k4 = f(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    S = law.compute_outputs(1.0, x, ([1.0, 1.0], [0.0, 0.0], [0, 0]))[1]
    exact = 1.0 + 0.05 * 1.0 ** 0.2 / math.gamma(1.2)
    assert S[0] == pytest.approx(exact, rel=2e-3)


@pytest.mark.parametrize("variant", ["FISM", "FFOISM"])
def test_equivalent_control_keeps_surface_constant_on_nominal_model(variant):
    """K = 0, nominal plant (no tau_d, Delta_H = 0): dS/dt = 0, so S(t) = S(0)."""
    d = Diagram()
    d.add("leader", Circle(radius=1.0, omega=1.0))
    d.add("dU", Constant([0.0, 0.0], unit=ACCELERATION))
    d.add("form", FormationError(L_d=2.0, psi_d=4 * PI / 3, d=0.1, d_leader=0.0, theta_d0=PI / 2))
    d.add("ctrl", torque_law(variant, K=[0.0, 0.0], fuzzy_peak=[0.0, 0.0]))
    d.add("robot", PlantBlock(differential_drive(), x0=[2.5, -0.75, PI / 2, 0.5, 0.2]))
    d.add("zd", Constant([0.0, 0.0], unit="N.m"))
    d.add("zh", Constant([0.0] * 4))
    for a, b in [("leader.q", "form.q_l"), ("leader.U", "form.U_l"), ("dU.y", "form.dU_l"), ("robot.q", "form.q"),
                 ("robot.U", "form.U"), ("robot.U", "ctrl.U"), ("form.U_c", "ctrl.U_c"), ("form.dU_c", "ctrl.dU_c"),
                 ("ctrl.tau", "robot.tau"), ("zd.y", "robot.tau_d"), ("zh.y", "robot.Delta_H")]:
        d.connect(a, b)
    res = simulate(d, 1.0, 1e-3)
    S = res["ctrl.S"]
    assert np.max(np.abs(S - S[0])) < 1e-6 * max(1.0, np.abs(S[0]).max())
    assert np.abs(S[0]).max() > 0.1
