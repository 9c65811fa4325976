"""Accuracy and cost of the fractional operators of :mod:`blocks.operators.fractional` on long runs.

Test problem: y = D^alpha sin t on t_k = k h, h = 1 ms, k = 0..n_steps (T = 100 s for 1e5
steps), Caputo definition (= RL, since sin 0 = 0).  Default alpha = 0.78, the order of
chapter 3 (3.18); alpha = -0.2 is chapter 2's integral (2.22) with alpha = 0.2.
``error`` is the largest |y_k - D^alpha sin t_k| over 100 checkpoints spread over (0, T],
against :func:`blocks.operators.fractional.harmonic_reference`; ``us_per_step`` is the wall time of
the stepping loop (scalar samples, plain Python) divided by the number of steps.
"""

from __future__ import annotations

import math
import time

import numpy as np

from blocks.operators.fractional import fractional_operator, harmonic_reference

__all__ = ["rows", "format_table", "H", "CASES"]

H = 1e-3
# (label, method, options)
CASES = [
    ("Grunwald-Letnikov, full memory, O(h)", "gl", {}),
    ("Lubich BDF2 CQ, full memory, O(h^2)", "cq2", {}),
    ("L1 / trapezoid product rule, full memory", "l1", {}),
    ("SOE fast product rule", "soe", {}),
    ("Oustaloup N=12 on [1e-3, 1e3] rad/s, Tustin", "oustaloup", {"wb": 1e-3, "wh": 1e3, "n": 12}),
]


def rows(n_steps: int = 10**5, alpha: float = 0.78, h: float = H):
    """One dict {method, error, us_per_step} per method (see the module docstring)."""
    t_end = n_steps * h
    f = [math.sin(k * h) for k in range(n_steps + 1)]
    checks = np.unique(np.linspace(0, n_steps, 101).round().astype(int)[1:])
    ref = harmonic_reference(alpha, checks * h, "caputo")
    out = []
    for label, method, options in CASES:
        if method == "soe":
            options = dict(options, t_max=t_end)
        op = fractional_operator(alpha, h, method, "caputo", **options)
        step = op.step
        t0 = time.perf_counter()
        y = [step(v) for v in f]
        wall = time.perf_counter() - t0
        err = float(np.max(np.abs(np.asarray(y)[checks] - ref)))
        out.append({"method": label, "error": err, "us_per_step": 1e6 * wall / (n_steps + 1)})
    return out


def format_table(table, title="") -> str:
    lines = [title] if title else []
    lines.append(f"{'method':46s} {'max error':>10s} {'us/step':>8s}")
    lines += [f"{r['method']:46s} {r['error']:10.2e} {r['us_per_step']:8.2f}" for r in table]
    return "\n".join(lines)


if __name__ == "__main__":
    n = 10**5
    for a in (0.78, -0.2):
        print(format_table(rows(n, a), f"Caputo D^{a} sin t, h = {H:g} s, {n} steps (T = {n * H:g} s)"))
        print()


def print_table(n_steps: int = 10**5) -> None:
    """Print the fractional operators' error and cost (used by ``python -m diagrams bench``)."""
    print(f"Fractional operators, Caputo D^a sin t, h = 1 ms, {n_steps} steps")
    print(format_table(rows(n_steps)))
