"""``examples.pendulum_lqr``: an inverted pendulum linearised with ``diagrams.linearize`` about the upright,
an LQR designed with python-control on that model, and the nonlinear pendulum caught from an angle."""

from __future__ import annotations

import control
import numpy as np

from blocks import Gain, Saturation
from blocks.symbolic import PlantBlock

from ...analysis import linearize
from ...graph import Diagram
from ...plots import figure, save
from ..parameters import Param
from ..registry import Scenario, register
from .plants import inverted_pendulum

__all__ = ["open_loop", "design", "closed_loop"]


def open_loop() -> Diagram:
    """The pendulum alone, torque in, state out: what ``linearize`` works on."""
    d = Diagram("inverted pendulum")
    d.add("pendulum", PlantBlock(inverted_pendulum()))
    d.expose_input("tau", "pendulum.tau")
    d.expose_output("x", "pendulum.x")
    return d


def design(p: dict):
    """``(K, sys)``: the LQR gain for ``Q = diag(q_theta, q_omega)``, ``R = r`` on the model that
    :func:`~diagrams.linearize` gives at the upright."""
    sys = linearize(open_loop(), x=[0.0, 0.0], u=[0.0])
    K, _, _ = control.lqr(sys, np.diag([p["q_theta"], p["q_omega"]]), [[p["r"]]])
    return np.asarray(K), sys


def closed_loop(p: dict) -> Diagram:
    """The nonlinear pendulum from ``theta0`` under ``tau = sat(-K x)`` (limits ±``tau_max``)."""
    K, _ = design(p)
    d = Diagram("LQR on the inverted pendulum")
    d.add("pendulum", PlantBlock(inverted_pendulum(), x0=[p["theta0"], 0.0]))
    d.add("lqr", Gain(-K))
    d.add("limit", Saturation(-p["tau_max"], p["tau_max"]))
    d.connect("pendulum.x", "lqr.u", check_units=False)
    d.connect("lqr.y", "limit.u")
    d.connect("limit.y", "pendulum.tau", check_units=False)
    return d


def _build(p):
    return {"LQR": (closed_loop(p), dict(t_end=p["t_end"], dt=p["dt"]))}


def _metrics(p, results):
    K, sys = design(p)
    res = results["LQR"]
    th = res["pendulum.x"][:, 0]
    late = np.flatnonzero(np.abs(th) > 0.02 * abs(p["theta0"]))
    closed = np.linalg.eigvals(sys.A - sys.B @ K)
    return {"variants": {"LQR": {
        "K": K.ravel().tolist(), "open_loop_poles": sorted(np.linalg.eigvals(sys.A).real.tolist()),
        "closed_loop_poles_real": sorted(closed.real.tolist()), "closed_loop_poles_imag": sorted(closed.imag.tolist()),
        "settling_time_s": float(res.time[late[-1] + 1]) if late.size and late[-1] + 1 < len(th) else None,
        "max_torque_N_m": float(np.abs(res["limit.y"][:, 0]).max()),
        "final_angle_rad": float(th[-1])}}}


def _figures(p, results, out):
    res = results["LQR"]
    fig, axes = figure(2, 1, size=(7.5, 5.2), sharex=True)
    top, bottom = axes[0, 0], axes[1, 0]
    top.axhline(0.0, color="k", ls="--", lw=1.2, label="setpoint (upright)")
    top.plot(res.time, res["pendulum.x"][:, 0], lw=1.3, label="angle theta")
    top.set_ylabel("angle from upright [rad]")
    bottom.plot(res.time, res["limit.y"][:, 0], lw=1.1, label="torque")
    bottom.axhline(p["tau_max"], color="C3", ls=":", label="saturation limits")
    bottom.axhline(-p["tau_max"], color="C3", ls=":")
    bottom.set_ylabel("torque [N.m]")
    bottom.set_xlabel("t [s]")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    top.set_title("Inverted pendulum: LQR designed on diagrams.linearize, run on the nonlinear plant")
    return [save(fig, out / "pendulum.png")]


register(Scenario(
    name="examples.pendulum_lqr",
    description="Inverted pendulum: linearised with diagrams.linearize, LQR from python-control, nonlinear run",
    defaults=dict(theta0=Param(0.4, "rad", -1.5, 1.5, doc="initial angle from the upright"),
                  q_theta=Param(10.0, "1/rad2", 0.0, low_open=True, doc="LQR weight on the angle"),
                  q_omega=Param(1.0, "s2/rad2", 0.0, doc="LQR weight on the angular velocity"),
                  r=Param(1.0, "1/(N.m)2", 0.0, low_open=True, doc="LQR weight on the torque"),
                  tau_max=Param(3.0, "N.m", 0.0, low_open=True, doc="torque limit (±)"),
                  t_end=Param(4.0, "s", 0.0, low_open=True, doc="end time"),
                  dt=Param(1e-3, "s", 0.0, low_open=True, doc="master step")),
    build=_build, metrics=_metrics, figures=_figures,
))
