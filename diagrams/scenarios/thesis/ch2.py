"""Chapter 2 simulations (2.5): leader-follower formation under the FOISM family of torque laws.

Scenarios:

* ``thesis.ch2.triangle``  (2.5.1) leader on the sinusoid (2.42), two FFOISM
  followers at psi_d = 4 pi/3 and 2 pi/3, L_d = 1 m.  Figures 2.5-2.8.
* ``thesis.ch2.comparison`` (2.5.2) leader on the circle v = w = 1 from
  q_l = [1, 0, pi/2], follower from [2.5, -0.75, pi/2], L_d = 2 m,
  psi_d = 4 pi/3; variants ISM / ISMC / FISM / FFOISM under (2.40)-(2.41).
  Table 2.2 and figures 2.9-2.14.  Monte-Carlo: ``seed`` (default None = the
  thesis' nominal run) set to an integer scales the simulated robot's mass m
  and inertia I (not the torque law's nominal model) each by a factor drawn
  uniformly in [1 - uncertainty, 1 + uncertainty] (``uncertainty`` = 0.1) by
  ``numpy.random.default_rng(seed)``, the same draw for every variant; the
  metrics then hold the drawn values as ``plant``.

Per follower the diagram is: leader reference -> FormationError (2.6)-(2.15)
-> IntegralSlidingTorque (2.31) -> PlantBlock(differential_drive()) with the
disturbance blocks (2.40), (2.41) on its tau_d and Delta_H inputs; the plant's
q and U feed back into the formation block and the torque law.

Readings (all are entries of ``defaults``; see also ``READINGS``):

* The leader is the ideal reference itself (Circle / Sinusoid block: tangent
  heading, d = 0 kinematics), so ``d_leader = 0`` in (2.6); ``d = 0.1`` is the
  followers' look-ahead.
* 2.5.1: the followers' printed x0 = +6.0 is read as -6.0 (beside the leader
  at -6.0); ``follower_x0`` sets it (6.0 for the literal text).
* The switching gain K = diag(k1, k2) = diag(10, 2) reuses the kinematic
  gains, as printed ("for both control laws").  ISMC's tanh has boundary
  layer 1 (k tanh(S) as printed).  The fuzzy ranges (s_max) and peak gains
  are not given: parameters ``fuzzy_s_max`` (0.1) and ``fuzzy_peak`` (= 2 K,
  chosen by Table 2.2's readings sweep, ``diagrams/scenarios/readings.py``;
  the previous default, = K, is ``--set fuzzy_peak=[10.0,2.0]``).  The
  triangle (2.5.1) uses the same fuzzy scheduler.
* The followers start at rest (U0 = [0, 0]; not given); theta_j^d(0) = theta_j(0).
* tau_d enters through B_bar (the plant's default); ``disturbance="acceleration"``
  adds it to dU/dt as (2.29)-(2.30) write it.
* Simulation time 20 s (not given), dt = 1 ms, RK4.
"""

from __future__ import annotations

import math

import numpy as np

from blocks.thesis.ch2.disturbances import ParametricUncertainty, SinusoidalTorque
from blocks.thesis.ch2.formation import FormationError
from blocks.symbolic import PlantBlock
from blocks.robots.models import differential_drive
from blocks.thesis.ch2.sliding import VARIANTS, torque_law
from blocks import Constant
from blocks.robots.trajectories import Circle, Sinusoid
from blocks.units import ACCELERATION

from ... import metrics as m
from ...graph import Diagram
from ...plots import draw_robot, figure, plot_signals, save
from ..parameters import Param
from ..registry import Scenario, register

__all__ = ["follower_subsystem", "build_comparison", "build_triangle", "plant_mass_inertia", "TABLE_2_2",
           "READINGS"]

PI = math.pi

