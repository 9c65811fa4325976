"""``examples.dc_motor``: a DC motor's speed loop under a discrete PID whose command saturates, with and
without anti-windup."""

from __future__ import annotations

import math

import control

from blocks import PID, Step
from blocks.symbolic import PlantBlock

from ...graph import Diagram
from ...plots import plot_loop
from ..parameters import Param
from ..registry import Scenario, register
from .plants import dc_motor

__all__ = ["speed_loop", "step_metrics"]

VARIANTS = {"back-calculation": "back-calculation", "clamping": "clamping", "no anti-windup": "none"}


def speed_loop(p: dict, anti_windup: str = "back-calculation", plant=None) -> Diagram:
    """Setpoint step -> discrete PID (``Ts``, Tustin, limits ±``v_max``, derivative on the measurement
    only: setpoint weight c = 0, no derivative kick) -> motor; ``plant`` replaces the native PlantBlock
    (an FMU of the same equations, say)."""
    d = Diagram(f"DC motor speed loop ({anti_windup})")
    d.add("ref", Step(p["t_step"], after=p["setpoint"], unit="rad/s"))
    d.add("pid", PID(p["kp"], p["ki"], p["kd"], p["tf"], c=0.0, u_min=-p["v_max"], u_max=p["v_max"],
                     anti_windup=anti_windup, kb=p["kb"], sample_time=p["Ts"], method="tustin",
                     input_unit="rad/s", output_unit="V"))
    d.add("motor", plant if plant is not None else PlantBlock(dc_motor()))
    d.connect("ref.y", "pid.r")
    d.connect("motor.speed", "pid.y")
    d.connect("pid.u", "motor.V")
    return d


def step_metrics(res, p) -> dict:
    """Overshoot, rise and settling time (2 % band) of the speed after the step (python-control's
    ``step_info`` on the logged response), and the time the command spends at its limits."""
    after = res.time >= p["t_step"]
    t, y = res.time[after] - p["t_step"], res["motor.speed"][after, 0]
    info = control.step_info(y, T=t, yfinal=p["setpoint"], SettlingTimeThreshold=0.02)
    u = res["pid.u"][:, 0]
    settle = float(info["SettlingTime"])
    return {"overshoot_percent": float(info["Overshoot"]),
            "settling_time_s": settle if math.isfinite(settle) else None,  # None: not settled within the run
            "rise_time_s": float(info["RiseTime"]), "peak_rad_s": float(info["Peak"]),
            "final_error_rad_s": float(p["setpoint"] - y[-1]),
            "saturated_s": float(((abs(u) >= p["v_max"] - 1e-12).sum()) * p["dt"])}


def _build(p):
    sim = dict(t_end=p["t_end"], dt=p["dt"])
    return {name: (speed_loop(p, aw), sim) for name, aw in VARIANTS.items()}


def _metrics(p, results):
    return {"variants": {name: step_metrics(res, p) for name, res in results.items()}}


def _figures(p, results, out):
    return [plot_loop(results, "ref.y", "motor.speed", "pid.u", out / "step_response.png", "speed [rad/s]",
                      "armature voltage [V]", limits=(-p["v_max"], p["v_max"]),
                      title=f"DC motor speed step, discrete PID (Ts = {p['Ts']:g} s), limits ±{p['v_max']:g} V")]


DEFAULTS = dict(
    setpoint=Param(1.0, "rad/s", doc="speed step"), t_step=Param(0.1, "s", 0.0, doc="step time"),
    kp=Param(100.0, "V.s/rad", 0.0, doc="proportional gain"), ki=Param(200.0, "V/rad", 0.0, doc="integral gain"),
    kd=Param(10.0, "V.s2/rad", 0.0, doc="derivative gain"),
    tf=Param(0.01, "s", 0.0, low_open=True, doc="derivative filter time constant"),
    kb=Param(5.0, "1/s", 0.0, doc="back-calculation gain 1/Tt (Tt ~ sqrt(Ti Td) = 0.22 s)"),
    v_max=Param(12.0, "V", 0.0, low_open=True, doc="voltage limit (±)"),
    Ts=Param(0.01, "s", 0.0, low_open=True, doc="controller sample time"),
    t_end=Param(5.0, "s", 0.0, low_open=True, doc="end time"),
    dt=Param(1e-3, "s", 0.0, low_open=True, doc="master step"))

register(Scenario(
    name="examples.dc_motor",
    description="DC-motor speed loop: discrete PID with voltage limits, anti-windup or not (step response)",
    defaults=DEFAULTS, build=_build, metrics=_metrics, figures=_figures,
))
