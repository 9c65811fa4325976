"""Thesis chapter 3: distributed formation control (SOCA, DSMC, ADFOFTSMC).

``thesis.ch3.hexagon``: section 3.4 - five followers on the graph of Fig. 3.1,
the hexagon offsets, the sinusoidal leader, dynamic robots (3.2) driven through
(3.8), uncertainty in (3.2) uniform on [-0.025, 0.025] (seeded); the three laws
as variants; Table 3.1's indices of E(t) (3.33).

``thesis.ch3.scale``: the same loop on a ring or a random spanning tree of
``n`` followers (``--set n=200``).
"""

from __future__ import annotations

import numpy as np

from blocks import BlockError, Constant, UniformNoise
from blocks.robots.parameters import RobotParameters
from blocks.thesis.ch3 import (CONTROLLERS, DoubleIntegrators, DynamicRobots, FormationController,
                               InputTransformation, Leader)
from blocks.thesis.ch3.signals import network_signal
from blocks.thesis.ch3.topology import CommunicationGraph, figure_3_1, random_spanning_tree, ring

from ... import metrics as m
from ...graph import Diagram
from ...plots import figure, save
from ..parameters import Param
from ..registry import Scenario, register

__all__ = ["formation_diagram", "hexagon_offsets", "hexagon_diagram", "table_indices", "INDEX_NAMES",
           "THESIS_TABLE_3_1"]

def hexagon_offsets() -> np.ndarray:
    """Section 3.4's hexagon offsets f_i from the leader, (5, 2)."""
    return np.array([[-0.125, 0.2165], [-0.375, 0.2165], [-0.5, 0.0], [-0.375, -0.2165], [-0.125, -0.2165]])


def formation_diagram(graph: CommunicationGraph, robot: str = "dynamic", controller: str = "ADFOFTSMC",
                      offsets=None, *, z0=None, theta0=0.0, leader: Leader | None = None,
                      params: RobotParameters | None = None, uncertainty: float = 0.025, seed: int = 0,
                      sample_time: float = 1e-3, uncertainty_period: float | None = None,
                      name: str | None = None, **gains):
    """The whole closed loop for any N: leader, controller, robots, uncertainty.

    Blocks: ``leader`` (:class:`Leader`), ``ctrl`` (:class:`FormationController`),
    ``robots`` (:class:`DynamicRobots` with ``tf`` (:class:`InputTransformation`),
    or :class:`DoubleIntegrators`), ``unc`` (:class:`~blocks.UniformNoise` on
    ``[-uncertainty, uncertainty]``, a zero :class:`~blocks.Constant` if ``uncertainty == 0``).
    ``offsets`` (N, 2), default a circle of radius 0.5 behind the leader.
    ``z0`` (N, 2) initial head positions, default ``leader z0 + offsets``.
    """
    if not isinstance(graph, CommunicationGraph):
        raise BlockError(f"formation_diagram: graph must be a CommunicationGraph, got {type(graph).__name__}")
    N = graph.n_followers
    if robot not in ("dynamic", "double_integrator"):
        raise BlockError(f"formation_diagram: robot must be 'dynamic' or 'double_integrator', got {robot!r}")
    if offsets is None:
        ang = np.pi / 2 + np.pi * (np.arange(N) + 1) / (N + 1)
        offsets = 0.5 * np.stack([np.cos(ang), np.sin(ang)], 1)
    f = network_signal("offsets", offsets, N)
    leader = leader or Leader()
    if z0 is None:
        z0 = leader.z0 + f
    d = Diagram(name or f"formation of {N} {robot} robots, {controller}")
    d.add("leader", leader)
    d.add("ctrl", FormationController(graph, f, controller, sample_time, **gains))
    width = 3 if robot == "dynamic" else 2
    if uncertainty > 0:
        unit = None if robot == "dynamic" else "m/s2"
        d.add("unc", UniformNoise(-uncertainty, uncertainty, width * N, seed,
                                  uncertainty_period or sample_time, unit=unit))
    else:
        d.add("unc", Constant(np.zeros(width * N)))
    if robot == "dynamic":
        d.add("robots", DynamicRobots(N, z0, theta0, params))
        d.add("tf", InputTransformation(N, params))
        d.connect("ctrl.u", "tf.u")
        d.connect("robots.body", "tf.body")
        d.connect("tf.tau", "robots.tau")
        d.connect("unc.y", "robots.Delta", check_units=False)
    else:
        d.add("robots", DoubleIntegrators(N, z0))
        d.connect("ctrl.u", "robots.u")
        d.connect("unc.y", "robots.delta", check_units=False)
    d.connect("robots.z", "ctrl.z")
    d.connect("robots.v", "ctrl.v")
    d.connect("leader.z", "ctrl.z_leader")
    d.connect("leader.v", "ctrl.v_leader")
    d.connect("leader.u", "ctrl.u_leader")
    return d