TABLE_2_2 = {
    "ISM": {"IAE": {"x_e": 0.1818, "y_e": 0.1515, "theta_e": 0.9218},
            "ITAE": {"x_e": 0.1806, "y_e": 0.1069, "theta_e": 0.8869}},
    "ISMC": {"IAE": {"x_e": 0.1676, "y_e": 0.1490, "theta_e": 0.8662},
             "ITAE": {"x_e": 0.1468, "y_e": 0.0987, "theta_e": 0.8094}},
    "FISM": {"IAE": {"x_e": 0.1459, "y_e": 0.1425, "theta_e": 0.7090},
             "ITAE": {"x_e": 0.1193, "y_e": 0.0895, "theta_e": 0.5649}},
    "FFOISM": {"IAE": {"x_e": 0.1261, "y_e": 0.1384, "theta_e": 0.6495},
               "ITAE": {"x_e": 0.0322, "y_e": 0.0677, "theta_e": 0.2825}},
}

READINGS = {
    "leader": "ideal reference (Circle/Sinusoid block, tangent heading, d = 0 kinematics); d_leader = 0 in (2.6)",
    "eq_2_6": "theta_i (not theta_i^d) inside the cosine/sine of (2.6); theta_j^d integrated from (2.12)",
    "eq_2_11": "error dynamics re-derived from (2.10): y-row -w_j x_e - d w_j, L_d terms carry w_i",
    "eq_2_35": "V1' = -k1 x_e^2 - k2 y_e^2 - (k3^2/k2) theta_e^2 (printed -k3 theta_e^2)",
    "dU_c": "analytic: chain rule on (2.15) with the error dynamics at the actual follower velocities",
    "K": "switching gain K = diag(k1, k2) = diag(10, 2) reuses the kinematic gains as printed",
    "ISMC": "k tanh(S / phi) with boundary layer phi = 1 (k tanh(S) as printed)",
    "fuzzy": "Table 2.1 with evenly spaced triangles on [-s_max, s_max], output peaks (0,1/3,2/3,1) x fuzzy_peak "
             "(= fuzzy_peak sat(|S|/s_max)); s_max = 0.1, fuzzy_peak = 2 K (not given in the text; chosen by "
             "Table 2.2's readings sweep among 1, 2, 3 K and s_max 0.1, 0.5, 1; previously fuzzy_peak = K)",
    "fractional": "D^-0.2 by the SOE kernel as continuous states, modes faster than 1000 1/s quasi-static",
    "follower_U0": "followers start at rest, U0 = [0, 0] (not given)",
    "tau_d": "enters through B_bar as in (2.3)-(2.4) (plant default 'torque')",
    "triangle_x0": "followers' printed x0 = +6.0 read as -6.0 (parameter follower_x0)",
    "t_end": "20 s (not given)",
}

_COMMON = dict(k1=Param(10.0, "1/s", 0.0, doc="backstepping gain k1 (2.13)"),
               k2=Param(2.0, "1/m", 0.0, doc="backstepping gain k2 (2.13)"),
               k3=Param(5.0, "1/s", 0.0, doc="backstepping gain k3 (2.13)"),
               d=Param(0.1, "m", 0.0, low_open=True, doc="look-ahead distance d of the followers (2.1)"),
               d_leader=Param(0.0, "m", 0.0, doc="look-ahead distance of the leader"),
               lam=Param(5e-2, None, 0.0, doc="integral gain lambda of the sliding surface (2.20)"),
               m=Param(4.0, "kg", 0.0, low_open=True, doc="robot mass (2.5)"),
               I=Param(3.7, "kg.m2", 0.0, low_open=True, doc="robot inertia (2.5)"),
               R=Param(0.15, "m", 0.0, low_open=True, doc="half of the robot width (2.5)"),
               r=Param(0.03, "m", 0.0, low_open=True, doc="wheel radius (2.5)"),
               K=Param([10.0, 2.0], None, 0.0, doc="switching gains K (2.27)"),
               boundary_layer=Param([1.0, 1.0], None, 0.0, low_open=True, doc="ISMC boundary layer phi"),
               fuzzy_s_max=Param([0.1, 0.1], None, 0.0, low_open=True, doc="fuzzy input range s_max (Table 2.1)"),
               fuzzy_peak=Param([20.0, 4.0], None, 0.0,
                                doc="fuzzy output peak gain c_B (Table 2.1; 2 K, chosen by the readings sweep; was K)"),
               follower_U0=Param([0.0, 0.0], "[m/s, rad/s]", doc="followers' initial velocities"),
               disturbance=Param("torque", choices=("torque", "acceleration"), doc="how tau_d enters (2.4) or (2.30)"),
               tau_d_amplitude=Param(0.1, "N.m", 0.0, doc="disturbance amplitude (2.40)"),
               tau_d_omega=Param(2.0, "rad/s", doc="disturbance frequency (2.40)"),
               delta_H_scale=Param(1.0, None, 0.0, doc="scale of Delta_H (2.41)"),
               s_fast=Param(1000.0, "1/s", 0.0, low_open=True, doc="fastest pole of the SOE fractional integral"),
               t_end=Param(20.0, "s", 0.0, low_open=True, doc="end time"),
               dt=Param(1e-3, "s", 0.0, low_open=True, doc="master step (RK4)"),
               log_interval=Param(1e-2, "s", 0.0, low_open=True, doc="logging interval"))


