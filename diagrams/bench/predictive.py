"""Time per call of the chapter-4 controllers (blocks.thesis.ch4): thesis
gains, Ts = DEFAULT_TS, over the 400 error states (20 s) of a DPSM closed loop
of (4.7) from the start of scenario 4.4.2 (limits (4.27) bind at first)."""

import math
import time

import numpy as np

from blocks.thesis.ch4.dpsm import DiscretePredictiveSlidingMode
from blocks.thesis.ch4.dsm import DiscreteSlidingMode
from blocks.thesis.ch4.error_model import error_dynamics
from blocks.thesis.ch4.parameters import DEFAULT_TS, THESIS_GAINS

G = THESIS_GAINS
W = 2 * math.pi / 50  # (4.29): unit circle at 2 pi / 50 rad/s
V_D = W * math.hypot(1 + math.cos(11 * math.pi / 6), math.sin(11 * math.pi / 6))
W_D = W


def _states(n=400):
    """Error states along a DPSM closed loop of (4.7) from the 4.4.2 start."""
    c = DiscretePredictiveSlidingMode(
        DEFAULT_TS, G["C"], G["q_s"], G["eps"], G["Np"], G["Nc"], G["Q"], G["R"],
        v_ref=V_D, w_ref=W_D, u_max=G["u_max"],
    )
    e = np.array([0.188, 0.660, 0.524])
    out = []
    for _ in range(n):
        out.append(e.copy())
        u = c.command(e, V_D, W_D)
        e = e + DEFAULT_TS * error_dynamics(e, V_D, W_D, u)
    return out


def _time(fn, states, repeat=5):
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for e in states:
            fn(e, V_D, W_D)
        best = min(best, time.perf_counter() - t0)
    return 1e6 * best / len(states)


def _dpsm(**kw):
    return DiscretePredictiveSlidingMode(
        DEFAULT_TS, G["C"], G["q_s"], G["eps"], G["Np"], G["Nc"], G["Q"], G["R"],
        v_ref=V_D, w_ref=W_D, **kw,
    )


def rows():
    """[{what, us_per_call}] for DPSM (daqp and closed form) and DSM commands."""
    states = _states()
    dsm = DiscreteSlidingMode(DEFAULT_TS, G["C"], G["q_s"], G["eps"], v_ref=V_D, w_ref=W_D)
    cases = [
        ("DPSM command, limits (4.27), daqp box QP", _dpsm(u_max=G["u_max"]).command),
        ("DPSM command, no limits, closed form (4.25)", _dpsm().command),
        ("DPSM command, no limits, daqp", _dpsm(solver="qp").command),
        ("DSM command (4.17)", dsm.command),
    ]
    out = [{"what": what, "us_per_call": _time(fn, states)} for what, fn in cases]
    # relinearised: (v_d, w_d) change every call, so A, F, H, G are rebuilt
    relin = _dpsm(u_max=G["u_max"], relinearise=True)
    wobble = [(e, V_D * (1 + 1e-3 * (i % 2))) for i, e in enumerate(states)]
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        for e, v in wobble:
            relin.command(e, v, W_D)
        best = min(best, time.perf_counter() - t0)
    out.append({"what": "DPSM command, limits, relinearised each call", "us_per_call": 1e6 * best / len(wobble)})
    return out


if __name__ == "__main__":
    for row in rows():
        print(f"{row['us_per_call']:9.1f} us  {row['what']}")


def print_table() -> None:
    """Print the DSM/DPSM cost per sample (used by ``python -m diagrams bench``)."""
    print("Chapter 4 discrete laws, cost per sample (400 closed-loop states of 4.4.2)")
    for r in rows():
        print(f"  {r['what']:55s} {r['us_per_call']:8.1f} us")
