"""Cost of the chapter-3 formation diagram through the master against a hand-written numpy loop.

The closed loop: N dynamic robots (3.2)-(3.4) behind the (3.8) transformation,
the distributed ADFOFTSMC law (3.18)-(3.25) with D^0.78 e (fast L1 rule) and
the adaptive bound (3.24), sampled at 1 ms, uniform uncertainty (+-0.025,
seeded) in (3.2), a random spanning tree of N followers, RK4 at dt = 1 ms.
The numpy loop does the same computation (same sparse L + B, same fractional
operator, same random draws) with no blocks; all are run in the same process,
and their final states are compared. The diagram runs on the Python backend and on the C
backend (``backend="c"``: the blocks with equations fused into generated C, the others Python,
called once per stage). The controller has equations up to N = ``SYMBOLIC_MAX_ROBOTS``; there
the whole loop (leader, ADFOFTSMC, the seeded uncertainty's PCG64 draws) runs in C. Above it the
robots and (3.8) are a C loop over the robots, called once per stage, and the sampled ADFOFTSMC
(numpy) and uncertainty stay Python. Reported: wall times and their ratios to the
numpy loop, the C backend's time per robot-step and its build time.
"""

from __future__ import annotations

import time

import numpy as np

__all__ = ["rows", "print_table", "numpy_loop", "diagram_for"]


def _setup(n, seed=0):
    from blocks.thesis.ch3.topology import random_spanning_tree

    g = random_spanning_tree(n, seed=seed)
    ang = np.pi / 2 + np.pi * (np.arange(n) + 1) / (n + 1)
    f = 0.5 * np.stack([np.cos(ang), np.sin(ang)], 1)
    rng = np.random.default_rng(seed)
    z0 = np.array([0.25, 0.0]) + f + rng.uniform(-0.2, 0.2, (n, 2))
    return g, f, z0


def diagram_for(n, seed=0, controller="ADFOFTSMC"):
    from blocks.thesis.ch3 import Leader
    from ..scenarios.thesis.ch3 import formation_diagram

    g, f, z0 = _setup(n, seed)
    return formation_diagram(g, "dynamic", controller, f, z0=z0, leader=Leader((0.25, 0.0)),
                             uncertainty=0.025, seed=seed, sample_time=1e-3)