def plant_mass_inertia(p: dict) -> tuple:
    """The simulated robot's (m, I): nominal, or drawn from ``p["seed"]`` (see the module docstring)."""
    if p.get("seed") is None:
        return p["m"], p["I"]
    f = np.random.default_rng(p["seed"]).uniform(1 - p["uncertainty"], 1 + p["uncertainty"], 2)
    return p["m"] * float(f[0]), p["I"] * float(f[1])


def follower_controller(p: dict, variant: str, L_d: float, psi_d: float, theta_d0: float) -> tuple:
    """A follower's controller: its FormationError (2.6)-(2.15) and its torque law (2.31) of ``variant``."""
    form = FormationError(L_d=L_d, psi_d=psi_d, k1=p["k1"], k2=p["k2"], k3=p["k3"], d=p["d"],
                          d_leader=p["d_leader"], theta_d0=theta_d0)
    law = torque_law(variant, K=p["K"], lam=p["lam"], boundary_layer=p["boundary_layer"],
                     fuzzy_s_max=p["fuzzy_s_max"], fuzzy_peak=p["fuzzy_peak"], m=p["m"], I=p["I"], R=p["R"],
                     r=p["r"], d=p["d"], s_fast=p["s_fast"],
                     **({"alpha": p["alpha_ffoism"]} if variant == "FFOISM" else {}))
    return form, law


def follower_subsystem(d: Diagram, prefix: str, p: dict, variant: str, L_d: float, psi_d: float,
                       q0, leader: str | None, leader_dU: str | None) -> None:
    """Add follower ``prefix``'s blocks (formation, torque law, plant, disturbances) to ``d``; with
    ``leader`` None the leader's q, U and dU are the diagram's exposed inputs q_l, U_l, dU_l."""
    form, law = follower_controller(p, variant, L_d, psi_d, q0[2])
    d.add(f"{prefix}form", form)
    d.add(f"{prefix}ctrl", law)
    mass, inertia = plant_mass_inertia(p)
    plant = d.add(f"{prefix}robot", PlantBlock(differential_drive(m=mass, I=inertia, R=p["R"], r=p["r"], d=p["d"],
                                                                  disturbance=p["disturbance"]),
                                               x0=[*q0, *p["follower_U0"]]))
    d.add(f"{prefix}taud", SinusoidalTorque(p["tau_d_amplitude"], p["tau_d_omega"],
                                            unit=plant.input_port("tau_d").unit))
    d.add(f"{prefix}dH", ParametricUncertainty(scale=p["delta_H_scale"]))
    if leader is None:
        for port in ("q_l", "U_l", "dU_l"):
            d.expose_input(port, f"{prefix}form.{port}")
    else:
        d.connect(f"{leader}.q", f"{prefix}form.q_l")
        d.connect(f"{leader}.U", f"{prefix}form.U_l")
        d.connect(leader_dU, f"{prefix}form.dU_l")
    d.connect(f"{prefix}robot.q", f"{prefix}form.q")
    d.connect(f"{prefix}robot.U", f"{prefix}form.U")
    d.connect(f"{prefix}robot.U", f"{prefix}ctrl.U")
    d.connect(f"{prefix}form.U_c", f"{prefix}ctrl.U_c")
    d.connect(f"{prefix}form.dU_c", f"{prefix}ctrl.dU_c")
    d.connect(f"{prefix}ctrl.tau", f"{prefix}robot.tau")
    d.connect(f"{prefix}taud.tau_d", f"{prefix}robot.tau_d")
    d.connect(f"{prefix}dH.Delta_H", f"{prefix}robot.Delta_H", check_units=False)


