"""Chapter 4: DSM / DPSM leader-follower formation control (section 4.4).

Two scenarios, each a multi-rate diagram: the leader is a reference-trajectory
block (a virtual leader: its pose and velocities are the path's), the follower
a ``Unicycle`` (d = 0, (4.2)) integrated by RK4 at ``dt``; the formation
controller is a discrete block at ``Ts`` whose command is held (ZOH) and added
to the input disturbance (4.28) before the follower (4.3)::

    leader --q_l,U_l(,dU_l)--> ctrl(Ts) --U--> (+) --> follower --q_f--+
                                  ^          Delta ^                   |
                                  +--------------------------------------+

``thesis.ch4.figure_eight`` (4.4.1): figure-eight leader (4.26), L_d = 0.15 m,
psi_d = 3 pi/2, DPSM with the limits (4.27).

``thesis.ch4.comparison`` (4.4.2): leader on the circle (4.29), L_d = 1 m,
psi_d = 4 pi/3, variants DSM (4.17, unlimited) and DPSM (4.25, limits (4.27)).

Metrics: the error e (4.6) is recomputed from the logged leader and follower
signals at every log point (``log_interval``), E_f (4.30) from it, and the
indices of Table 4.1 are taken of E_f as printed (MSE = (1/T) int E_f^2,
ISE = int E_f^2, ITSE = int t E_f^2, IAE = int |E_f|, ITAE = int t |E_f|,
trapezoidal).  TV_U is the total variation of the commanded [v, w].
"""

from __future__ import annotations

import math

import numpy as np

from blocks import Sum
from blocks.thesis.ch4 import DPSMFormation, DSMFormation, KinematicDisturbance
from blocks.thesis.ch4.error_model import formation_errors
from blocks.thesis.ch4.parameters import DEFAULT_TS, THESIS_GAINS
from blocks.robots.unicycle import Unicycle
from blocks.robots.trajectories import Circle, FigureEight

from ... import metrics as m
from ...graph import Diagram
from ...plots import draw_robot, figure, save
from ..parameters import Param
from ..registry import Scenario, register

__all__ = ["formation_diagram", "build_variant", "make_controller", "error_series", "variant_metrics", "TABLE_4_1"]

INDEX_NAMES = ("MSE", "ISE", "ITSE", "IAE", "ITAE")

#: Table 4.1 (the thesis' "PDSM" is DPSM).
TABLE_4_1 = {
    "DSM": {"MSE": {"E_f": 0.0155}, "ISE": {"E_f": 0.1211}, "ITSE": {"E_f": 0.0279},
            "IAE": {"E_f": 0.2548}, "ITAE": {"E_f": 0.0667}},
    "DPSM": {"MSE": {"E_f": 0.0061}, "ISE": {"E_f": 0.0463}, "ITSE": {"E_f": 0.0068},
             "IAE": {"E_f": 0.1528}, "ITAE": {"E_f": 0.0362}},
}

_GAINS = {k: THESIS_GAINS[k] for k in ("C", "q_s", "eps", "Q", "R")}
#: The horizons size the DPSM's QP (2 Nc unknowns, matrices of 2 Np rows): 50 is a QP of 100 unknowns
#: per sample, already slow; a horizon of 100 000 would be a 75 GiB matrix.
_HORIZONS = dict(Np=Param(THESIS_GAINS["Np"], None, 1, high=50, doc="DPSM prediction horizon (4.25)"),
                 Nc=Param(THESIS_GAINS["Nc"], None, 1, high=50, doc="DPSM control horizon, at most Np (4.25)"))


def _check(p):
    """Values that do not go together (:attr:`~diagrams.scenarios.Scenario.check`)."""
    if p["Nc"] > p["Np"]:
        return f"Nc = {p['Nc']} must not exceed Np = {p['Np']}"
    if p["Ts"] < p["dt"]:
        return f"Ts = {p['Ts']:g} s must be at least the master step dt = {p['dt']:g} s"
    return None

#: 4.4.2's sample time: Table 4.1's readings sweep chose 0.1 s (1 - q_s Ts = 0.4 > 0); the
#: previous default, DEFAULT_TS = 0.05 s, is ``--set Ts=0.05``. 4.4.1 (no table) keeps DEFAULT_TS.
COMPARISON_TS = 0.1

