"""Benchmarks printed by ``python -m diagrams bench``.

The master's cost against hand-written loops of the same closed loop: a unicycle
(x' = v cos th, y' = v sin th, th' = w) tracking a point on the unit circle with
e = R(th)(q_r - q); v = v_r cos e_th + 2 e_x; w = w_r + v_r (5 e_y + 2 sin e_th),
from q0 = (0.5, -0.5, 0), T = 20 s, RK4, dt = 1 ms, run in one process as a diagram (Python
backend, and C backend: the blocks' equations fused into generated C, the loop in C) and as
hand-written pure-Python and numpy loops.
"""

from __future__ import annotations

import math
import time

import numpy as np

__all__ = ["unicycle_rows"]

Q0 = (0.5, -0.5, 0.0)


def unicycle_diagram():
    from blocks.robots.tracking import TrackingLaw
    from blocks.robots.unicycle import Unicycle
    from blocks.robots.trajectories import Circle

    from ..graph import Diagram

    d = Diagram("unicycle tracking")
    d.add("ref", Circle(radius=1.0, omega=1.0))
    d.add("law", TrackingLaw(kx=2.0, ky=5.0, kth=2.0))
    d.add("robot", Unicycle(q0=Q0))
    d.connect("ref.q", "law.q_r")
    d.connect("ref.U", "law.U_r")
    d.connect("robot.q", "law.q")
    d.connect("law.U", "robot.U")
    return d


def _f_python(t, x, y, th):
    xr, yr, thr = math.cos(t), math.sin(t), t + math.pi / 2
    c, s = math.cos(th), math.sin(th)
    dx, dy = xr - x, yr - y
    ex, ey, eth = c * dx + s * dy, -s * dx + c * dy, thr - th
    v = math.cos(eth) + 2.0 * ex
    w = 1.0 + (5.0 * ey + 2.0 * math.sin(eth))
    return v * c, v * s, w


def pure_python_loop(t_end=20.0, dt=1e-3):
    x, y, th = Q0
    f, hh = _f_python, dt / 2
    for k in range(round(t_end / dt)):
        t = k * dt
        a1, b1, c1 = f(t, x, y, th)
        a2, b2, c2 = f(t + hh, x + hh * a1, y + hh * b1, th + hh * c1)
        a3, b3, c3 = f(t + hh, x + hh * a2, y + hh * b2, th + hh * c2)
        a4, b4, c4 = f((k + 1) * dt, x + dt * a3, y + dt * b3, th + dt * c3)
        x += dt / 6 * (a1 + 2 * (a2 + a3) + a4)
        y += dt / 6 * (b1 + 2 * (b2 + b3) + b4)
        th += dt / 6 * (c1 + 2 * (c2 + c3) + c4)
    return np.array([x, y, th])


def _f_numpy(t, q):
    qr = np.array([np.cos(t), np.sin(t), t + np.pi / 2])
    c, s = np.cos(q[2]), np.sin(q[2])
    R = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    e = R @ (qr - q)
    v = np.cos(e[2]) + 2.0 * e[0]
    w = 1.0 + (5.0 * e[1] + 2.0 * np.sin(e[2]))
    return np.array([v * c, v * s, w])


def numpy_loop(t_end=20.0, dt=1e-3):
    q = np.array(Q0, dtype=float)
    for k in range(round(t_end / dt)):
        t = k * dt
        k1 = _f_numpy(t, q)
        k2 = _f_numpy(t + dt / 2, q + dt / 2 * k1)
        k3 = _f_numpy(t + dt / 2, q + dt / 2 * k2)
        k4 = _f_numpy((k + 1) * dt, q + dt * k3)
        q = q + dt / 6 * (k1 + 2 * (k2 + k3) + k4)
    return q


def diagram_run(t_end=20.0, dt=1e-3, backend="python"):
    from ..engine import simulate

    res = simulate(unicycle_diagram(), t_end=t_end, dt=dt, log_interval=dt, backend=backend)
    return res["robot.q"][-1]


