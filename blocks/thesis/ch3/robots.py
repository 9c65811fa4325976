"""Chapter 3's robots for N followers at once, vectorised (see :mod:`.signals` for the layout).

* :class:`DynamicRobots`        (3.2)-(3.4): wheel torques and the uncertainty ``Delta`` of (3.2) in,
  head position ``z`` (3.5), head velocity ``v`` and body state out;
* :class:`InputTransformation`  (3.8): desired head accelerations -> wheel torques (direct feedthrough);
* :class:`DoubleIntegrators`    (3.9): ``dz/dt = v``, ``dv/dt = u + delta``.

The physics is :func:`blocks.robots.models.dynamic_robot`'s, hand-written here in numpy for
speed and tied to the sympy model by a test. The uncertainty ``Delta = [D_x, D_y, D_theta]``
of (3.2) enters the physical model (``DynamicRobots.Delta``), uniformly distributed on
[-0.025, 0.025] as section 3.4 states; through (3.10) it is a much larger ``delta`` on (3.9);
:class:`DoubleIntegrators` takes ``delta`` directly.
"""

from __future__ import annotations

import numpy as np

from ...core import Block, Port, check_parameter
from ...robots.dynamics import RobotParameters
from .signals import network_signal, robot_count

__all__ = ["DynamicRobots", "InputTransformation", "DoubleIntegrators"]


class DynamicRobots(Block):
    """N differential-drive robots (3.2)-(3.4), state per robot ``(z_x, z_y, theta, nu, omega)``.

    The state is the head point ``z`` (3.5) (the controlled point), the heading
    and the body velocities ``U = [nu, omega]``. With ``Mbar = diag(m, I - m d^2)``
    and ``Bbar = (1/r)[[1, 1], [R, -R]]``::

        dz/dt = H(theta) U,  dtheta/dt = omega,  dU/dt = Mbar^{-1}(Bbar tau - J^T Delta)   (3.4)

    State layout: ``[z (2N, robot-major), theta (N), nu (N), omega (N)]``.
    Inputs ``tau`` (2N, [tau_l, tau_r] per robot), ``Delta`` (3N, [D_x, D_y, D_theta]
    per robot). Outputs (no feedthrough) ``z`` (2N), ``v`` (2N), ``body`` (3N).
    """

    def __init__(self, n: int, z0, theta0=0.0, params: RobotParameters | None = None, body0=None):
        self.n = robot_count(check_parameter(self, "n", n, integer=True, low=1))
        self.p = params or RobotParameters()
        self.z0 = network_signal("z0", check_parameter(self, "z0", z0, shape=None), self.n)
        self.theta0 = np.broadcast_to(np.asarray(check_parameter(self, "theta0", theta0, shape=None), float),
                                      (self.n,)).copy()
        self.U0 = (np.zeros((self.n, 2)) if body0 is None
                   else network_signal("body0", check_parameter(self, "body0", body0, shape=None), self.n))
        self.n_states = 5 * self.n
        N = self.n
        self.set_ports(
            inputs=[Port("tau", 2 * N, "N.m", "wheel torques [tau_l, tau_r] per robot"),
                    Port("Delta", 3 * N, None, "uncertainty [D_x, D_y, D_theta] of (3.2) per robot")],
            outputs=[Port("z", 2 * N, "m", "head positions", depends_on=()),
                     Port("v", 2 * N, "m/s", "head velocities", depends_on=()),
                     Port("body", 3 * N, None, "[theta (N), nu (N), omega (N)]", depends_on=())])
        p = self.p
        self._kn, self._kw = 1.0 / (p.r * p.m), p.R / (p.r * p.reduced_inertia)

    def initial_state(self):
        return np.concatenate([self.z0.ravel(), self.theta0, self.U0[:, 0], self.U0[:, 1]])

    def compute_outputs(self, t, x, u):
        x = np.asarray(x, dtype=float)
        N, d = self.n, self.p.d
        th, nu, w = x[2 * N:3 * N], x[3 * N:4 * N], x[4 * N:]
        c, s = np.cos(th), np.sin(th)
        v = np.empty(2 * N)
        v[0::2] = c * nu - d * s * w
        v[1::2] = s * nu + d * c * w
        return x[:2 * N], v, x[2 * N:]

    def derivatives(self, t, x, u):
        x = np.asarray(x, dtype=float)
        tau = np.asarray(u[0], dtype=float)
        D = np.asarray(u[1], dtype=float)
        N, p = self.n, self.p
        th, nu, w = x[2 * N:3 * N], x[3 * N:4 * N], x[4 * N:]
        c, s = np.cos(th), np.sin(th)
        tl, tr = tau[0::2], tau[1::2]
        Dx, Dy, Dt = D[0::3], D[1::3], D[2::3]
        dnu = self._kn * (tl + tr) - (c * Dx + s * Dy) / p.m
        dw = self._kw * (tl - tr) - (-p.d * s * Dx + p.d * c * Dy + Dt) / p.reduced_inertia
        dx = np.empty(5 * N)
        dx[0:2 * N:2] = c * nu - p.d * s * w
        dx[1:2 * N:2] = s * nu + p.d * c * w
        dx[2 * N:3 * N] = w
        dx[3 * N:4 * N] = dnu
        dx[4 * N:] = dw
        return dx