def comparison_leader(p: dict) -> Circle:
    """2.5.2's leader: the circle v = w = 1 through q_l(0)."""
    r = math.hypot(*p["leader_q0"][:2])
    phase = math.atan2(p["leader_q0"][1], p["leader_q0"][0])
    return Circle(radius=p["leader_v"] / p["leader_w"], omega=p["leader_w"],
                  center=(p["leader_q0"][0] - r * math.cos(phase), p["leader_q0"][1] - r * math.sin(phase)),
                  phase=phase)


def build_comparison(p: dict, variant: str) -> Diagram:
    d = Diagram(f"ch2 comparison {variant}")
    d.add("leader", comparison_leader(p))
    d.add("leader_dU", Constant([0.0, 0.0], unit=ACCELERATION))
    follower_subsystem(d, "f1", p, variant, p["L_d"], p["psi_d"], p["follower_q0"], "leader", "leader_dU.y")
    return d


def build_triangle(p: dict) -> Diagram:
    d = Diagram("ch2 triangle")
    d.add("leader", Sinusoid(x0=p["leader_x0"], vx=2.0, amplitude=2.0, omega=1.0))
    for i, (psi, y0) in enumerate(zip(p["psi_d"], p["follower_y0"]), start=1):
        q0 = [p["follower_x0"], y0, p["follower_theta0"]]
        follower_subsystem(d, f"f{i}", p, p["variant"], p["L_d"], psi, q0, "leader", "leader.dU")
    return d


def _sim(p):
    return dict(t_end=p["t_end"], dt=p["dt"], log_interval=p["log_interval"])


def _build_comparison(p):
    return {v: (build_comparison(p, v), _sim(p)) for v in p["variants"]}


def _build_triangle(p):
    return {"FFOISM": (build_triangle(p), _sim(p))}


def follower_metrics(res, prefix="f1") -> dict:
    t, e = res.time, res[f"{prefix}form.e"]
    idx = m.indices(t, e, ("IAE", "ITAE"))
    names = ("x_e", "y_e", "theta_e")
    return {**{k: {n: float(v[i]) for i, n in enumerate(names)} for k, v in idx.items()},
            "TV_tau": [float(v) for v in m.total_variation(res[f"{prefix}ctrl.tau"])],
            "final_error": {n: float(e[-1, i]) for i, n in enumerate(names)},
            "max_abs_tau": float(np.abs(res[f"{prefix}ctrl.tau"]).max())}


def _metrics_comparison(p, results):
    out = {"variants": {v: follower_metrics(res) for v, res in results.items()}}
    if p["seed"] is not None:
        out["plant"] = dict(zip(("m", "I"), plant_mass_inertia(p)))
    return out


def _metrics_triangle(p, results):
    res = results["FFOISM"]
    return {"variants": {f"follower{i}": follower_metrics(res, f"f{i}") for i in (1, 2)}}