def _best(fn, repeat):
    best, out = math.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def unicycle_rows(repeat: int = 3, t_end: float = 20.0):
    """Wall time (best of ``repeat``) and final state of each way of running the loop."""
    from ..engine.native import find_compiler

    ways = [("diagram, Python backend", lambda: diagram_run(t_end)),
            ("hand-written pure-Python RK4", lambda: pure_python_loop(t_end)),
            ("hand-written numpy RK4", lambda: numpy_loop(t_end))]
    try:
        find_compiler()
        diagram_run(0.01, backend="c")  # built (or loaded from the cache) before timing
        ways.insert(1, ("diagram, C backend (fused)", lambda: diagram_run(t_end, backend="c")))
    except Exception as exc:  # noqa: BLE001 - no compiler: the table says so
        print(f"(no C backend: {exc})")
    rows = []
    for name, fn in ways:
        wall, q = _best(fn, repeat)
        rows.append({"way": name, "seconds": wall, "final": np.asarray(q, dtype=float)})
    base = next(r for r in rows if r["way"].startswith("hand-written pure-Python"))
    for r in rows:
        r["ratio_to_pure_python"] = r["seconds"] / base["seconds"]
        r["max_state_difference"] = float(np.max(np.abs(r["final"] - base["final"])))
    return rows


def horizon_rows(horizons=(20.0, 200.0), repeat: int = 3) -> list[dict]:
    """The C backend (a whole ``simulate`` call, logging every step) against the pure-Python loop
    at each horizon, and the fixed cost: a one-step run (building the diagram, compiling it with
    the fused C from the in-process cache, the first check, the result). The per-step costs are
    the slopes between the horizons."""
    diagram_run(0.01, backend="c")  # built (or loaded from the cache) before timing
    fixed, _ = _best(lambda: diagram_run(1e-3, backend="c"), 5 * repeat)
    out = []
    for t_end in horizons:
        c, _ = _best(lambda: diagram_run(t_end, backend="c"), repeat)
        py, _ = _best(lambda: pure_python_loop(t_end), repeat if t_end <= 20.0 else 1)
        out.append({"T": t_end, "steps": round(t_end / 1e-3), "c_seconds": c, "pure_python_seconds": py,
                    "speedup": py / c, "fixed_seconds": fixed})
    return out


def print_table() -> None:
    """Print the unicycle-loop table, then the C backend against pure Python at two horizons."""
    rows = unicycle_rows()
    print("Unicycle tracking the unit circle, T = 20 s, RK4, dt = 1 ms (20000 steps), logging every step")
    print(f"{'way':34s} {'wall [s]':>9s} {'x pure-Py':>9s} {'final-state diff':>17s}")
    for r in rows:
        print(f"{r['way']:34s} {r['seconds']:9.3f} {r['ratio_to_pure_python']:9.3f} "
              f"{r['max_state_difference']:17.2e}")
    try:
        hs = horizon_rows()
    except Exception as exc:  # noqa: BLE001 - no compiler: said above
        print(f"(no C backend horizons: {exc})")
        return
    print()
    print(f"C backend against the pure-Python loop (best of 3; fixed cost, a one-step run: "
          f"{1e3 * hs[0]['fixed_seconds']:.2f} ms)")
    print(f"{'T [s]':>7s} {'steps':>7s} {'C [s]':>8s} {'pure-Py [s]':>12s} {'C faster by':>12s}")
    for h in hs:
        print(f"{h['T']:7g} {h['steps']:7d} {h['c_seconds']:8.4f} {h['pure_python_seconds']:12.4f} {h['speedup']:11.1f}x")
    a, b = hs[0], hs[-1]
    if b["steps"] > a["steps"]:
        per_c = (b["c_seconds"] - a["c_seconds"]) / (b["steps"] - a["steps"])
        per_py = (b["pure_python_seconds"] - a["pure_python_seconds"]) / (b["steps"] - a["steps"])
        print(f"per step (slope between the horizons): C {1e6 * per_c:.3f} us, pure Python {1e6 * per_py:.2f} us")
