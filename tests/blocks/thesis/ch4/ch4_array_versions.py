"""Chapter 4's per-sample functions as they were before their per-sample paths were rewritten on
Python floats and fewer numpy calls (commit e32dda7), kept as plain functions so that the rewritten
ones are compared with them, bit for bit, at random inputs."""

import math

import numpy as np


def check_vector(value, n, name):
    v = np.asarray(value, dtype=float)
    if v.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got shape {v.shape}: {value!r}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return v


def _wrap(angle):
    return math.atan2(math.sin(angle), math.cos(angle))


def desired_motion(q_l, u_l, L_d, psi_d, du_l=(0.0, 0.0)):
    x_l, y_l, th = check_vector(q_l, 3, "q_l")
    v, w = check_vector(u_l, 2, "u_l")
    dv, dw = check_vector(du_l, 2, "du_l")
    L = float(L_d)
    a = th + float(psi_d)
    c, s, ca, sa = math.cos(th), math.sin(th), math.cos(a), math.sin(a)
    p = np.array([x_l + L * ca, y_l + L * sa])
    dp = np.array([v * c - L * w * sa, v * s + L * w * ca])
    ddp = np.array([dv * c - v * w * s - L * dw * sa - L * w * w * ca,
                    dv * s + v * w * c + L * dw * ca - L * w * w * sa])
    return p, dp, ddp


def formation_error(q_l, u_l, q_f, L_d, psi_d, du_l=(0.0, 0.0), reverse=False):
    """(e, v_d, w_d, q_d)."""
    x_f, y_f, th_f = check_vector(q_f, 3, "q_f")
    p, dp, ddp = desired_motion(q_l, u_l, L_d, psi_d, du_l)
    speed2 = float(dp @ dp)
    kappa = 1.0 if reverse else 0.0
    th_d = _wrap(math.atan2(dp[1], dp[0]) + kappa * math.pi)
    v_d = (-1.0 if reverse else 1.0) * math.sqrt(speed2)
    w_d = float(dp[0] * ddp[1] - dp[1] * ddp[0]) / speed2
    c, s = math.cos(th_f), math.sin(th_f)
    dx, dy = p[0] - x_f, p[1] - y_f
    e = np.array([c * dx + s * dy, -s * dx + c * dy, _wrap(th_d - th_f)])
    return e, v_d, w_d, np.array([p[0], p[1], th_d])


def reference_sliding_trajectory(s, q_s, eps, Ts, Np):
    out = np.empty((Np, len(s)))
    cur = np.asarray(s, dtype=float)
    for p in range(Np):
        cur = np.asarray(cur, dtype=float)
        cur = cur - Ts * (q_s @ cur) - Ts * (eps @ np.sign(cur))
        out[p] = cur
    return out


def dpsm_matrices(A, B, C, Q, R, CB_inv, Np, Nc, equivalent):
    """F, H, G, K_eq, M_e, M_s, P_e, P_s of DPSM (4.21)-(4.25) at (A, B), as the old ``_rebuild``."""
    M = 2
    CAp = [C]
    for _ in range(Np):
        CAp.append(CAp[-1] @ A)
    F = np.vstack(CAp[1:])
    H = np.zeros((M * Np, M * Nc))
    for p in range(1, Np + 1):
        for i in range(p):
            j = min(i, Nc - 1)
            H[M * (p - 1) : M * p, M * j : M * (j + 1)] += CAp[p - 1 - i] @ B
    G = H.T @ Q @ H + R
    G = 0.5 * (G + G.T)
    L = np.linalg.cholesky(G)
    K_eq = -CB_inv @ (C @ (A - np.eye(3))) if equivalent == "hold" else -CB_inv @ (C @ A)
    HtQ = H.T @ Q
    M_e = HtQ @ F - R @ np.tile(K_eq, (Nc, 1))
    Linv = np.linalg.inv(L)
    Ginv = Linv.T @ Linv
    return dict(F=F, H=H, G=G, K_eq=K_eq, M_e=M_e, M_s=HtQ, P_e=-Ginv @ M_e, P_s=Ginv @ HtQ)
