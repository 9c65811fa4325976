"""``examples.thermostat``: a room heated through a relay with hysteresis; the switchings are state
events the master locates."""

from __future__ import annotations

import math

import numpy as np

from blocks import Constant, Gain, Integrator, Relay, Sum

from ...graph import Diagram
from ...plots import figure, save
from ..parameters import Param
from ..registry import Scenario, register

__all__ = ["thermostat", "closed_form_switches"]


def thermostat(p: dict) -> Diagram:
    """``T' = (T_a - T + K q) / tau``, ``q`` the relay's output: off (heater on, 1) below ``low``, on
    (heater off, 0) above ``high``."""
    d = Diagram("relay thermostat")
    d.add("ambient", Constant(p["T_ambient"], unit="degC"))
    d.add("relay", Relay(on_point=p["high"], off_point=p["low"], on_value=0.0, off_value=1.0, input_unit="degC"))
    d.add("heater", Gain(p["K"]))
    d.add("sum", Sum("+-+"))
    d.add("lag", Gain(1.0 / p["tau"]))
    d.add("room", Integrator(p["T0"]))
    d.connect("ambient.y", "sum.u1", check_units=False)
    d.connect("room.y", "sum.u2")
    d.connect("relay.y", "heater.u")
    d.connect("heater.y", "sum.u3")
    d.connect("sum.y", "lag.u")
    d.connect("lag.y", "room.u")
    d.connect("room.y", "relay.u", check_units=False)
    return d


def closed_form_switches(p: dict, t_end: float) -> list[tuple[float, bool]]:
    """The relay's ``(t, on)`` switchings from the exponential pieces, heater on from ``T0 < high``."""
    out, t, temp, heating = [], 0.0, p["T0"], p["T0"] < p["high"]
    while True:
        target, stop = (p["T_ambient"] + p["K"], p["high"]) if heating else (p["T_ambient"], p["low"])
        t += p["tau"] * math.log((temp - target) / (stop - target))
        if t > t_end:
            return out
        temp, heating = stop, not heating
        out.append((t, not heating))


#: The diagram built last: run_scenario builds, runs, then asks for the metrics, and the relay that ran
#: keeps its located switchings (the logged signals only show them to the master step).
_LAST: dict = {}


def _build(p):
    _LAST["diagram"] = thermostat(p)
    return {"relay": (_LAST["diagram"], dict(t_end=p["t_end"], dt=p["dt"]))}


def _metrics(p, results):
    switches = list(_LAST["diagram"].blocks["relay"].switches)
    exact = closed_form_switches(p, p["t_end"])
    res = results["relay"]
    ons = [t for t, on in switches if on]
    period = float(np.mean(np.diff(ons))) if len(ons) > 1 else None
    temp = res["room.y"][:, 0]
    return {"variants": {"relay": {
        "switchings": len(switches), "switch_times_s": [t for t, _ in switches],
        "max_error_vs_closed_form_s": max((abs(a - b) for (a, _), (b, _) in zip(switches, exact)), default=None),
        "period_s": period, "T_min_after_first_switch_degC": float(temp[res.time > ons[0]].min()) if ons else None,
        "T_max_degC": float(temp.max())}}}


def _figures(p, results, out):
    res = results["relay"]
    fig, axes = figure(2, 1, size=(7.5, 5.0), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    top, bottom = axes[0, 0], axes[1, 0]
    top.plot(res.time, res["room.y"][:, 0], lw=1.3, label="room temperature")
    top.axhline(p["high"], color="C3", ls=":", label="switching points (hysteresis band)")
    top.axhline(p["low"], color="C3", ls=":")
    top.set_ylabel("T [degC]")
    bottom.step(res.time, res["relay.y"][:, 0], where="post", color="C1", label="heater (relay output)")
    bottom.set_ylabel("heater [on/off]")
    bottom.set_xlabel("t [s]")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    top.set_title("Relay thermostat: switchings located as state events")
    return [save(fig, out / "temperature.png")]


register(Scenario(
    name="examples.thermostat",
    description="Relay thermostat: a relay with hysteresis (a hybrid block) heating a room, switchings as events",
    defaults=dict(T_ambient=Param(15.0, "degC", doc="ambient temperature"),
                  K=Param(10.0, "K", 0.0, low_open=True, doc="heater's steady temperature rise"),
                  tau=Param(2.0, "s", 0.0, low_open=True, doc="room time constant"),
                  low=Param(19.0, "degC", doc="switch the heater on below"),
                  high=Param(21.0, "degC", doc="switch the heater off above"),
                  T0=Param(18.0, "degC", doc="initial temperature"),
                  t_end=Param(12.0, "s", 0.0, low_open=True, doc="end time"),
                  dt=Param(1e-2, "s", 0.0, low_open=True, doc="master step")),
    build=_build, metrics=_metrics, figures=_figures,
))
