"""Chapter 4's formation error (4.4)-(4.9) as sympy expressions.

The same equations as the numeric :func:`.error_model.formation_error` (the tests tie
the two at random poses and velocities), written for the symbolic DSM block
(:mod:`.dsm_model`):

    p_d     = p_l + L_d [cos(psi_d + theta_l), sin(psi_d + theta_l)]          (4.4)
    theta_d = atan2(dy_d, dx_d) + kappa pi                                    (4.4)
    e       = R(theta_f) (p_d - p_f),  theta_e = theta_d - theta_f wrapped      (4.6)
    v_d     = +-|dp_d|,  w_d = (dx_d ddy_d - dy_d ddx_d) / |dp_d|^2             (4.8)
    u_d     = [v_d cos theta_e, w_d]                                             (4.9)

with the leader's kinematics (4.2) giving dp_d, ddp_d from (v_l, w_l) and their
derivatives (dv_l, dw_l).  Exact rewrites keep the expressions (and their Jacobians)
small.  In the leader's frame the desired point moves with

    dp_d = R(theta_l) [a, b],       a = v_l - L_d w_l sin psi_d,  b = L_d w_l cos psi_d,
    ddp_d = R(theta_l) [da - w_l b, db + w_l a],   da = dv_l - L_d dw_l sin psi_d,
                                                   db = L_d dw_l cos psi_d,

(R(theta) = [[cos, -sin], [sin, cos]]), so |dp_d|^2 = a^2 + b^2 and, the cross product
being invariant under rotations,

    w_d = w_l + (a db - b da) / (a^2 + b^2)      (w_d = w_l for a leader at constant speed).

With D = theta_l - theta_f, the desired velocity in the follower's frame is
X = a cos D - b sin D, Y = a sin D + b cos D (X^2 + Y^2 = |dp_d|^2), and

* theta_e = atan2(Y, X) forward, atan2(-Y, -X) reverse: atan2(sin(theta_d - theta_f),
  cos(theta_d - theta_f)) (the wrap to (-pi, pi]) with sin and cos expanded and the
  common factor |dp_d| > 0 dropped;
* v_d cos theta_e = X in both directions (cos theta_e = +-X/|dp_d| and
  v_d = +-|dp_d|): the feed-forward speed is dp_d projected on the follower's heading.

Both agree with the numeric path (wrap(wrap(atan2(dy_d, dx_d) + kappa pi) - theta_f),
v_d cos(theta_e)) to rounding, except exactly on the branch cut theta_e = +-pi where
either sign is a valid wrap.  At a desired point at rest (|dp_d| = 0) w_d divides by
zero (the numeric path raises the ValueError naming it).
"""

from __future__ import annotations

from typing import NamedTuple

import sympy as sp

__all__ = ["ErrorEquations", "formation_error_equations"]


class ErrorEquations(NamedTuple):
    """e = [x_e, y_e, theta_e] (4.6), v_d, w_d (4.8), u_d (4.9): sympy expressions."""

    e: tuple
    v_d: sp.Expr
    w_d: sp.Expr
    u_d: tuple


def formation_error_equations(q_l, U_l, dU_l, q_f, L_d, psi_d, reverse=False) -> ErrorEquations:
    """(4.4)-(4.9) of the leader pose q_l, velocities U_l and accelerations dU_l (sympy
    expressions or numbers, e.g. 0 for a leader at constant speed), the follower pose q_f,
    separation L_d and bearing psi_d; ``reverse`` (kappa = 1) is structural."""
    x_l, y_l, th_l = q_l
    v, w = U_l
    dv, dw = dU_l
    x_f, y_f, th_f = q_f
    a = L_d * w * sp.sin(psi_d)
    a, b = v - a, L_d * w * sp.cos(psi_d)
    da, db = dv - L_d * dw * sp.sin(psi_d), L_d * dw * sp.cos(psi_d)
    speed2 = a**2 + b**2
    v_d = (-1 if reverse else 1) * sp.sqrt(speed2)
    w_d = w + (a * db - b * da) / speed2  # = w when dv = dw = 0
    D = th_l - th_f
    cD, sD = sp.cos(D), sp.sin(D)
    X = a * cD - b * sD
    Y = a * sD + b * cD
    th_e = sp.atan2(-Y, -X) if reverse else sp.atan2(Y, X)
    dx = x_l + L_d * sp.cos(th_l + psi_d) - x_f
    dy = y_l + L_d * sp.sin(th_l + psi_d) - y_f
    cf, sf = sp.cos(th_f), sp.sin(th_f)
    e = (cf * dx + sf * dy, -sf * dx + cf * dy, th_e)
    return ErrorEquations(e, v_d, w_d, (X, w_d))