_COMMON = dict(
    Ts=Param(DEFAULT_TS, "s", 0.0, low_open=True, doc="controller sample time (not in the thesis)"),
    dt=Param(1e-3, "s", 0.0, low_open=True, doc="master step of the continuous plant (must divide Ts)"),
    log_interval=Param(0.01, "s", 0.0, low_open=True, doc="logging / metric resolution (must divide Ts)"),
    disturbance_amplitude=Param(0.01, None, 0.0, doc="amplitude of (4.28) (m/s and rad/s)"),
    disturbance_frequency=Param(1.0, "rad/s", doc="frequency of (4.28)"),
    u_max=Param(THESIS_GAINS["u_max"], "[m/s, rad/s]", 0.0, low_open=True, doc="limits (4.27), u_min = -u_max"),
    relinearise=Param(True, doc="A(k) rebuilt at each sample's (v_d, w_d)"),
    discretisation=Param("euler", choices=("euler", "zoh"), doc="(4.13) as printed, or the exact ZOH"),
    equivalent=Param("hold", choices=("hold", "deadbeat"), doc="reading of (4.23)"),
    **_GAINS,
    **_HORIZONS,
)


# ------------------------------------------------------------------ diagrams


def make_controller(kind, p, L_d, psi_d, use_dU, limited):
    kw = dict(use_dU=use_dU, C=p["C"], q_s=p["q_s"], eps=p["eps"], relinearise=p["relinearise"],
              discretisation=p["discretisation"])
    u_max = tuple(p["u_max"]) if limited else None
    if kind == "DSM":
        return DSMFormation(L_d, psi_d, p["Ts"], u_max=u_max, **kw)
    return DPSMFormation(L_d, psi_d, p["Ts"], Np=p["Np"], Nc=p["Nc"], Q=p["Q"], R=p["R"],
                         u_max=u_max, equivalent=p["equivalent"], **kw)


def formation_diagram(leader, controller, q_f0, amplitude=0.01, frequency=1.0, name=None) -> Diagram:
    """leader -> controller (discrete) -> U + Delta (4.28) -> Unicycle follower (4.3)."""
    d = Diagram(name)
    d.add("leader", leader)
    d.add("ctrl", controller)
    d.add("dist", KinematicDisturbance(amplitude, frequency))
    d.add("sum", Sum("++", size=2))
    d.add("follower", Unicycle(q_f0, d=0.0))
    d.connect("leader.q", "ctrl.q_l")
    d.connect("leader.U", "ctrl.U_l")
    if controller.use_dU:
        d.connect("leader.dU", "ctrl.dU_l")
    d.connect("follower.q", "ctrl.q_f")
    d.connect("ctrl.U", "sum.u1")
    d.connect("dist.Delta", "sum.u2")
    d.connect("sum.y", "follower.U")
    return d


def _sim(p):
    return dict(t_end=p["t_end"], dt=p["dt"], log_interval=p["log_interval"])


def _build_eight(p):
    leader = FigureEight(p["a"], p["b"], p["period"])
    ctrl = make_controller("DPSM", p, p["L_d"], p["psi_d"], True, p["limits"])
    d = formation_diagram(leader, ctrl, p["q_f0"], p["disturbance_amplitude"],
                          p["disturbance_frequency"], "4.4.1 figure-eight DPSM")
    return {"DPSM": (d, _sim(p))}


def build_variant(p, kind) -> Diagram:
    """Section 4.4.2's closed loop with controller ``kind`` ("DSM" or "DPSM")."""
    leader = Circle(p["radius"], p["circle_omega"], p["center"], p["phase"])
    limited = p["dpsm_limits"] if kind == "DPSM" else p["dsm_limits"]
    ctrl = make_controller(kind, p, p["L_d"], p["psi_d"], False, limited)
    return formation_diagram(leader, ctrl, p["q_f0"], p["disturbance_amplitude"], p["disturbance_frequency"],
                             f"4.4.2 circle {kind}")


def _build_comparison(p):
    return {kind: (build_variant(p, kind), _sim(p)) for kind in p["variants"]}


# ------------------------------------------------------------------- metrics


def error_series(res, p):
    """Formation error e (4.6) at every logged time, from the logged leader and
    follower signals (not the controller's held sample); shape (N, 3)."""
    return formation_errors(res["leader.q"], res["leader.U"], res["follower.q"], p["L_d"], p["psi_d"])


