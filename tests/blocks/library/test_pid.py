"""PID: step responses against closed forms and python-control, discrete forms against control.c2d,
anti-windup recovery against a hand-written loop, the bumpless reset, and every refusal."""


import control
import numpy as np
import pytest

from blocks import PID, BlockError, ParameterError, StateSpace, Step, TransferFunction
from diagrams import Diagram, simulate

K, T = 2.0, 0.5  # first-order plant K / (T s + 1)


def _loop(pid, plant, r=1.0, t_end=3.0, dt=1e-3, t_step=0.0):
    d = Diagram()
    d.add("ref", Step(t_step, after=r))
    d.add("pid", pid)
    d.add("plant", plant)
    d.connect("ref.y", "pid.r")
    d.connect("plant.y", "pid.y")
    d.connect("pid.u", "plant.u")
    return simulate(d, t_end, dt)


def test_pi_with_the_plant_pole_cancelled_gives_the_analytic_first_order_response():
    kp = 3.0
    res = _loop(PID(kp, kp / T), TransferFunction(control.tf([K], [T, 1])))
    y = res["plant.y"][:, 0]
    np.testing.assert_allclose(y, 1.0 - np.exp(-res.time * kp * K / T), atol=1e-9)


def test_pid_with_filter_and_setpoint_weights_matches_python_control():
    kp, ki, kd, tf, b, c = 2.0, 3.0, 0.4, 0.05, 0.6, 0.2
    res = _loop(PID(kp, ki, kd, tf, b=b, c=c), TransferFunction(control.tf([K], [T, 1])))
    s = control.tf("s")
    G = K / (T * s + 1)
    Cr = kp * b + ki / s + kd * c * s / (tf * s + 1)     # from the setpoint
    Cy = kp + ki / s + kd * s / (tf * s + 1)             # from the measurement
    closed = control.minreal(Cr * G / (1 + Cy * G), verbose=False)
    _, y = control.step_response(closed, res.time)
    np.testing.assert_allclose(res["plant.y"][:, 0], y, atol=1e-7)


@pytest.mark.parametrize("method,c2d", [("forward", "euler"), ("backward", "backward_diff"), ("tustin", "tustin")])
def test_discrete_pid_is_control_c2d_of_the_continuous_one(method, c2d):
    kp, ki, kd, tf, b, c, ts = 1.5, 2.0, 0.3, 0.05, 0.7, 0.4, 0.01
    pid = PID(kp, ki, kd, tf, b=b, c=c, sample_time=ts, method=method)
    s = control.tf("s")
    Cr = control.c2d(kp * b + ki / s + kd * c * s / (tf * s + 1), ts, method=c2d)
    Cy = control.c2d(kp + ki / s + kd * s / (tf * s + 1), ts, method=c2d)
    rng = np.random.default_rng(1)
    r, y = rng.uniform(-1, 1, 60), rng.uniform(-1, 1, 60)
    x, out = pid.initial_state(), []
    for rk, yk in zip(r, y):
        out.append(pid.compute_outputs(0.0, x, ([rk], [yk]))[0][0])
        x = pid.update(0.0, x, ([rk], [yk]))
    t = np.arange(60) * ts
    expect = control.forced_response(Cr, t, r).outputs - control.forced_response(Cy, t, y).outputs
    np.testing.assert_allclose(out, expect, atol=1e-10)


def _recovery(y, t, r2, t2):
    """First time after t2 from which y stays within 2 % of r2."""
    bad = np.flatnonzero((t >= t2) & (np.abs(y - r2) > 0.02 * abs(r2)))
    return t[bad[-1] + 1] - t2


@pytest.mark.parametrize("anti_windup", ["none", "back-calculation", "clamping"])
def test_anti_windup_recovery_matches_a_hand_written_loop(anti_windup):
    ts, kp, ki, kb, lo, hi = 0.01, 2.0, 4.0, 5.0, -1.0, 1.0
    plant = control.c2d(control.ss(control.tf([K], [T, 1])), ts)
    d = Diagram()
    d.add("ref", Step(2.0, before=3.0, after=0.5))  # 3.0 is out of reach (K u_max = 2): the integral winds up
    d.add("pid", PID(kp, ki, u_min=lo, u_max=hi, anti_windup=anti_windup, kb=kb, sample_time=ts))
    d.add("plant", StateSpace(plant))
    d.connect("ref.y", "pid.r")
    d.connect("plant.y", "pid.y")
    d.connect("pid.u", "plant.u")
    res = simulate(d, 6.0, ts)
    # the same loop by hand: forward-Euler integrator, saturation, anti-windup, the ZOH plant
    a, bb, cc = plant.A[0, 0], plant.B[0, 0], plant.C[0, 0]
    xp, i, ys = 0.0, 0.0, []
    for k in range(len(res.time)):
        t = k * ts
        r = 0.5 if t >= 2.0 - 1e-12 else 3.0
        y = cc * xp
        ys.append(y)
        e = r - y
        v = kp * e + i
        u = min(max(v, lo), hi)
        if anti_windup == "back-calculation":
            i += ts * (ki * e + kb * (u - v))
        elif anti_windup == "clamping" and u != v and ki * e * (v - u) > 0:
            pass
        else:
            i += ts * ki * e
        xp = a * xp + bb * u
    ys = np.array(ys)
    np.testing.assert_allclose(res["plant.y"][:, 0], ys, atol=1e-12)
    assert _recovery(res["plant.y"][:, 0], res.time, 0.5, 2.0) == _recovery(ys, res.time, 0.5, 2.0)


