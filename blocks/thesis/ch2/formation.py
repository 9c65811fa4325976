"""Leader-follower formation: desired posture, tracking error and backstepping law (thesis 2.3).

:class:`FormationError` is one block per follower.  Inputs: the leader's pose
``q_l`` and velocities ``U_l = [v_i, w_i]`` with their derivatives ``dU_l``, and
the follower's pose ``q`` and velocities ``U = [v_j, w_j]``.  One continuous
state: the virtual heading ``theta_j^d``, integrated from (2.12).

Equations (with theta_ij = theta_i - theta_j, phi = psi_d + theta_ij):

* desired posture (2.6), read with ``theta_i`` in the cosine (the printed
  ``theta_i^d`` is a typo)::

      x_d = x_i - d_l cos(theta_i) + L_d cos(psi_d + theta_i)
      y_d = y_i - d_l sin(theta_i) + L_d sin(psi_d + theta_i),  theta_d = theta_j^d

* error (2.10): ``e = R(theta_j) (q_d - q)`` for the position, ``theta_e =
  theta_j^d - theta_j`` (not wrapped: both are continuous states).
* error dynamics, re-derived from (2.10) (the printed (2.11) has sign/term
  typos; see THESIS-NOTES)::

      x_e' =  w_j y_e + v_i cos(theta_ij) - L_d w_i sin(phi) - v_j
      y_e' = -w_j x_e + v_i sin(theta_ij) + L_d w_i cos(phi) - d w_j
      theta_e' = theta_j^d' - w_j

  exact when the leader's point moves as ``p_i' = v_i [cos, sin](theta_i) + d_l
  w_i [-sin, cos](theta_i)`` (a (2.2) robot with look-ahead ``d_l``).
* virtual heading (2.12): ``theta_j^d' = (v_i sin(theta_ij) + L_d w_i cos(phi) + 2 k2 y_e) / d``.
* backstepping law (2.15)::

      v_c = k1 x_e + v_i cos(theta_ij) - L_d w_i sin(phi)
      w_c = (v_i sin(theta_ij) + L_d w_i cos(phi) + k2 y_e + k3 theta_e) / d

  With U = U_c this gives x_e' = w_j y_e - k1 x_e, y_e' = -w_j x_e - k2 y_e -
  k3 theta_e, theta_e' = (k2 y_e - k3 theta_e)/d, and for V1 of (2.33)
  ``V1' = -k1 x_e^2 - k2 y_e^2 - (k3^2/k2) theta_e^2`` (2.35 prints ``-k3
  theta_e^2`` for the last term; the derivation gives ``k3^2/k2``).

``dU_c/dt`` is analytic (output ``dU_c``): the chain rule on (2.15) with the
error dynamics above evaluated at the follower's *actual* velocities U, the
leader's velocity derivatives dU_l, and theta_ij' = w_i - w_j.  No filtered
derivative is involved; all inputs it uses are plant/reference outputs without
feedthrough, so no algebraic loop arises.

Readings (parameters):

* ``d`` is the follower's look-ahead distance (2.1)/(2.2), dividing in (2.12)
  and (2.15); ``d_leader`` is the offset of the leader's point in (2.6)-(2.9).
  The thesis writes the same ``d`` for both, i.e. a leader that is itself a
  (2.2) robot with look-ahead d.  When the leader is an ideal reference path
  (Circle, Sinusoid: tangent heading, d = 0 kinematics) use ``d_leader = 0``;
  then the error dynamics above stay exact.
* ``theta_d0``: initial value of the integrated virtual heading theta_j^d
  (default 0; the scenarios use the follower's initial heading, so theta_e(0) = 0).

The model (:func:`formation_model`) is written once in sympy; the block evaluates it.
"""

from __future__ import annotations

import math
from functools import cache

import sympy as sp

from ...core import Parameter, Port, check_parameter
from ...symbolic import Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant
from ...units import ACCELERATION, POSE, VELOCITY

__all__ = ["FormationError", "formation_model", "lyapunov_v1"]

_INF = math.inf


def lyapunov_v1(e, k2, k3, d):
    """V1 of (2.33): (x_e^2 + y_e^2)/2 + d k3 theta_e^2 / (2 k2) (floats or sympy expressions)."""
    xe, ye, the = e
    return 0.5 * (xe * xe + ye * ye) + d * k3 * the * the / (2.0 * k2)


