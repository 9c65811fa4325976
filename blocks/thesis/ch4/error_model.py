"""Chapter 4's leader-follower error model (4.4)-(4.13), pure numpy.

Error model (4.4)-(4.10).  With leader pose q_l = (x_l, y_l, theta_l), leader
velocities (v_l, w_l) and the desired separation L_d, bearing psi_d:

    p_d     = p_l + L_d [cos(psi_d + theta_l), sin(psi_d + theta_l)]      (4.4)
    theta_d = atan2(dy_d, dx_d) + kappa pi                                 (4.4)
    e       = R(theta_f) (q_d - q_f),  theta_e wrapped to (-pi, pi]        (4.6)
    v_d     = +-|dp_d|,  w_d = (dx_d ddy_d - dy_d ddx_d) / |dp_d|^2        (4.8)
    de/dt   = [v_d cos th_e, v_d sin th_e, w_d]
              + [[-1, y_e], [0, -x_e], [0, -1]] (u + Delta)                (4.7)
    u       = u_d + u_c,  u_d = [v_d cos th_e, w_d]                        (4.9)

(4.7) prints cos/sin(theta_f) in its first matrix; differentiating (4.6) gives
cos/sin(theta_e), which is also what (4.10) needs, so theta_e is used here.

Linear model (4.11)-(4.13): A_c = [[0, w_d, 0], [-w_d, 0, v_d], [0, 0, 0]],
B_c = [[-1, 0], [0, 0], [0, -1]], discretised at Ts: "euler" (A = I + A_c Ts,
B = B_c Ts, the thesis' (4.13)) or "zoh", both in closed form
(:mod:`.discretisation`, (Z1)-(Z2)); :func:`discretise` is the general
python-control path (``sample_system``) those closed forms are tested against.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .discretisation import discrete_matrices
from .parameters import check_discretisation, check_scalar, vector_floats

__all__ = ["FollowerError", "desired_motion", "formation_error", "formation_errors", "feedforward", "error_dynamics",
           "linearise", "discretise", "discrete_error_model"]


class FollowerError(NamedTuple):
    """Tracking error e (4.6), feed-forward v_d, w_d (4.8), desired pose q_d (4.4)."""

    e: np.ndarray
    v_d: float
    w_d: float
    q_d: np.ndarray


def _wrap(angle):
    return math.atan2(math.sin(angle), math.cos(angle))


def _desired_floats(q_l, u_l, L_d, psi_d, du_l):
    """(p_d, dp_d, ddp_d) of :func:`desired_motion` as tuples of Python floats."""
    x_l, y_l, th = vector_floats(q_l, 3, "q_l")
    v, w = vector_floats(u_l, 2, "u_l")
    dv, dw = vector_floats(du_l, 2, "du_l")
    L = check_scalar(L_d, "L_d")
    a = th + check_scalar(psi_d, "psi_d")
    c, s, ca, sa = math.cos(th), math.sin(th), math.cos(a), math.sin(a)
    p = (x_l + L * ca, y_l + L * sa)
    dp = (v * c - L * w * sa, v * s + L * w * ca)
    ddp = (dv * c - v * w * s - L * dw * sa - L * w * w * ca,
           dv * s + v * w * c + L * dw * ca - L * w * w * sa)
    return p, dp, ddp


def desired_motion(q_l, u_l, L_d, psi_d, du_l=(0.0, 0.0)):
    """Desired follower point p_d of (4.4) and its first two time derivatives,
    for a leader obeying (4.2) with velocities u_l = (v_l, w_l) and
    accelerations du_l.  Returns (p_d, dp_d, ddp_d), each of shape (2,)."""
    return tuple(np.array(z) for z in _desired_floats(q_l, u_l, L_d, psi_d, du_l))


def formation_error(q_l, u_l, q_f, L_d, psi_d, du_l=(0.0, 0.0), reverse=False):
    """Tracking error (4.6) of follower pose q_f and feed-forward (4.8):
    theta_d = atan2(dy_d, dx_d) + kappa pi (kappa = 1 if ``reverse``; the
    printed ``atan2(dy_d, dx_d + kappa pi)`` misplaces the bracket),
    v_d = -+|dp_d|, w_d = (dx ddy - dy ddx)/|dp_d|^2.  Raises ValueError when
    the desired point is at rest (theta_d undefined).

    Scalar arithmetic on Python floats (called at every sample and every logged
    point); |dp_d|^2 is numpy's dot, as the array version computed it."""
    x_f, y_f, th_f = vector_floats(q_f, 3, "q_f")
    p, dp, ddp = _desired_floats(q_l, u_l, L_d, psi_d, du_l)
    dpa = np.array(dp)
    speed2 = float(dpa.dot(dpa))  # BLAS' dot (it rounds differently from dp0*dp0 + dp1*dp1)
    if not speed2 > 1e-24:
        raise ValueError(
            f"desired point is at rest (|dp_d|^2={speed2:g} for q_l={q_l!r}, u_l={u_l!r}): "
            "theta_d and w_d of (4.4), (4.8) are undefined"
        )
    kappa = 1.0 if reverse else 0.0
    th_d = _wrap(math.atan2(dp[1], dp[0]) + kappa * math.pi)
    v_d = (-1.0 if reverse else 1.0) * math.sqrt(speed2)
    w_d = (dp[0] * ddp[1] - dp[1] * ddp[0]) / speed2
    c, s = math.cos(th_f), math.sin(th_f)
    dx, dy = p[0] - x_f, p[1] - y_f
    e = np.array([c * dx + s * dy, -s * dx + c * dy, _wrap(th_d - th_f)])
    return FollowerError(e, v_d, w_d, np.array([p[0], p[1], th_d]))