def _trajectory_figure(results, prefixes, path, title, n_outlines=5):
    fig, axes = figure(1, 1, size=(7.0, 5.5))
    ax = axes[0, 0]
    first = next(iter(results.values()))
    ql = first["leader.q"]
    ax.plot(ql[:, 0], ql[:, 1], "k-", lw=1.2, label="leader")
    idx = np.linspace(0, len(first.time) - 1, n_outlines).astype(int)
    for i in idx:
        draw_robot(ax, ql[i], size=0.2, color="k")
    for ci, (vname, res) in enumerate(results.items()):
        for pi_, pre in enumerate(prefixes):
            q = res[f"{pre}robot.q"]
            col = f"C{ci + pi_}"
            lab = vname if len(results) > 1 else f"follower {pi_ + 1}"
            ax.plot(q[:, 0], q[:, 1], "-", color=col, lw=1.0, label=lab)
            for i in idx:
                draw_robot(ax, q[i], size=0.2, color=col)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.legend(fontsize=8)
    return save(fig, path)


def _figures_comparison(p, results, out):
    return [_trajectory_figure(results, ["f1"], out / "fig2_9_trajectories.png", "Formation on the circle"),
            plot_signals(results, "f1form.e", out / "fig2_10_12_errors.png", ["x_e [m]", "y_e [m]", "theta_e [rad]"],
                         "Formation tracking errors"),
            plot_signals(results, "f1ctrl.tau", out / "fig2_13_torques.png", ["tau_l [N.m]", "tau_r [N.m]"],
                         "Wheel torques"),
            plot_signals(results, "f1robot.U", out / "fig2_14_velocities.png", ["v [m/s]", "w [rad/s]"],
                         "Follower velocities")]


def _figures_triangle(p, results, out):
    paths = [_trajectory_figure(results, ["f1", "f2"], out / "fig2_5_trajectories.png",
                                "Triangular formation on the sinusoid")]
    res = results["FFOISM"]
    for sig, name, labels, title in (("form.e", "fig2_6_errors", ["x_e [m]", "y_e [m]", "theta_e [rad]"], "errors"),
                                     ("ctrl.tau", "fig2_7_torques", ["tau_l [N.m]", "tau_r [N.m]"], "torques"),
                                     ("robot.U", "fig2_8_velocities", ["v [m/s]", "w [rad/s]"], "velocities")):
        for i in (1, 2):
            paths.append(plot_signals({f"follower {i}": res}, f"f{i}{sig}", out / f"{name}_f{i}.png", labels,
                                      f"Follower {i} {title}"))
    return paths


COMPARISON_DEFAULTS = dict(_COMMON, variants=Param(list(VARIANTS), choices=tuple(VARIANTS), doc="laws to run"),
                           alpha_ffoism=0.2,
                           leader_q0=[1.0, 0.0, PI / 2], leader_v=1.0, leader_w=1.0,
                           follower_q0=[2.5, -0.75, PI / 2], L_d=2.0, psi_d=4 * PI / 3,
                           seed=None, uncertainty=0.1)

TRIANGLE_DEFAULTS = dict(_COMMON, variant=Param("FFOISM", choices=tuple(VARIANTS), doc="the followers' law"),
                         alpha_ffoism=0.2, leader_x0=-6.0,
                         follower_x0=-6.0, follower_y0=[-1.0, 1.0], follower_theta0=PI / 4,
                         L_d=1.0, psi_d=[4 * PI / 3, 2 * PI / 3])

register(Scenario(
    name="thesis.ch2.comparison",
    description="Thesis 2.5.2: ISM / ISMC / FISM / FFOISM follower on a circle under (2.40)-(2.41); Table 2.2",
    defaults=COMPARISON_DEFAULTS, build=_build_comparison, metrics=_metrics_comparison,
    figures=_figures_comparison,
    thesis=TABLE_2_2, readings=READINGS,
))

register(Scenario(
    name="thesis.ch2.triangle",
    description="Thesis 2.5.1: triangular formation of two FFOISM followers on the sinusoid (2.42)",
    defaults=TRIANGLE_DEFAULTS, build=_build_triangle, metrics=_metrics_triangle, figures=_figures_triangle,
    readings={k: READINGS[k] for k in READINGS if k != "t_end"} | {"t_end": "20 s (not given)"},
))
