"""``examples.fmu_pid``: the DC motor of ``examples.dc_motor`` exported as an FMU by today's exporter
(:func:`fmus.export_fmu`, into a temporary folder when the scenario is built) and driven by the native
discrete PID, beside the same loop with the native PlantBlock."""

from __future__ import annotations

import atexit
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ...plots import plot_loop
from ..parameters import Param
from ..registry import Scenario, register
from .dc_motor import DEFAULTS, speed_loop, step_metrics
from .plants import dc_motor

__all__ = ["motor_fmu"]


def motor_fmu(fmi_version: str = "2.0", interface: str = "me") -> Path:
    """The DC motor's FMU, built into a fresh temporary folder (removed when the process ends)."""
    from fmus import export_fmu

    folder = Path(tempfile.mkdtemp(prefix="dc_motor_fmu_"))
    atexit.register(shutil.rmtree, folder, True)
    return export_fmu(dc_motor(), folder / "dc_motor.fmu", fmi_version=fmi_version, interfaces=(interface,))


def _build(p):
    from fmus import FmuBlock

    interface = p["interface"]
    fmu = FmuBlock(motor_fmu(p["fmi_version"], interface), interface=interface,
                   **({"step_size": p["dt"]} if interface == "cs" else {}))
    sim = dict(t_end=p["t_end"], dt=p["dt"])
    return {"native plant": (speed_loop(p), sim),
            f"FMU plant (FMI {p['fmi_version']} {interface.upper()})": (speed_loop(p, plant=fmu), sim)}


def _metrics(p, results):
    native, fmu = results.values()
    out = {"variants": {name: step_metrics(res, p) for name, res in results.items()}}
    out["max_speed_difference_rad_s"] = float(np.abs(native["motor.speed"] - fmu["motor.speed"]).max())
    return out


def _figures(p, results, out):
    return [plot_loop(results, "ref.y", "motor.speed", "pid.u", out / "step_response.png", "speed [rad/s]",
                      "armature voltage [V]", limits=(-p["v_max"], p["v_max"]),
                      title="DC motor as an exported FMU under the native discrete PID")]


register(Scenario(
    name="examples.fmu_pid",
    description="An exported DC-motor FMU driven by a native discrete PID, beside the native plant",
    defaults=dict(DEFAULTS, fmi_version=Param("2.0", choices=("2.0", "3.0"), doc="FMI version of the export"),
                  interface=Param("me", choices=("me", "cs"), doc="FMU interface: model exchange or co-simulation")),
    build=_build, metrics=_metrics, figures=_figures,
))