def variant_metrics(res, p):
    e = error_series(res, p)
    E_f = (e**2).sum(axis=1)
    idx = m.indices(res.time, E_f, INDEX_NAMES)
    U = res["ctrl.U"]
    tail = res.time >= res.time[-1] - p.get("final_window", 5.0)
    return {
        **{k: {"E_f": float(v[0])} for k, v in idx.items()},
        "TV_U": [float(v) for v in m.total_variation(U)],
        "TV_U_second_half": [float(v) for v in m.total_variation(U[res.time >= res.time[-1] / 2])],
        "final_error": float(E_f[-1]),
        "final_e": [float(v) for v in e[-1]],
        "max_E_f_last_window": float(E_f[tail].max()),
        "U_max_abs": [float(v) for v in np.abs(U).max(axis=0)],
    }


def _metrics(p, results):
    return {"variants": {k: variant_metrics(r, p) for k, r in results.items()}}


# ------------------------------------------------------------------- figures


def _trajectory(ax, res, p, title, n_robots=6):
    ql, qf = res["leader.q"], res["follower.q"]
    ax.plot(ql[:, 0], ql[:, 1], "C0-", lw=1.0, label="leader")
    ax.plot(qf[:, 0], qf[:, 1], "C3--", lw=1.0, label="follower")
    size = 0.06 if p["L_d"] < 0.5 else 0.12
    for i in np.linspace(0, len(res.time) - 1, n_robots).astype(int):
        draw_robot(ax, ql[i], size, "C0")
        draw_robot(ax, qf[i], size, "C3")
        ax.plot([ql[i, 0], qf[i, 0]], [ql[i, 1], qf[i, 1]], "k:", lw=0.6)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)


def _errors(axes, res, p, label=None):
    e = error_series(res, p)
    for i, name in enumerate(("x_e [m]", "y_e [m]", "theta_e [rad]")):
        axes[i].plot(res.time, e[:, i], lw=1.0, label=label)
        axes[i].set_ylabel(name)
        axes[i].grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")


def _velocities(axes, res, p, limited, label=None):
    U = res["ctrl.U"]
    for i, name in enumerate(("v [m/s]", "w [rad/s]")):
        axes[i].step(res.time, U[:, i], where="post", lw=1.0, label=label)
        if limited:
            for s in (1, -1):
                axes[i].axhline(s * p["u_max"][i], color="k", ls=":", lw=0.8)
        axes[i].set_ylabel(name)
        axes[i].grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")


def _figures_eight(p, results, out):
    res = results["DPSM"]
    paths = []
    fig, ax = figure(1, 1, size=(6.5, 4.5))
    _trajectory(ax[0, 0], res, p, "Fig. 4.2: leader-follower formation, DPSM")
    paths.append(save(fig, out / "fig4_2_trajectory.png"))
    fig, ax = figure(3, 1, size=(7, 6), sharex=True)
    _errors(ax[:, 0], res, p)
    ax[0, 0].set_title("Fig. 4.3: formation tracking error, DPSM", fontsize=9)
    paths.append(save(fig, out / "fig4_3_errors.png"))
    fig, ax = figure(2, 1, size=(7, 4.5), sharex=True)
    _velocities(ax[:, 0], res, p, p["limits"])
    ax[0, 0].set_title("Fig. 4.4: follower velocity commands, DPSM", fontsize=9)
    paths.append(save(fig, out / "fig4_4_velocities.png"))
    return paths


def _figures_comparison(p, results, out):
    paths = []
    kinds = list(results)
    fig, ax = figure(1, len(kinds), size=(5.5 * len(kinds), 4.5))
    for j, k in enumerate(kinds):
        _trajectory(ax[0, j], results[k], p, f"Fig. 4.5: formation, {k}")
    paths.append(save(fig, out / "fig4_5_trajectories.png"))
    fig, ax = figure(3, len(kinds), size=(5.5 * len(kinds), 6), sharex=True)
    for j, k in enumerate(kinds):
        _errors(ax[:, j], results[k], p)
        ax[0, j].set_title(f"Fig. 4.6: tracking error, {k}", fontsize=9)
    paths.append(save(fig, out / "fig4_6_errors.png"))
    fig, ax = figure(2, len(kinds), size=(5.5 * len(kinds), 4.5), sharex=True)
    for j, k in enumerate(kinds):
        limited = p["dpsm_limits"] if k == "DPSM" else p["dsm_limits"]
        _velocities(ax[:, j], results[k], p, limited)
        ax[0, j].set_title(f"Fig. 4.7: velocity commands, {k}", fontsize=9)
    paths.append(save(fig, out / "fig4_7_velocities.png"))
    return paths


# ------------------------------------------------------------------ registry

