"""The thesis' controllers and closed loops that leave as FMUs (``python -m fmus export NAME``).

Each function returns what :func:`fmus.export_fmu` takes, built with its scenario's default
parameters: a block with equations or a diagram with exposed inputs and outputs. A diagram carries
its scenario's run as its ``experiment`` (start, end, master step): the exported FMU's default
experiment and internal RK4 step are what the model was built and tested with. The names are
registered in :mod:`diagrams.scenarios.fmu_targets`.
"""

from __future__ import annotations

from ...graph import Diagram
from ..registry import get
from .ch2 import build_comparison, follower_controller
from .ch3 import hexagon_diagram
from .ch4 import build_variant, make_controller

__all__ = ["ch2_ffoism_follower", "ch2_closed_loop", "ch3_closed_loop", "ch4_dsm_controller", "ch4_closed_loop"]


def _with_experiment(d: Diagram, p: dict) -> Diagram:
    d.experiment = {"t0": 0.0, "t_end": float(p["t_end"]), "dt": float(p["dt"])}
    return d


def ch2_ffoism_follower() -> Diagram:
    """Chapter 2's follower controller: FormationError (2.6)-(2.15) and the FFOISM torque law (2.31),
    (2.39) of section 2.5.2. Inputs: the leader's pose, velocities and their derivatives, the
    follower's pose and velocities; outputs: the torques tau and the formation error e (2.10)."""
    p = get("thesis.ch2.comparison").params()
    form, law = follower_controller(p, "FFOISM", p["L_d"], p["psi_d"], p["follower_q0"][2])
    d = Diagram("ch2 FFOISM follower controller")
    d.add("form", form)
    d.add("ctrl", law)
    d.connect("form.U_c", "ctrl.U_c")
    d.connect("form.dU_c", "ctrl.dU_c")
    for name in ("q_l", "U_l", "dU_l", "q"):
        d.expose_input(name, f"form.{name}", description=form.input_port(name).description)
    d.expose_input("U", "form.U", "ctrl.U", description=form.input_port("U").description)
    d.expose_output("tau", "ctrl.tau")
    d.expose_output("e", "form.e")
    return _with_experiment(d, p)


def ch2_closed_loop() -> Diagram:
    """Chapter 2's comparison (2.5.2) closed loop with FFOISM: leader, follower controller, robot and
    disturbances (2.40)-(2.41); outputs the follower's pose, its formation error and torques."""
    p = get("thesis.ch2.comparison").params()
    d = build_comparison(p, "FFOISM")
    d.expose_output("q", "f1robot.q")
    d.expose_output("e", "f1form.e")
    d.expose_output("tau", "f1ctrl.tau")
    return _with_experiment(d, p)


def ch3_closed_loop() -> Diagram:
    """Chapter 3's hexagon (3.5) with ADFOFTSMC (3.18)-(3.25) sampled at 1 ms, as the scenario runs it:
    leader, distributed controller (its SOE fractional states and adaptive estimates: 541 discrete
    states), five dynamic robots, the seeded uncertainty of (3.2) (numpy's PCG64 draws by index, in the
    FMU's C; its seed a parameter); outputs their head points z and the controller's commands u."""
    p = get("thesis.ch3.hexagon").params()
    d = hexagon_diagram(p, "ADFOFTSMC")
    d.expose_output("z", "robots.z")
    d.expose_output("u", "ctrl.u")
    return _with_experiment(d, p)


def _ch4_parameters() -> dict:
    return get("thesis.ch4.comparison").params()


def ch4_dsm_controller():
    """Chapter 4's discrete sliding-mode formation controller DSM (4.17) at T = 0.1 s, unlimited
    (section 4.4.2's defaults): inputs the leader's pose and velocities and the follower's pose,
    output the follower's velocity command U."""
    p = _ch4_parameters()
    return make_controller("DSM", p, p["L_d"], p["psi_d"], False, p["dsm_limits"])


def ch4_closed_loop() -> Diagram:
    """Chapter 4's circle (4.4.2) with DSM: leader, DSM (sampled every 0.1 s), kinematic disturbance
    (4.28) and the unicycle follower (4.3); outputs the follower's pose and the command U."""
    p = _ch4_parameters()
    d = build_variant(p, "DSM")
    d.expose_output("q", "follower.q")
    d.expose_output("U", "ctrl.U")
    return _with_experiment(d, p)