@cache
def formation_model() -> SymbolicPlant:
    """(2.6), (2.10), (2.12), (2.15), (2.33) and the analytic dU_c/dt, as in the module docstring."""
    xi, yi, thi, vi, wi, dvi, dwi, xj, yj, thj, vj, wj, thd = sp.symbols(
        "x_i y_i theta_i v_i w_i dv_i dw_i x_j y_j theta_j v_j w_j theta_d", real=True)
    L, psi, k1, k2, k3, d, dl = sp.symbols("L_d psi_d k1 k2 k3 d d_leader", real=True)
    a = psi + thi
    xd = xi - dl * sp.cos(thi) + L * sp.cos(a)                            # (2.6)
    yd = yi - dl * sp.sin(thi) + L * sp.sin(a)
    c, s = sp.cos(thj), sp.sin(thj)
    dx, dy = xd - xj, yd - yj
    xe, ye, the = c * dx + s * dy, -s * dx + c * dy, thd - thj           # (2.10)
    tij = thi - thj
    phi = psi + tij
    ct, st, cp, sp_ = sp.cos(tij), sp.sin(tij), sp.cos(phi), sp.sin(phi)
    ff_w = vi * st + L * wi * cp                                         # shared by (2.12) and (2.15)
    vc = k1 * xe + vi * ct - L * wi * sp_                                # (2.15)
    wc = (ff_w + k2 * ye + k3 * the) / d
    dxe = wj * ye + vi * ct - L * wi * sp_ - vj                          # error dynamics at the actual U
    dye = -wj * xe + vi * st + L * wi * cp - d * wj
    dthd = (ff_w + 2 * k2 * ye) / d                                      # (2.12)
    dthe = dthd - wj
    dtij = wi - wj
    dvc = k1 * dxe + dvi * ct - vi * st * dtij - L * dwi * sp_ - L * wi * cp * dtij
    dwc = (dvi * st + vi * ct * dtij + L * dwi * cp - L * wi * sp_ * dtij + k2 * dye + k3 * dthe) / d
    return SymbolicPlant(
        name="formation_error",
        description="Leader-follower formation error and backstepping law, thesis (2.6)-(2.15), (2.33)",
        states=[State(thd, 0.0, "rad", "virtual heading theta_j^d (2.12)")],
        inputs=[Input("q_l", [xi, yi, thi], 0.0, ("m", "m", "rad")),
                Input("U_l", [vi, wi], 0.0, ("m/s", "rad/s")),
                Input("dU_l", [dvi, dwi], 0.0, ("m/s2", "rad/s2")),
                Input("q", [xj, yj, thj], 0.0, ("m", "m", "rad")),
                Input("U", [vj, wj], 0.0, ("m/s", "rad/s"))],
        outputs=[Output("e", [xe, ye, the], unit=("m", "m", "rad")),
                 Output("q_d", [xd, yd, thd], unit=("m", "m", "rad")),
                 Output("U_c", [vc, wc], unit=("m/s", "rad/s")),
                 Output("dU_c", [dvc, dwc], unit=("m/s2", "rad/s2")),
                 Output("V1", [lyapunov_v1((xe, ye, the), k2, k3, d)])],
        parameters=[SymbolicParameter(L, 1.0, "m", 0.0, _INF, "desired separation L_ij^d"),
                    SymbolicParameter(psi, 4.18879, "rad", description="desired bearing psi_ij^d"),
                    SymbolicParameter(k1, 10.0, "1/s", 0.0, _INF, "backstepping gain k1 (> 0)"),
                    SymbolicParameter(k2, 2.0, "1/s", 0.0, _INF, "backstepping gain k2 (> 0)"),
                    SymbolicParameter(k3, 5.0, "m/s", 0.0, _INF, "backstepping gain k3 (> 0)"),
                    SymbolicParameter(d, 0.1, "m", 0.0, _INF, "follower look-ahead distance (2.2) (> 0)"),
                    SymbolicParameter(dl, 0.1, "m", 0.0, _INF, "offset of the leader's point in (2.6)-(2.9)")],
        derivatives=[dthd],
    )


class FormationError(SymbolicBlock):
    """Desired follower posture (2.6), error (2.10), virtual heading (2.12) and law (2.15).

    Inputs ``q_l``, ``U_l``, ``dU_l`` (leader), ``q``, ``U`` (follower).  Outputs: ``e =
    [x_e, y_e, theta_e]``, ``q_d`` (desired posture), ``U_c = [v_c, w_c]`` (2.15), ``dU_c``
    (its analytic time derivative) and ``V1`` (2.33).  State: theta_j^d (2.12), from
    ``theta_d0``.  See the module docstring for the equations and readings.
    """

    L_d = Parameter(1.0, "m", low=0.0, doc="desired separation L_ij^d")
    psi_d = Parameter(4.18879, "rad", doc="desired bearing psi_ij^d")
    k1 = Parameter(10.0, "1/s", low=0.0, low_open=True)
    k2 = Parameter(2.0, "1/s", low=0.0, low_open=True)
    k3 = Parameter(5.0, "m/s", low=0.0, low_open=True)
    d = Parameter(0.1, "m", low=0.0, low_open=True, doc="follower look-ahead distance (2.2)")
    d_leader = Parameter(0.1, "m", low=0.0, doc="offset of the leader's point in (2.6)-(2.9)")
    inputs = (Port("q_l", 3, POSE, "leader pose [x_i, y_i, theta_i]"),
              Port("U_l", 2, VELOCITY, "leader velocities [v_i, w_i]"),
              Port("dU_l", 2, ACCELERATION, "leader velocity derivatives"),
              Port("q", 3, POSE, "follower pose [x_j, y_j, theta_j]"),
              Port("U", 2, VELOCITY, "follower velocities [v_j, w_j]"))
    outputs = (Port("e", 3, POSE, "formation error [x_e, y_e, theta_e] (2.10)"),
               Port("q_d", 3, POSE, "desired follower posture (2.6)", depends_on=("q_l",)),
               Port("U_c", 2, VELOCITY, "kinematic command [v_c, w_c] (2.15)"),
               Port("dU_c", 2, ACCELERATION, "analytic dU_c/dt"),
               Port("V1", 1, None, "Lyapunov function V1 (2.33)"))

    def __init__(self, L_d: float = 1.0, psi_d: float = 4.18879, k1: float = 10.0, k2: float = 2.0,
                 k3: float = 5.0, d: float = 0.1, d_leader: float | None = None, theta_d0: float = 0.0):
        self.L_d, self.psi_d, self.k1, self.k2, self.k3, self.d = (check_parameter(self, k, v) for k, v in (
            ("L_d", L_d), ("psi_d", psi_d), ("k1", k1), ("k2", k2), ("k3", k3), ("d", d)))
        self.d_leader = self.d if d_leader is None else check_parameter(self, "d_leader", d_leader)
        self.theta_d0 = check_parameter(self, "theta_d0", theta_d0)
        super().__init__(formation_model(), x0=[self.theta_d0], L_d=self.L_d, psi_d=self.psi_d, k1=self.k1,
                         k2=self.k2, k3=self.k3, d=self.d, d_leader=self.d_leader)