INDEX_NAMES = ("RMSE", "ISE", "ITSE", "ITAE", "IAE")

THESIS_TABLE_3_1 = {
    "SOCA": {"RMSE": {"E": 384.50e-3}, "ISE": {"E": 2.2175e3}, "ITSE": {"E": 1.6769e3},
             "ITAE": {"E": 6.3164e3}, "IAE": {"E": 2.7677e3}},
    "DSMC": {"RMSE": {"E": 372.40e-3}, "ISE": {"E": 2.0801e3}, "ITSE": {"E": 1.6120e3},
             "ITAE": {"E": 5.8919e3}, "IAE": {"E": 2.6831e3}},
    "ADFOFTSMC": {"RMSE": {"E": 280.30e-3}, "ISE": {"E": 1.1783e3}, "ITSE": {"E": 0.3996e3},
                  "ITAE": {"E": 1.2690e3}, "IAE": {"E": 1.2682e3}},
}

Z0_HEXAGON = np.array([[0.10, 0.4], [-0.25, 0.5], [-0.5, 0.45], [-0.4, -0.3], [-0.1, -0.5]])
LEADER_Z0 = (0.25, 0.0)

READINGS = {
    "indices": "Table 3.1 is read as sums over samples (metrics discrete=True): ISE/RMSE^2 "
               "is ~15000 for every column, i.e. 15000 samples; here T = 15 s at 1 ms "
               "(15001 samples). E(t) is (3.33) of the local errors e of (3.12).",
    "uncertainty": "Delta = [D_x, D_y, D_theta] of (3.2) enters the physical model, uniform on "
                   "[-0.025, 0.025], a new seeded draw every 1 ms (held); via (3.10) it is a "
                   "disturbance of up to ~8 m/s^2 on (3.9), of zero mean.",
    "robot": "Dynamic robots (3.2)-(3.4), state = head point z, heading, [nu, omega]; the thesis' "
             "initial x_i, y_i are the head points, theta_i(0) = 0, at rest. Torques from (3.8).",
    "controller": "A sampled (1 ms, zero-order hold) distributed block; D^0.78 e is the Caputo "
                  "derivative by the fast L1 (SOE) rule; (3.25) with the (L+B)^{-1} of (3.22) "
                  "restored; (3.24) as gamma |S| (local, never decreasing), Delta_hat(0) = 0; "
                  "pure sign(S). SOCA kp = 1, kv = 2; DSMC lam = 1, k = 1 (not given by the thesis).",
    "leader": "z_n(0) = (0.25, 0) (the sixth initial position), v = (0.25, 0.05 cos(0.25 pi t)).",
}


def hexagon_diagram(p: dict, controller: str):
    return formation_diagram(
        figure_3_1(), p["robot"], controller, hexagon_offsets(), z0=Z0_HEXAGON, theta0=0.0,
        leader=Leader(LEADER_Z0), uncertainty=p["uncertainty"], seed=p["seed"],
        sample_time=p["sample_time"], name=f"hexagon formation, {controller}", **_gains(p, controller))


def _gains(p, controller):
    if controller == "SOCA":
        return dict(kp=p["kp"], kv=p["kv"])
    if controller == "DSMC":
        return dict(lam=p["lam"], k=p["k"], boundary_layer=p["boundary_layer"])
    return dict(alpha1=p["alpha1"], alpha2=p["alpha2"], beta1=p["beta1"], beta2=p["beta2"],
                alpha=p["alpha"], gamma=p["gamma"], boundary_layer=p["boundary_layer"],
                switching=p["switching"], coupling=p["coupling"])


def table_indices(time, e, discrete: bool = True) -> dict:
    """Table 3.1's indices of E(t) = sum_i |e_xi| + |e_yi| (3.33), ``{"RMSE": {"E": ..}, ...}``."""
    E = np.abs(np.asarray(e)).sum(axis=1)
    idx = m.indices(time, E, INDEX_NAMES, discrete=discrete)
    return {k: {"E": float(v[0])} for k, v in idx.items()}


def _variants(p):
    v = p["variants"]
    vs = [c.strip() for c in v.split(",")] if isinstance(v, str) else list(v)
    bad = [c for c in vs if c not in CONTROLLERS]
    if bad:
        raise ValueError(f"unknown controller(s) {bad}; choose among {CONTROLLERS}")
    return vs


def _build_hexagon(p):
    sim = dict(t_end=p["t_end"], dt=p["dt"])
    return {c: (hexagon_diagram(p, c), sim) for c in _variants(p)}


