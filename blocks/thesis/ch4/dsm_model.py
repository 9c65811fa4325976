"""The DSM formation controller (4.6)-(4.17) written once as a discrete sympy model.

At every sample hit t_k = k Ts, from the leader's q_l, U_l (and dU_l) and the
follower's q_f:

    e, v_d, w_d, u_d                     (4.4)-(4.9)   (:mod:`.error_equations`)
    (v*, w*) = (v_d, w_d) (relinearised, the thesis' A(k)) or the held point
    A, B     = (4.13) at (v*, w*), Euler or ZOH in closed form (Z1)-(Z2)
    S        = C e                                                     (4.14)
    u_c      = -(CB)^-1 [C A e - C e + q_s Ts S + eps Ts sign(S)]    (4.17)
    U        = u_d + u_c,  optionally  min(max(U, u_min), u_max)     (4.9), (4.27)
    E_f      = x_e^2 + y_e^2 + theta_e^2                               (4.30)

(4.17) with (4.16) read as ``- C e`` (see :mod:`.dsm`); (CB)^-1 is the 2x2
adjugate over the determinant.  With Euler, A - I = A_c Ts and B = B_c Ts, so Ts
cancels: u_c = -(C B_c)^-1 [C A_c e + q_s S + eps sign(S)] (the same law, shorter).
Discrete states [v_lin, w_lin]: the linearisation point (v*, w*) used at the last
hit.  Relinearised (the thesis' A(k)), (v*, w*) is each sample's (v_d, w_d); held
(``relinearise=False``), a third state ``held`` is 0 until the first hit stores its
(v_d, w_d) (held = 1) and that point is used from then on; a block started with
held = 1 at a given (v_ref, w_ref) uses that point throughout.

Structural arguments (one model each, cached): whether dU_l is an input (without it
the leader's accelerations are 0, right for the circle (4.29)), reverse driving,
limits (as Piecewise: u_min if U < u_min, u_max if U > u_max, else U, which is
numpy's clip), the discretisation, relinearised or held, and the sample time (a model's sample time is fixed;
Ts is also the parameter ``Ts``, pinned to it by its range).  Gains (C, q_s, eps), L_d,
psi_d and the limits are run-time parameters.  Their checks (PSD, 1 - q_s Ts > 0,
CB invertible) are done by :class:`.controllers.DSMFormation` with the numeric law of
:mod:`.dsm`; a singular CB met mid-run gives non-finite outputs, which the engine names.
"""

from __future__ import annotations

import functools
import math

import sympy as sp

from ...symbolic import Input, Output, State, SymbolicParameter, SymbolicPlant
from .discretisation import discrete_error_matrices
from .error_equations import formation_error_equations
from .parameters import check_discretisation

__all__ = ["dsm_formation_model", "GAIN_NAMES"]

_INF = math.inf

#: Parameter names of the 2x3 C, the 2x2 q_s and eps (row-major).
GAIN_NAMES = {
    "C": [f"C_{i}{j}" for i in (1, 2) for j in (1, 2, 3)],
    "q_s": [f"q_s_{i}{j}" for i in (1, 2) for j in (1, 2)],
    "eps": [f"eps_{i}{j}" for i in (1, 2) for j in (1, 2)],
}


def _pose(prefix, what):
    syms = sp.symbols(f"x_{prefix} y_{prefix} theta_{prefix}", real=True)
    return syms, Input(f"q_{prefix}", list(syms), 0.0, ("m", "m", "rad"),
                       (f"{what} x", f"{what} y", f"{what} heading theta"))