class InputTransformation(Block):
    """(3.8) for N robots: ``tau = (H Mbar^{-1} Bbar)^{-1} (u - sigma)``.

    Inputs ``u`` (2N desired head accelerations), ``body`` (3N, from
    :class:`DynamicRobots`); output ``tau`` (2N). With the nominal model the
    head then moves as the double integrator (3.9) (``Delta`` gives (3.10)).
    """

    def __init__(self, n: int, params: RobotParameters | None = None):
        self.n = robot_count(check_parameter(self, "n", n, integer=True, low=1))
        self.p = params or RobotParameters()
        N = self.n
        self.set_ports(inputs=[Port("u", 2 * N, "m/s2", "desired head accelerations"),
                               Port("body", 3 * N, None, "[theta, nu, omega]")],
                       outputs=[Port("tau", 2 * N, "N.m", "wheel torques [tau_l, tau_r]")])

    def compute_outputs(self, t, x, u):
        a = np.asarray(u[0], dtype=float)
        b = np.asarray(u[1], dtype=float)
        N, p = self.n, self.p
        th, nu, w = b[:N], b[N:2 * N], b[2 * N:]
        c, s = np.cos(th), np.sin(th)
        # u - sigma (3.7), then [a_nu, a_w] = H^{-1}(u - sigma)
        ex = a[0::2] + nu * w * s + p.d * w * w * c
        ey = a[1::2] - nu * w * c + p.d * w * w * s
        a_nu = c * ex + s * ey
        a_w = (-s * ex + c * ey) / p.d
        k = p.reduced_inertia / p.R
        tau = np.empty(2 * N)
        tau[0::2] = 0.5 * p.r * (p.m * a_nu + k * a_w)
        tau[1::2] = 0.5 * p.r * (p.m * a_nu - k * a_w)
        return (tau,)


class DoubleIntegrators(Block):
    """(3.9) for N robots: state ``[z (2N), v (2N)]``; inputs ``u``, ``delta`` (2N each)."""

    def __init__(self, n: int, z0, v0=None):
        self.n = robot_count(check_parameter(self, "n", n, integer=True, low=1))
        self.z0 = network_signal("z0", check_parameter(self, "z0", z0, shape=None), self.n)
        self.v0 = (np.zeros((self.n, 2)) if v0 is None
                   else network_signal("v0", check_parameter(self, "v0", v0, shape=None), self.n))
        self.n_states = 4 * self.n
        N = self.n
        self.set_ports(inputs=[Port("u", 2 * N, "m/s2", "head accelerations"),
                               Port("delta", 2 * N, "m/s2", "lumped uncertainty delta (3.9)")],
                       outputs=[Port("z", 2 * N, "m", depends_on=()),
                                Port("v", 2 * N, "m/s", depends_on=())])

    def initial_state(self):
        return np.concatenate([self.z0.ravel(), self.v0.ravel()])

    def compute_outputs(self, t, x, u):
        x = np.asarray(x, dtype=float)
        return x[:2 * self.n], x[2 * self.n:]

    def derivatives(self, t, x, u):
        x = np.asarray(x, dtype=float)
        return np.concatenate([x[2 * self.n:], np.asarray(u[0], float) + np.asarray(u[1], float)])
