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
"""

from __future__ import annotations

from math import cos, sin

from ...core import Block, Parameter, Port, check_parameter
from ...units import ACCELERATION, POSE, VELOCITY

__all__ = ["FormationError", "lyapunov_v1"]


def lyapunov_v1(e, k2: float, k3: float, d: float) -> float:
    """V1 of (2.33): (x_e^2 + y_e^2)/2 + d k3 theta_e^2 / (2 k2)."""
    xe, ye, the = e
    return 0.5 * (xe * xe + ye * ye) + d * k3 * the * the / (2.0 * k2)


class FormationError(Block):
    """Desired follower posture (2.6), error (2.10), virtual heading (2.12) and law (2.15).

    Outputs: ``e = [x_e, y_e, theta_e]``, ``q_d`` (desired posture), ``U_c =
    [v_c, w_c]`` (2.15), ``dU_c`` (its analytic time derivative) and ``V1``
    (2.33).  See the module docstring for the equations and readings.
    """

    L_d = Parameter(1.0, "m", low=0.0, doc="desired separation L_ij^d")
    psi_d = Parameter(4.18879, "rad", doc="desired bearing psi_ij^d")
    k1 = Parameter(10.0, "1/s", low=0.0, low_open=True)
    k2 = Parameter(2.0, "1/s", low=0.0, low_open=True)
    k3 = Parameter(5.0, "m/s", low=0.0, low_open=True)
    d = Parameter(0.1, "m", low=0.0, low_open=True, doc="follower look-ahead distance (2.2)")
    d_leader = Parameter(0.1, "m", low=0.0, doc="offset of the leader's point in (2.6)-(2.9)")
    n_states = 1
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

    def initial_state(self):
        return [self.theta_d0]

    def _core(self, x, u):
        (xi, yi, thi), (vi, wi), (dvi, dwi), (xj, yj, thj), (vj, wj) = u
        thd = x[0]
        L, dl = self.L_d, self.d_leader
        a = self.psi_d + thi
        xd = xi - dl * cos(thi) + L * cos(a)
        yd = yi - dl * sin(thi) + L * sin(a)
        c, s = cos(thj), sin(thj)
        dx, dy = xd - xj, yd - yj
        xe, ye, the = c * dx + s * dy, -s * dx + c * dy, thd - thj
        tij = thi - thj
        phi = self.psi_d + tij
        ct, st, cp, sp = cos(tij), sin(tij), cos(phi), sin(phi)
        ff_w = vi * st + L * wi * cp          # shared by (2.12) and (2.15)
        return (xd, yd, thd, xe, ye, the, ct, st, cp, sp, ff_w, vi, wi, dvi, dwi, vj, wj)

    def compute_outputs(self, t, x, u):
        (xd, yd, thd, xe, ye, the, ct, st, cp, sp, ff_w, vi, wi, dvi, dwi, vj, wj) = self._core(x, u)
        k1, k2, k3, d, L = self.k1, self.k2, self.k3, self.d, self.L_d
        vc = k1 * xe + vi * ct - L * wi * sp
        wc = (ff_w + k2 * ye + k3 * the) / d
        # error dynamics at the actual follower velocities
        dxe = wj * ye + vi * ct - L * wi * sp - vj
        dye = -wj * xe + vi * st + L * wi * cp - d * wj
        dthd = (ff_w + 2.0 * k2 * ye) / d
        dthe = dthd - wj
        dtij = wi - wj
        dvc = k1 * dxe + dvi * ct - vi * st * dtij - L * dwi * sp - L * wi * cp * dtij
        dwc = (dvi * st + vi * ct * dtij + L * dwi * cp - L * wi * sp * dtij + k2 * dye + k3 * dthe) / d
        v1 = 0.5 * (xe * xe + ye * ye) + d * k3 * the * the / (2.0 * k2)
        return ([xe, ye, the], [xd, yd, thd], [vc, wc], [dvc, dwc], [v1])

    def derivatives(self, t, x, u):
        core = self._core(x, u)
        return [(core[10] + 2.0 * self.k2 * core[4]) / self.d]
