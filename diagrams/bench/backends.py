"""The C backend against the Python backend on the thesis' scenarios, in one process.

For each scenario (its first variant, the run shortened to ``T`` seconds of simulated time so the
table prints in a minute): the wall time of a run with ``backend="python"`` and with
``backend="c"`` (the library already built), their ratio, the largest relative difference of the
logged signals, how the diagram was fused (blocks fused of all, runs; "whole" when the stepping
loop runs in C), and the build time of its fused C: first (an empty cache) and cached (from disk).
"""

from __future__ import annotations

import os
import tempfile
import time

import numpy as np

__all__ = ["backend_rows", "print_table", "SCENARIOS"]

SCENARIOS = ("thesis.ch2.comparison", "thesis.ch2.triangle", "thesis.ch3.hexagon", "thesis.ch4.figure_eight")


def _first_variant(name, t_end):
    from ..scenarios import registry

    sc = registry.get(name)
    params = sc.params({"t_end": t_end} if "t_end" in sc.defaults else {})
    return next(iter(sc.build(params).values()))


def _build_times(diagram, dt):
    """(first, cached) build seconds of ``diagram``'s fused C."""
    from ..engine import compile_diagram
    from ..engine.native import compiler

    old = os.environ.get("DIAGRAMS_CACHE")
    with tempfile.TemporaryDirectory(prefix="bench-cache-") as tmp:
        os.environ["DIAGRAMS_CACHE"] = tmp
        try:
            compiler._LOADED.clear()
            first = compile_diagram(diagram, dt, backend="c").native.build_seconds
            compiler._LOADED.clear()
            cached = compile_diagram(diagram, dt, backend="c").native
            return first, cached.build_seconds, cached.built
        finally:
            compiler._LOADED.clear()
            if old is None:
                os.environ.pop("DIAGRAMS_CACHE", None)
            else:
                os.environ["DIAGRAMS_CACHE"] = old


def backend_rows(t_end: float = 2.0, names=SCENARIOS):
    from ..engine import compile_diagram, simulate

    rows = []
    for name in names:
        diagram, sim = _first_variant(name, t_end)
        sim = {**sim, "t_end": min(sim["t_end"], t_end)}
        first, cached, rebuilt = _build_times(diagram, sim["dt"])
        compiled = compile_diagram(diagram, sim["dt"], backend="c")
        t = time.perf_counter()
        r_py = simulate(diagram, **sim, backend="python")
        py = time.perf_counter() - t
        t = time.perf_counter()
        r_c = simulate(compiled, **sim)
        c = time.perf_counter() - t
        diff = max(float(np.max(np.abs(r_py[n] - r_c[n]) / (1.0 + np.abs(r_py[n])))) for n in r_py.names)
        prog = compiled.native
        rows.append(dict(scenario=name, python=py, c=c, ratio=py / c, difference=diff,
                         fused=f"{len(prog.fused)}/{len(compiled.blocks)}", runs=len(prog.source.runs),
                         whole=prog.whole, build_first=first, build_cached=cached, rebuilt=rebuilt))
    return rows


def print_table(t_end: float = 2.0) -> None:
    rows = backend_rows(t_end)
    print(f"Thesis scenarios (first variant, T = {t_end:g} s): C backend against the Python backend")
    print(f"{'scenario':26s} {'python [s]':>10s} {'c [s]':>8s} {'speed-up':>8s} {'max rel diff':>12s} "
          f"{'fused':>6s} {'runs':>4s} {'loop':>6s} {'build [s]':>9s} {'cached [s]':>10s}")
    for r in rows:
        print(f"{r['scenario']:26s} {r['python']:10.3f} {r['c']:8.3f} {r['ratio']:7.1f}x {r['difference']:12.1e} "
              f"{r['fused']:>6s} {r['runs']:4d} {'C' if r['whole'] else 'Python':>6s} {r['build_first']:9.2f} "
              f"{r['build_cached']:10.3f}" + (" (rebuilt!)" if r["rebuilt"] else ""))