@functools.cache
def dsm_formation_model(use_dU: bool = True, reverse: bool = False, limited: bool = False,
                        discretisation: str = "euler", relinearise: bool = True, Ts: float = 0.05) -> SymbolicPlant:
    """The DSM formation controller as a discrete `SymbolicPlant` (see the module docstring)."""
    method = check_discretisation(discretisation)
    Ts = float(Ts)
    q_l, in_ql = _pose("l", "leader pose")
    U_l = sp.symbols("v_l w_l", real=True)
    inputs = [in_ql, Input("U_l", list(U_l), 0.0, ("m/s", "rad/s"), ("leader velocity v_l", "leader angular velocity w_l"))]
    if use_dU:
        dU_l = sp.symbols("dv_l dw_l", real=True)
        inputs.append(Input("dU_l", list(dU_l), 0.0, ("m/s2", "rad/s2"),
                            ("leader acceleration dv_l", "leader angular acceleration dw_l")))
    else:
        dU_l = (0, 0)
    q_f, in_qf = _pose("f", "follower pose")
    inputs.append(in_qf)

    L_d, psi_d, T = sp.symbols("L_d psi_d Ts", real=True)
    C = sp.Matrix(2, 3, sp.symbols(GAIN_NAMES["C"], real=True))
    q_s = sp.Matrix(2, 2, sp.symbols(GAIN_NAMES["q_s"], real=True))
    eps = sp.Matrix(2, 2, sp.symbols(GAIN_NAMES["eps"], real=True))
    params = [
        SymbolicParameter(L_d, 1.0, "m", 0.0, _INF, "desired separation L_d (4.4)"),
        SymbolicParameter(psi_d, 0.0, "rad", description="desired bearing psi_d (4.4)"),
        SymbolicParameter(T, Ts, "s", Ts, Ts, "sample time Ts of (4.13), (4.15): the model's sample time"),
    ]
    defaults = {"C": ((1.0, 1.4, 0.0), (0.0, 2.4, 1.0)), "q_s": ((3.0, 0.0), (0.0, 6.0)),
                "eps": ((1e-3, 0.0), (0.0, 1e-3))}
    for key, M in (("C", C), ("q_s", q_s), ("eps", eps)):
        for (i, j), sym in zip(((i, j) for i in range(M.rows) for j in range(M.cols)), M):
            params.append(SymbolicParameter(sym, defaults[key][i][j], None,
                                            description=f"{key}[{i + 1},{j + 1}] of (4.14)-(4.17)"))

    v_lin, w_lin = sp.symbols("v_lin w_lin", real=True)
    states = [State(v_lin, 0.0, "m/s", "linearisation point v* used at the last hit"),
              State(w_lin, 0.0, "rad/s", "linearisation point w* used at the last hit")]
    if not relinearise:
        held = sp.Symbol("held", real=True)
        states.append(State(held, 0.0, None, "1 once the linearisation point is held"))

    err = formation_error_equations(q_l, U_l, dU_l, q_f, L_d, psi_d, reverse)
    e = sp.Matrix(err.e)
    if relinearise:
        v_star, w_star = err.v_d, err.w_d
    else:
        is_held = held > sp.Rational(1, 2)
        v_star = sp.Piecewise((v_lin, is_held), (err.v_d, True))
        w_star = sp.Piecewise((w_lin, is_held), (err.w_d, True))
    S = C * e
    sign_S = S.applyfunc(sp.sign)
    if method == "euler":  # A - I = A_c Ts, B = B_c Ts: Ts cancels out of (4.17)
        A_c = sp.Matrix([[0, w_star, 0], [-w_star, 0, v_star], [0, 0, 0]])
        CB = C * sp.Matrix([[-1, 0], [0, 0], [0, -1]])
        bracket = C * (A_c * e) + q_s * S + eps * sign_S
    else:
        A, B = discrete_error_matrices(v_star, w_star, T, method)
        CB = C * B
        bracket = C * ((A - sp.eye(3)) * e) + T * (q_s * S) + T * (eps * sign_S)
    det = CB[0, 0] * CB[1, 1] - CB[0, 1] * CB[1, 0]
    adj = sp.Matrix([[CB[1, 1], -CB[0, 1]], [-CB[1, 0], CB[0, 0]]])
    u_c = -(adj * bracket) / det   # (4.17)
    U = [err.u_d[i] + u_c[i] for i in range(2)]
    if limited:
        lo = sp.symbols("u_min_v u_min_w", real=True)
        hi = sp.symbols("u_max_v u_max_w", real=True)
        for k, (a, b) in enumerate(zip(lo, hi)):
            unit = ("m/s", "rad/s")[k]
            params += [SymbolicParameter(a, -1.0, unit, description=f"lower limit of U[{k + 1}] (4.27)"),
                       SymbolicParameter(b, 1.0, unit, description=f"upper limit of U[{k + 1}] (4.27)")]
        U = [sp.Piecewise((lo[k], U[k] < lo[k]), (hi[k], U[k] > hi[k]), (U[k], True)) for k in range(2)]
    E_f = e[0] ** 2 + e[1] ** 2 + e[2] ** 2
    name = "dsm_formation" + ("_dU" if use_dU else "") + ("_reverse" if reverse else "") + \
        ("_limited" if limited else "") + ("" if relinearise else "_held") + f"_{method}"
    return SymbolicPlant(
        name=name,
        description="DSM leader-follower formation controller, thesis (4.4)-(4.17), limits (4.27), index (4.30)",
        inputs=inputs,
        outputs=[Output("U", U, ("m/s", "rad/s"), ("commanded v (4.9)", "commanded w (4.9)")),
                 Output("e", list(e), ("m", "m", "rad"), ("x_e (4.6)", "y_e (4.6)", "theta_e (4.6)")),
                 Output("E_f", [E_f], None, "formation error index (4.30)")],
        parameters=params,
        discrete_states=states,
        updates=[v_star, w_star] + ([] if relinearise else [sp.S.One]),
        sample_time=Ts,
    )