def _final(res, f):
    z = res["robots.z"][-1].reshape(-1, 2)
    zl = res["leader.z"][-1]
    return z - zl - f


def _metrics_hexagon(p, results):
    out = {}
    for c, res in results.items():
        row = table_indices(res.time, res["ctrl.e"], discrete=p["discrete"])
        fe = _final(res, hexagon_offsets())
        row["final_position_error_m"] = {f"robot{i + 1}": fe[i].tolist() for i in range(len(fe))}
        row["final_max_abs_e"] = float(np.abs(res["ctrl.e"][-1]).max())
        row["max_abs_torque_Nm"] = float(np.abs(res["tf.tau"]).max()) if "tf.tau" in res else None
        out[c] = row
    return {"variants": out}


def _figures_formation(p, results, out, f):
    paths = []
    for c, res in results.items():
        z = res["robots.z"]
        zl = res["leader.z"]
        N = z.shape[1] // 2
        fig, axes = figure(1, 1, size=(8.0, 4.0))
        ax = axes[0, 0]
        ax.plot(zl[:, 0], zl[:, 1], "k-", lw=1.2, label="leader")
        T = res.time[-1]
        for k, tk in enumerate(np.linspace(0, T, 6)):
            i = int(np.searchsorted(res.time, tk - 1e-12))
            pts = z[i].reshape(N, 2)
            ax.plot(pts[:, 0], pts[:, 1], "o", ms=4, color=f"C{k}", label=f"t = {tk:g} s")
            if N <= 20:
                ring_pts = np.vstack([zl[i], pts, zl[i]])
                ax.plot(ring_pts[:, 0], ring_pts[:, 1], "-", color=f"C{k}", lw=0.7)
            ax.plot(*zl[i], "ks", ms=5)
        if N <= 20:
            for j in range(N):
                ax.plot(z[:, 2 * j], z[:, 2 * j + 1], ":", lw=0.5, color="grey")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(f"Formation at several instants, {c}")
        ax.legend(fontsize=7, ncol=4)
        ax.grid(alpha=0.3)
        paths.append(save(fig, out / f"formation_{c}.png"))

        paths.append(_pairs(res["ctrl.e"], res.time, N, ("e_x [m]", "e_y [m]"),
                            f"Followers' formation errors (3.12), {c}", out / f"errors_{c}.png", 0.8))
        if "tf.tau" in res:
            paths.append(_pairs(res["tf.tau"], res.time, N, ("tau_l [N.m]", "tau_r [N.m]"),
                                f"Followers' wheel torques (3.8), {c}", out / f"torques_{c}.png", 0.6))
    return paths


_COMMON = dict(robot=Param("dynamic", choices=("dynamic", "double_integrator"), doc="robot model (3.2) or (3.9)"),
               uncertainty=Param(0.025, None, 0.0, doc="bound of the uniform uncertainty Delta (3.2) (N, N, N.m)"),
               seed=Param(2026, None, 0, doc="seed of the uncertainty (and of a random tree)"),
               sample_time=Param(1e-3, "s", 0.0, low_open=True, doc="controller sample time"),
               t_end=Param(15.0, "s", 0.0, low_open=True, doc="end time"),
               dt=Param(1e-3, "s", 0.0, low_open=True, doc="master step (RK4)"),
               discrete=Param(True, doc="controller sampled (True) or continuous"),
               variants=Param("SOCA,DSMC,ADFOFTSMC", choices=tuple(CONTROLLERS), separator=",",
                              doc="laws to run, comma separated"),
               kp=Param(1.0, "1/s2", 0.0, doc="SOCA position gain"), kv=Param(2.0, "1/s", 0.0, doc="SOCA velocity gain"),
               lam=Param(1.0, "1/s", 0.0, doc="DSMC surface gain"), k=Param(1.0, "m/s2", 0.0, doc="DSMC switching gain"),
               alpha1=Param(0.5, None, 0.0, low_open=True, doc="ADFOFTSMC alpha1 (3.18)"),
               alpha2=Param(1.0, None, 0.0, low_open=True, doc="ADFOFTSMC alpha2 (3.18)"),
               beta1=Param(7, None, 1, doc="ADFOFTSMC beta1, odd (3.16)"), beta2=Param(9, None, 1, doc="ADFOFTSMC beta2, odd (3.16)"),
               alpha=Param(0.78, None, 0.0, high=1.0, low_open=True, doc="fractional order (3.18)"),
               gamma=Param(10.0, None, 0.0, low_open=True, doc="adaptation gain (3.24)"),
               boundary_layer=Param(0.0, None, 0.0, doc="boundary layer of the switching term (0: sign)"),
               switching=Param("inverse", choices=("inverse", "thesis"), doc="reading of (3.25)"),
               coupling=Param("identity", choices=("identity", "inverse", "thesis"), doc="reading of (3.24)"))