def numpy_loop(n, T, dt=1e-3, seed=0):
    """The same closed loop, hand-written; returns the final state [z, theta, nu, omega]."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import splu


    from blocks.operators.fractional import fractional_operator
    from blocks.robots.parameters import RobotParameters

    g, f, z0 = _setup(n, seed)
    p = RobotParameters()
    A = sp.csr_matrix(g.adjacency)
    b = np.asarray(g.pinning, float)
    db = np.asarray(g.adjacency.sum(axis=1), float) + b
    lu = splu((sp.diags(db) - A).tocsc())
    dop = fractional_operator(0.78, dt, method="soe", definition="caputo")
    rng = np.random.default_rng(seed)
    a1, a2, beta, gamma = 0.5, 1.0, 7 / 9, 10.0
    kn, kw = 1 / (p.r * p.m), p.R / (p.r * p.reduced_inertia)
    Ired, d = p.reduced_inertia, p.d
    z = z0.copy()
    th, nu, w = np.zeros(n), np.zeros(n), np.zeros(n)
    K = np.zeros((n, 2))
    wl = 0.25 * np.pi

    def rhs(z, th, nu, w, acc, D):
        c, s = np.cos(th), np.sin(th)
        # (3.8) at the stage's state
        ex = acc[:, 0] + nu * w * s + d * w * w * c
        ey = acc[:, 1] - nu * w * c + d * w * w * s
        an = c * ex + s * ey
        aw = (-s * ex + c * ey) / d
        k = Ired / p.R
        tl, tr = 0.5 * p.r * (p.m * an + k * aw), 0.5 * p.r * (p.m * an - k * aw)
        dnu = kn * (tl + tr) - (c * D[:, 0] + s * D[:, 1]) / p.m
        dw = kw * (tl - tr) - (-d * s * D[:, 0] + d * c * D[:, 1] + D[:, 2]) / Ired
        dz = np.stack([c * nu - d * s * w, s * nu + d * c * w], 1)
        return dz, w, dnu, dw

    nsteps = round(T / dt)
    for k in range(nsteps):
        t = k * dt
        zl = np.array([0.25 + 0.25 * t, 0.05 * np.sin(wl * t) / wl])
        vl = np.array([0.25, 0.05 * np.cos(wl * t)])
        ul = np.array([0.0, -0.05 * wl * np.sin(wl * t)])
        c, s = np.cos(th), np.sin(th)
        v = np.stack([c * nu - d * s * w, s * nu + d * c * w], 1)
        zf = z - f
        e = db[:, None] * zf - A @ zf - b[:, None] * zl
        ed = db[:, None] * v - A @ v - b[:, None] * vl
        S = dop.step(e) + a1 * e + a2 * np.sign(e) * np.abs(e) ** beta
        r = -a1 * ed - a2 * beta * np.maximum(np.abs(e), 1e-6) ** (beta - 1) * ed - K * np.sign(S)
        acc = lu.solve(r + b[:, None] * ul)
        D = rng.uniform(-0.025, 0.025, 3 * n).reshape(n, 3)
        K = K + dt * gamma * np.abs(S)
        k1 = rhs(z, th, nu, w, acc, D)
        h = 0.5 * dt
        k2 = rhs(z + h * k1[0], th + h * k1[1], nu + h * k1[2], w + h * k1[3], acc, D)
        k3 = rhs(z + h * k2[0], th + h * k2[1], nu + h * k2[2], w + h * k2[3], acc, D)
        k4 = rhs(z + dt * k3[0], th + dt * k3[1], nu + dt * k3[2], w + dt * k3[3], acc, D)
        z = z + dt / 6 * (k1[0] + 2 * (k2[0] + k3[0]) + k4[0])
        th = th + dt / 6 * (k1[1] + 2 * (k2[1] + k3[1]) + k4[1])
        nu = nu + dt / 6 * (k1[2] + 2 * (k2[2] + k3[2]) + k4[2])
        w = w + dt / 6 * (k1[3] + 2 * (k2[3] + k3[3]) + k4[3])
    return np.concatenate([z.ravel(), th, nu, w])


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def rows(T: float = 10.0, sizes=(10, 100, 1000), dt: float = 1e-3, symbolic_max: int | None = None) -> list[dict]:
    """One dict per N: wall seconds of the numpy loop, of the diagram on the Python backend and on
    the C backend (``backend="c"``, its fused C built before timing: ``build_s`` the first build,
    compiler included, or the cache's), their ratios to the numpy loop, the blocks fused, and the
    largest differences of the final states (C against numpy; C against Python, expected 0).
    ``symbolic_max`` replaces ``SYMBOLIC_MAX_ROBOTS`` while the diagrams are built (the controller's
    equations for more robots: the build then takes seconds to minutes, see CHANGELOG.md)."""
    from blocks.thesis.ch3 import equations

    from ..engine import compile_diagram, simulate

    out = []
    for n in sizes:
        saved = equations.SYMBOLIC_MAX_ROBOTS
        equations.SYMBOLIC_MAX_ROBOTS = saved if symbolic_max is None else symbolic_max
        try:
            d = diagram_for(n)
        finally:
            equations.SYMBOLIC_MAX_ROBOTS = saved
        t_np, x_np = _timed(lambda: numpy_loop(n, T, dt))
        finals = {}
        times = {}
        for backend in ("python", "c"):
            if backend == "c":
                build_s, compiled = _timed(lambda: compile_diagram(d, dt, backend="c"))
                fused = compiled.native.fused if compiled.native is not None else []
                first = bool(compiled.native is not None and compiled.native.built)
            times[backend], res = _timed(lambda: simulate(d, T, dt, log_interval=T, signals=["robots.z", "robots.body"],
                                                          backend=backend))
            finals[backend] = np.concatenate([res["robots.z"][-1], res["robots.body"][-1]])
        steps = round(T / dt)
        out.append(dict(N=n, T=T, dt=dt, steps=steps, numpy_s=t_np, python_s=times["python"], c_s=times["c"],
                        python_ratio=times["python"] / t_np, c_ratio=times["c"] / t_np,
                        c_us_per_robot_step=1e6 * times["c"] / (n * steps),
                        numpy_us_per_robot_step=1e6 * t_np / (n * steps),
                        fused=fused, build_s=build_s, first_build=first,
                        max_state_difference=float(np.max(np.abs(finals["c"] - x_np))),
                        c_python_difference=float(np.max(np.abs(finals["c"] - finals["python"])))))
    return out


def print_table(T: float = 10.0, sizes=(10, 100, 1000), symbolic_max: int | None = None) -> list[dict]:
    rs = rows(T, sizes, symbolic_max=symbolic_max)
    print(f"Formation (ADFOFTSMC, dynamic robots, random tree), T = {T:g} s, dt = 1 ms, RK4; "
          f"wall time relative to the hand-written numpy loop")
    print(f"{'N':>5} {'numpy s':>8} {'Python s':>9} {'x numpy':>8} {'C s':>8} {'x numpy':>8} "
          f"{'C us/robot-step':>16} {'C build s':>10} {'|C-numpy|':>10} {'|C-Py|':>8}  fused (C)")
    for r in rs:
        build = f"{r['build_s']:.2f}" + ("" if r["first_build"] else " (cache)")
        print(f"{r['N']:>5} {r['numpy_s']:>8.2f} {r['python_s']:>9.2f} {r['python_ratio']:>8.2f} {r['c_s']:>8.2f} "
              f"{r['c_ratio']:>8.2f} {r['c_us_per_robot_step']:>16.3f} {build:>10} {r['max_state_difference']:>10.1e} "
              f"{r['c_python_difference']:>8.1e}  {', '.join(r['fused']) or 'none'}")
    print(f"(ADFOFTSMC has equations up to N = {symbolic_max or _max_robots()}: there the whole loop runs in C;"
          " above it the robots and (3.8) are a C loop over the robots and the sampled ADFOFTSMC (numpy) and"
          " uncertainty, which fuse only in a wholly fused diagram, run Python: see docs/benchmarks.md, Formations)")
    return rs


def _max_robots() -> int:
    from blocks.thesis.ch3 import equations

    return equations.SYMBOLIC_MAX_ROBOTS


if __name__ == "__main__":  # python -m diagrams.bench.formation [T [N,N,... [SYMBOLIC_MAX]]]
    import sys

    args = sys.argv[1:]
    print_table(float(args[0]) if args else 10.0,
                tuple(int(v) for v in args[1].split(",")) if len(args) > 1 else (10, 100, 1000),
                int(args[2]) if len(args) > 2 else None)