_READINGS_COMMON = {
    "leader": "a virtual leader: the reference-trajectory block's pose, velocities (and "
              "accelerations) are the leader's; only the follower is disturbed (4.3).",
    "Ts": f"not given in the thesis; Ts = DEFAULT_TS = {DEFAULT_TS} s (1 - q_s Ts = 0.7 > 0); "
          "plant integrated by RK4 at dt = 1 ms, command held between samples.",
    "gains": "THESIS_GAINS: q_s = diag(3, 6), Q = diag(5, 5) per step (printed flat 2x2), "
             "eps = R = 1e-3 I, Np = 4, Nc = 3, C as printed; readings of (4.16), (4.23), "
             "(4.25) as in blocks/predictive.py.",
    "linearisation": "A(k) rebuilt at every sample's (v_d, w_d) (relinearise=True), Euler (4.13).",
    "metrics": "e (4.6) recomputed from the logged poses every log_interval; indices of E_f "
               "(4.30) exactly as printed (MSE = ISE/T, trapezoidal integrals over [0, t_end]).",
    "disturbance": "(4.28) Delta = 0.01 [sin t, cos t] added to the held command (4.3).",
}

register(Scenario(
    name="thesis.ch4.figure_eight",
    description="4.4.1: DPSM leader-follower formation on the figure-eight (4.26), limits (4.27)",
    defaults=dict(
        **_COMMON,
        t_end=50.0,             # one period of (4.26) (the thesis gives no duration)
        a=1.5, b=0.5, period=50.0,   # (4.26)
        L_d=0.15, psi_d=3 * math.pi / 2,
        q_f0=(0.25, 1.5, -math.pi / 4),
        limits=True,
        final_window=5.0,
    ),
    build=_build_eight, metrics=_metrics, figures=_figures_eight, check=_check,
    readings={
        **_READINGS_COMMON,
        "initial leader pose": "q_l(0) = [0, 0, pi/4] is printed, but (4.26) starts at (0, 0) "
                               "heading atan2(1, 1.5) = 0.588 rad; the path's heading is used.",
        "t_end": "one period of (4.26), 50 s.",
        "title": "4.4.1 is titled DSM but simulates DPSM (4.25); DPSM with limits is run.",
    },
))

register(Scenario(
    name="thesis.ch4.comparison",
    description="4.4.2: DSM vs DPSM formation on the circle (4.29), Table 4.1",
    defaults=dict(
        _COMMON,
        # chosen by the readings sweep of Table 4.1 (diagrams/scenarios/readings.py); was DEFAULT_TS = 0.05
        Ts=Param(COMPARISON_TS, "s", 0.0, low_open=True,
                 doc="controller sample time (not in the thesis; chosen by Table 4.1's readings sweep)"),
        t_end=50.0,             # one lap of (4.29) at 2 pi/50 rad/s
        radius=1.0, center=(-1.0, 0.0), phase=0.0,
        circle_omega=2 * math.pi / 50,   # (4.29); the text's "v = w = 1" would be 1.0
        L_d=1.0, psi_d=4 * math.pi / 3,
        q_f0=(1.2, -1.1, math.pi / 4),
        variants=Param(("DSM", "DPSM"), choices=("DSM", "DPSM"), doc="laws to run"),
        dpsm_limits=True,       # (4.27) applies to DPSM
        dsm_limits=False,       # the thesis limits only the DPSM
        final_window=5.0,
    ),
    build=_build_comparison, metrics=_metrics, figures=_figures_comparison, check=_check,
    thesis=TABLE_4_1,
    readings={
        **_READINGS_COMMON,
        "circle speed": "(4.29) runs at 2 pi/50 rad/s (v_l = 0.126 m/s); the text's v = w = 1 "
                        "is the same circle 8x faster and needs ~1.9 m/s from the follower, far "
                        "above the 0.4 m/s of (4.27); circle_omega = 2 pi/50 is used.",
        "initial leader pose": "q_l(0) = [0, 0, pi/2] is the start of (4.29): consistent.",
        "limits": "DPSM with (4.27) (daqp box QP, commands never outside); DSM unlimited.",
        "Ts": f"not given; {COMPARISON_TS} s, chosen by Table 4.1's readings sweep (0.02, 0.05, 0.1 s: "
              "no sound reading reproduces DPSM < DSM; 0.1 s is the closest to the figures); "
              f"the previous {DEFAULT_TS} s is --set Ts={DEFAULT_TS}.",
        "t_end": "one lap, 50 s. Table 4.1's MSE/ISE ratio implies T of about 7.7 s; with "
                 "t_end = 50 the MSE column is not comparable (ISE, ITSE, IAE, ITAE are, since "
                 "E_f has decayed long before).",
    },
))