#: math's functions elementwise (numpy's SIMD atan2 differs from the C library's in the last bit)
_ATAN2, _COS, _SIN = (np.frompyfunc(f, k, 1) for f, k in ((math.atan2, 2), (math.cos, 1), (math.sin, 1)))


def _floats(values) -> np.ndarray:
    return np.asarray(values, dtype=float)


def formation_errors(q_l, u_l, q_f, L_d, psi_d, reverse=False) -> np.ndarray:
    """The error e (4.6) of :func:`formation_error` at many samples at once (rows of ``q_l``,
    ``u_l``, ``q_f``; shape (n, 3)): the same arithmetic in the same order, elementwise, with
    ``math``'s functions, so the same bits. Raises ValueError where the desired point is at rest."""
    q_l, u_l, q_f = _floats(q_l), _floats(u_l), _floats(q_f)
    L = check_scalar(L_d, "L_d")
    th = q_l[:, 2]
    a = th + check_scalar(psi_d, "psi_d")
    c, s, ca, sa = (_floats(f(x)) for f, x in ((_COS, th), (_SIN, th), (_COS, a), (_SIN, a)))
    v, w = u_l[:, 0], u_l[:, 1]
    p0, p1 = q_l[:, 0] + L * ca, q_l[:, 1] + L * sa
    dp0, dp1 = v * c - L * w * sa, v * s + L * w * ca
    rest = ~(dp0 * dp0 + dp1 * dp1 > 1e-24)
    if rest.any():
        k = int(np.argmax(rest))
        raise ValueError(f"desired point is at rest at sample {k} (q_l={q_l[k].tolist()}, u_l={u_l[k].tolist()}): "
                         "theta_d and w_d of (4.4), (4.8) are undefined")
    wrap = lambda angle: _floats(_ATAN2(_SIN(angle), _COS(angle)))
    th_d = wrap(_floats(_ATAN2(dp1, dp0)) + (1.0 if reverse else 0.0) * math.pi)
    th_f = q_f[:, 2]
    cf, sf = _floats(_COS(th_f)), _floats(_SIN(th_f))
    dx, dy = p0 - q_f[:, 0], p1 - q_f[:, 1]
    return np.stack([cf * dx + sf * dy, -sf * dx + cf * dy, wrap(th_d - th_f)], axis=1)


def feedforward(e, v_d, w_d):
    """Feed-forward velocity u_d = [v_d cos theta_e, w_d] of (4.9)."""
    return np.array([v_d * math.cos(e[2]), w_d])


def error_dynamics(e, v_d, w_d, u, delta=(0.0, 0.0)):
    """Nonlinear error dynamics (4.7) for the commanded velocity u = (v, w)
    and input disturbance delta (4.3); cos/sin of theta_e (see module doc)."""
    x_e, y_e, th_e = e
    v = u[0] + delta[0]
    w = u[1] + delta[1]
    return np.array(
        [
            v_d * math.cos(th_e) - v + y_e * w,
            v_d * math.sin(th_e) - x_e * w,
            w_d - w,
        ]
    )


def linearise(v_d, w_d):
    """(A_c, B_c) of (4.11): (4.10) linearised at e = 0, u_c = 0."""
    v = check_scalar(v_d, "v_d")
    w = check_scalar(w_d, "w_d")
    A_c = np.array([[0.0, w, 0.0], [-w, 0.0, v], [0.0, 0.0, 0.0]])
    B_c = np.array([[-1.0, 0.0], [0.0, 0.0], [0.0, -1.0]])
    return A_c, B_c


def discretise(A_c, B_c, Ts, method="euler"):
    """(A, B) of (A_c, B_c) sampled at Ts by ``control.sample_system``:
    "euler" gives A = I + A_c Ts, B = B_c Ts (4.13); "zoh" the exact ZOH."""
    Ts = check_scalar(Ts, "Ts", positive=True)
    method = check_discretisation(method)
    A_c = np.asarray(A_c, dtype=float)
    B_c = np.asarray(B_c, dtype=float)
    n, m = B_c.shape
    import control  # the reference path only: importing python-control costs seconds

    sysc = control.ss(A_c, B_c, np.eye(n), np.zeros((n, m)))
    sysd = control.sample_system(sysc, Ts, method=method)
    return np.array(sysd.A, dtype=float), np.array(sysd.B, dtype=float)


def discrete_error_model(v_d, w_d, Ts, method="euler"):
    """(A, B) of (4.13): (4.11) at (v_d, w_d), discretised at Ts in closed form
    (:func:`.discretisation.discrete_matrices`; equal to ``discretise(*linearise(v_d, w_d),
    Ts, method)`` to rounding)."""
    return discrete_matrices(v_d, w_d, Ts, method)