def test_anti_windup_shortens_the_recovery():
    ts = 0.01
    plant = control.c2d(control.ss(control.tf([K], [T, 1])), ts)
    recs = {}
    for aw in ("none", "back-calculation", "clamping"):
        d = Diagram()
        d.add("ref", Step(2.0, before=3.0, after=0.5))  # 3.0 is out of reach: K u_max = 2
        d.add("pid", PID(2.0, 4.0, u_min=-1.0, u_max=1.0, anti_windup=aw, kb=5.0, sample_time=ts))
        d.add("plant", StateSpace(plant))
        d.connect("ref.y", "pid.r"); d.connect("plant.y", "pid.y"); d.connect("pid.u", "plant.u")
        res = simulate(d, 8.0, ts)
        recs[aw] = _recovery(res["plant.y"][:, 0], res.time, 0.5, 2.0)
    assert recs["back-calculation"] < 0.5 * recs["none"] and recs["clamping"] < 0.5 * recs["none"]


def test_continuous_limits_hold_the_command_and_clamping_stops_the_integral():
    pid = PID(1.0, 1.0, u_min=-1.0, u_max=1.0, anti_windup="clamping")
    assert pid.evaluate(x=[5.0], r=[0.0], y=[0.0])["u"][0] == 1.0
    assert pid.eval_derivatives(x=[5.0], r=[1.0], y=[0.0])[0] == 0.0    # pushing further up: stopped
    assert pid.eval_derivatives(x=[5.0], r=[-1.0], y=[0.0])[0] == -1.0  # pulling back: integrates
    bc = PID(1.0, 1.0, u_min=-1.0, u_max=1.0, anti_windup="back-calculation", kb=2.0)
    assert bc.eval_derivatives(x=[5.0], r=[1.0], y=[0.0])[0] == pytest.approx(1.0 + 2.0 * (1.0 - 6.0))


@pytest.mark.parametrize("kw", [{}, {"sample_time": 0.01, "method": "tustin"}, {"sample_time": 0.01, "method": "backward"}])
def test_reset_starts_bumplessly_from_a_given_command(kw):
    pid = PID(2.0, 3.0, 0.5, 0.1, b=0.5, **kw).reset(u=0.7, r=1.0, y=0.4)
    assert pid.evaluate(x=pid.initial_state(), r=[1.0], y=[0.4])["u"][0] == pytest.approx(0.7, abs=1e-12)


def test_a_pure_integral_controller_has_no_direct_feedthrough():
    assert PID(0.0, 1.0).outputs[0].depends_on == ()
    assert PID(0.0, 1.0, sample_time=0.1, method="tustin").outputs[0].depends_on is None


@pytest.mark.parametrize("kw,match", [
    ({"u_min": 1.0, "u_max": 0.0}, r"PID: u_min = 1.0 exceeds u_max = 0.0"),
    ({"anti_windup": "both"}, r"PID: anti_windup = 'both' must be one of \('none', 'back-calculation', 'clamping'\)"),
    ({"method": "rk4", "sample_time": 0.1}, r"PID: method = 'rk4' must be one of"),
])
def test_pid_refuses_bad_options(kw, match):
    with pytest.raises(BlockError, match=match):
        PID(**kw)


@pytest.mark.parametrize("kw,match", [
    ({"tf": 0.0}, r"PID: parameter tf = 0.0 must be > 0.0 s"),
    ({"kb": -1.0}, r"PID: parameter kb = -1.0 must be >= 0.0 1/s"),
    ({"kp": float("nan")}, r"PID: parameter kp = nan must be finite"),
    ({"sample_time": 0.0}, r"PID: parameter sample_time = 0.0 must be > 0.0 s"),
    ({"u_max": "big"}, r"PID: parameter u_max = 'big' must be a real number"),
])
def test_pid_refuses_bad_parameters(kw, match):
    with pytest.raises(ParameterError, match=match):
        PID(**kw)


def test_reset_refuses_a_command_outside_the_limits_or_not_finite():
    with pytest.raises(BlockError, match=r"PID: reset to u = 2.0 outside the limits \[-1, 1\]"):
        PID(u_min=-1.0, u_max=1.0).reset(u=2.0)
    with pytest.raises(ParameterError, match=r"PID: parameter r = nan must be finite"):
        PID().reset(r=float("nan"))