def _check(p):
    """Values that do not go together (:attr:`~diagrams.scenarios.Scenario.check`)."""
    b1, b2 = p["beta1"], p["beta2"]
    if b1 % 2 == 0 or b2 % 2 == 0 or not b1 < b2 < 2 * b1:
        return f"beta1 = {b1} and beta2 = {b2} must be odd with beta1 < beta2 < 2 beta1 (3.16)"
    if p["sample_time"] < p["dt"]:
        return f"sample_time = {p['sample_time']:g} s must be at least the master step dt = {p['dt']:g} s"
    return None


register(Scenario(
    name="thesis.ch3.hexagon",
    description="Chapter 3, section 3.4: hexagon formation of 5 followers (Fig. 3.1), SOCA / DSMC / ADFOFTSMC",
    defaults=dict(_COMMON),
    build=_build_hexagon, metrics=_metrics_hexagon, check=_check,
    figures=lambda p, r, out: _figures_formation(p, r, out, hexagon_offsets()),
    thesis=THESIS_TABLE_3_1, readings=READINGS,
))


# ---------------------------------------------------------------------- scale
#: The most followers ``thesis.ch3.scale`` builds: its build replicates the robots' equations (about
#: 30 ms a follower here) and the graph's matrices are n x n, so 10 000 followers take minutes and a
#: gigabyte before the run starts; 10^9 would be a 7.45 GiB array at once.
MAX_FOLLOWERS = 10_000

def _scale_graph(p):
    if p["topology"] == "ring":
        return ring(int(p["n"]))
    if p["topology"] == "tree":
        return random_spanning_tree(int(p["n"]), seed=p["seed"])
    raise ValueError(f"topology must be 'ring' or 'tree', got {p['topology']!r}")


def _scale_offsets(n):
    ang = np.pi / 2 + np.pi * (np.arange(n) + 1) / (n + 1)
    return 0.5 * np.stack([np.cos(ang), np.sin(ang)], 1) * max(1.0, n / 10)


def _build_scale(p):
    g = _scale_graph(p)
    n = g.n_followers
    f = _scale_offsets(n)
    rng = np.random.default_rng(p["seed"])
    z0 = np.asarray(LEADER_Z0) + f + rng.uniform(-0.2, 0.2, (n, 2))
    sim = dict(t_end=p["t_end"], dt=p["dt"], log_interval=p["log_interval"])
    return {c: (formation_diagram(g, p["robot"], c, f, z0=z0, leader=Leader(LEADER_Z0),
                                  uncertainty=p["uncertainty"], seed=p["seed"],
                                  sample_time=p["sample_time"], **_gains(p, c)), sim)
            for c in _variants(p)}


def _metrics_scale(p, results):
    n = int(p["n"])
    f = _scale_offsets(n)
    out = {}
    for c, res in results.items():
        row = table_indices(res.time, res["ctrl.e"], discrete=p["discrete"])
        fe = _final(res, f)
        row["final_max_position_error_m"] = float(np.abs(fe).max())
        row["final_max_abs_e"] = float(np.abs(res["ctrl.e"][-1]).max())
        out[c] = row
    return {"variants": out}


register(Scenario(
    name="thesis.ch3.scale",
    description="Chapter 3 laws on a ring or random spanning tree of n followers (--set n=200)",
    defaults=dict(_COMMON, n=Param(50, None, 1, high=MAX_FOLLOWERS, doc="followers"),
                  topology=Param("tree", choices=("ring", "tree"), doc="communication graph"), t_end=10.0,
                  log_interval=0.01, variants=Param("ADFOFTSMC", choices=tuple(CONTROLLERS), separator=",",
                                                     doc="laws to run, comma separated")),
    build=_build_scale, metrics=_metrics_scale, check=_check,
    figures=lambda p, r, out: _figures_formation(p, r, out, _scale_offsets(int(p["n"]))),
    readings=READINGS,
))


def _pairs(data, time, n, ylabels, title, path, lw):
    """Two stacked plots of the (x, y) pairs of the first 20 followers' signal ``data``."""
    fig, axes = figure(2, 1, size=(7.0, 5.0), sharex=True)
    for j in range(min(n, 20)):
        axes[0, 0].plot(time, data[:, 2 * j], lw=lw, label=f"{j + 1}")
        axes[1, 0].plot(time, data[:, 2 * j + 1], lw=lw)
    axes[0, 0].set_ylabel(ylabels[0])
    axes[1, 0].set_ylabel(ylabels[1])
    axes[1, 0].set_xlabel("t [s]")
    axes[0, 0].set_title(title)
    axes[0, 0].legend(fontsize=7, ncol=5)
    return save(fig, path)
