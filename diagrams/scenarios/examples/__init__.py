"""Example scenarios built from the basic blocks (not from the thesis).

This module registers ``examples.pid_msd``; the control toolbox's worked examples are modules of
this package, each registering one scenario (listed in :mod:`diagrams.scenarios.index`):
:mod:`.dc_motor`, :mod:`.thermostat`, :mod:`.pendulum_lqr`, :mod:`.fmu_pid`, on the plants of
:mod:`.plants`.
"""

from __future__ import annotations

import control

from blocks import StateSpace, Step, Sum, TransferFunction

from ... import metrics as m
from ...graph import Diagram
from ...plots import plot_signals
from ..parameters import Param
from ..registry import Scenario, register

__all__ = ["pid_mass_spring_damper"]


def pid_mass_spring_damper(p: dict) -> Diagram:
    """Unit step on a mass-spring-damper ``m x'' + c x' + k x = F`` under a PID with derivative filter.

    ``C(s) = Kp + Ki/s + Kd s/(tau s + 1)``.
    """
    d = Diagram("PID on a mass-spring-damper")
    d.add("ref", Step(t_step=p["t_step"], after=p["setpoint"], unit="m"))
    d.add("err", Sum("+-"))
    pid = control.tf([p["kp"]], [1]) + control.tf([p["ki"]], [1, 0]) + control.tf([p["kd"], 0], [p["tau"], 1])
    d.add("pid", TransferFunction(pid, input_unit="m", output_unit="N"))
    plant = control.tf2ss(control.tf([1.0], [p["mass"], p["damping"], p["stiffness"]]))
    d.add("plant", StateSpace(plant, input_unit="N", output_unit="m"))
    d.connect("ref.y", "err.u1")
    d.connect("plant.y", "err.u2")
    d.connect("err.y", "pid.u")
    d.connect("pid.y", "plant.u")
    return d


def _build(p):
    sim = dict(t_end=p["t_end"], dt=p["dt"])
    return {"PID": (pid_mass_spring_damper(p), sim)}


def _metrics(p, results):
    res = results["PID"]
    e = res["err.y"]
    y = res["plant.y"][:, 0]
    idx = m.indices(res.time, e, ("IAE", "ITAE", "ISE", "ITSE"))
    return {"variants": {"PID": {
        **{k: {"e": float(v[0])} for k, v in idx.items()},
        "overshoot_percent": float(100 * (y.max() - p["setpoint"]) / p["setpoint"]),
        "final_error": float(e[-1, 0]),
    }}}


def _figures(p, results, out):
    return [plot_signals(results, "plant.y", out / "position.png", ["x [m]"], "Step response"),
            plot_signals(results, "pid.y", out / "force.png", ["F [N]"], "Control force")]


register(Scenario(
    name="examples.pid_msd",
    description="PID position control of a mass-spring-damper (unit step)",
    defaults=dict(mass=Param(1.0, "kg", 0.0, low_open=True, doc="mass m"),
                  damping=Param(0.5, "N.s/m", 0.0, doc="damping c"),
                  stiffness=Param(2.0, "N/m", 0.0, doc="stiffness k"),
                  kp=Param(20.0, "N/m", 0.0, doc="proportional gain Kp"),
                  ki=Param(10.0, "N/(m.s)", 0.0, doc="integral gain Ki"),
                  kd=Param(4.0, "N.s/m", 0.0, doc="derivative gain Kd"),
                  tau=Param(0.05, "s", 0.0, low_open=True, doc="derivative filter time constant"),
                  setpoint=Param(1.0, "m", doc="step height"), t_step=Param(0.0, "s", 0.0, doc="step time"),
                  t_end=Param(10.0, "s", 0.0, low_open=True, doc="end time"),
                  dt=Param(1e-3, "s", 0.0, low_open=True, doc="master step")),
    build=_build, metrics=_metrics, figures=_figures,
))
