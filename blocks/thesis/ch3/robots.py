"""Chapter 3's robots for N followers at once (see :mod:`.signals` for the layout), written as equations.

* :class:`DynamicRobots`        (3.2)-(3.4): wheel torques and the uncertainty ``Delta`` of (3.2) in,
  head position ``z`` (3.5), head velocity ``v`` and body state out;
* :class:`InputTransformation`  (3.8): desired head accelerations -> wheel torques (direct feedthrough);
* :class:`DoubleIntegrators`    (3.9): ``dz/dt = v``, ``dv/dt = u + delta``.

One definition of the physics: :func:`blocks.robots.models.dynamic_robot`, the sympy model of
one robot. :func:`dynamic_robots_model` is N copies of it (indexed symbols, shared parameters
m, I, R, r, d); :func:`input_transformation_model` derives (3.8) from the same model (the head
acceleration ``d/dt H U`` is affine in the torques, ``G tau + sigma``, solved for ``tau``).
The blocks are :class:`~blocks.symbolic.SymbolicBlock` s of these models (built once per N,
cached) for N <= :data:`~.equations.SYMBOLIC_MAX_ROBOTS`; above it they keep the hand-written
numpy path of :mod:`blocks.robots.dynamics` (``model`` is then None; the equations still exist,
``*_model(n)``; ``tests/blocks/thesis/test_ch3_equations.py`` ties both paths together).
The uncertainty ``Delta = [D_x, D_y, D_theta]`` of (3.2) enters the physical model
(``DynamicRobots.Delta``), uniformly distributed on [-0.025, 0.025] as section 3.4 states;
through (3.10) it is a much larger ``delta`` on (3.9); :class:`DoubleIntegrators` takes
``delta`` directly.
"""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from ...core import Block, Port, check_parameter
from ...robots.dynamics import RobotParameters
from ...robots.models import dynamic_robot
from ...symbolic import Input, Output, State, SymbolicBlock, SymbolicPlant
from .equations import declared_ports, indexed, wants_equations
from .signals import network_signal, robot_count

__all__ = ["DynamicRobots", "InputTransformation", "DoubleIntegrators", "dynamic_robots_model",
           "input_transformation_model", "double_integrators_model"]


def _robot_params(p: RobotParameters) -> dict:
    return dict(m=p.m, I=p.I, R=p.R, r=p.r, d=p.d)


@functools.cache
def _one_robot():
    """The single robot of chapter 3 (states x, y, theta, v, w; inputs tau, Delta), and
    its head velocity H U (3.5) and head acceleration G tau + sigma (3.6)."""
    one = dynamic_robot()
    x = sp.Matrix(one.state_symbols)
    f = sp.Matrix(one.derivative_expressions)
    head = sp.Matrix(next(o for o in one.outputs if o.name == "v_xy").expressions)
    acc = head.jacobian(x) * f  # d/dt (H U) along (3.4)
    return one, head, acc


@functools.cache
def dynamic_robots_model(n: int) -> SymbolicPlant:
    """N robots (3.2)-(3.4): :func:`~blocks.robots.models.dynamic_robot` with per-robot symbols.

    States ``[x_1, y_1, .., x_N, y_N, theta_1..N, nu_1..N, omega_1..N]``; inputs ``tau``
    (``[tau_l, tau_r]`` per robot), ``Delta`` (``[D_x, D_y, D_theta]`` per robot); outputs
    ``z`` (head points), ``v`` (head velocities H U, (3.5)), ``body`` (``[theta, nu, omega]``).
    """
    one, head, _ = _one_robot()
    xs, ys, th, nu, om = (indexed(k, n) for k in ("x", "y", "theta", "nu", "omega"))
    tl, tr, dx, dy, dt = (indexed(k, n) for k in ("tau_l", "tau_r", "Delta_x", "Delta_y", "Delta_theta"))
    f, heads = [], []
    for i in range(n):
        sub = dict(zip(one.state_symbols + one.input_symbols,
                       (xs[i], ys[i], th[i], nu[i], om[i], tl[i], tr[i], dx[i], dy[i], dt[i])))
        f.append([e.xreplace(sub) for e in one.derivative_expressions])
        heads += [e.xreplace(sub) for e in head]
    states = ([State(s, 0.0, "m", f"head point {s.name[0]} of robot {s.name[2:]}") for i in range(n)
               for s in (xs[i], ys[i])] + [State(s, 0.0, "rad", "heading") for s in th]
              + [State(s, 0.0, "m/s", "linear velocity nu") for s in nu]
              + [State(s, 0.0, "rad/s", "angular velocity omega") for s in om])
    derivs = ([f[i][k] for i in range(n) for k in (0, 1)] + [f[i][2] for i in range(n)]
              + [f[i][3] for i in range(n)] + [f[i][4] for i in range(n)])
    return SymbolicPlant(
        name=f"dynamic_robots_{n}",
        description=f"{n} dynamic robots of chapter 3, thesis eqs. (3.2)-(3.5)",
        states=states,
        inputs=[Input("tau", [s for i in range(n) for s in (tl[i], tr[i])], 0.0, "N.m"),
                Input("Delta", [s for i in range(n) for s in (dx[i], dy[i], dt[i])], 0.0, None)],
        outputs=[Output("z", [s for i in range(n) for s in (xs[i], ys[i])], unit="m"),
                 Output("v", heads, unit="m/s"),
                 Output("body", th + nu + om, unit=None)],
        parameters=one.parameters, derivatives=derivs, constraints=one.constraints)


@functools.cache
def input_transformation_model(n: int) -> SymbolicPlant:
    """(3.8) for N robots, ``tau = G^{-1}(u - sigma)`` with ``G tau + sigma`` the head acceleration
    of :func:`~blocks.robots.models.dynamic_robot` at ``Delta = 0``: ``G = H P`` (3.6), ``H`` the
    head Jacobian (3.5), ``P = Mbar^{-1} Bbar`` the torque gain of (3.4), ``sigma = dH/dt U`` (3.7),
    all read off the model's expressions."""
    one, head, acc = _one_robot()
    x, y, th0, v0, w0 = one.state_symbols
    tau = sp.Matrix(one.input_symbols[:2])
    f = sp.Matrix(one.derivative_expressions)
    H = head.jacobian([v0, w0])  # (3.5): head velocity = H(theta) U
    P = f[3:5, :].jacobian(tau)  # Mbar^{-1} Bbar (3.4), so G = H P (3.6)
    sigma = acc.xreplace({s: 0 for s in one.input_symbols})  # dH/dt U (3.7)
    Hinv = (H.adjugate() / sp.trigsimp(H.det())).applyfunc(sp.trigsimp)
    a = sp.Matrix(sp.symbols("a_x a_y", real=True))
    body_acc = (Hinv * (a - sigma)).applyfunc(lambda e: sp.trigsimp(sp.expand(e)))  # [a_nu, a_w]
    sol = P.inv().applyfunc(sp.factor) * body_acc  # tau = (H P)^{-1} (u - sigma)   (3.8)
    ax, ay, th, nu, om = (indexed(k, n) for k in ("u_x", "u_y", "theta", "nu", "omega"))
    taus = []
    for i in range(n):
        sub = {a[0]: ax[i], a[1]: ay[i], th0: th[i], v0: nu[i], w0: om[i]}
        taus += [e.xreplace(sub) for e in sol]
    return SymbolicPlant(
        name=f"input_transformation_{n}",
        description=f"input transformation (3.8) of {n} dynamic robots of chapter 3",
        inputs=[Input("u", [s for i in range(n) for s in (ax[i], ay[i])], 0.0, "m/s2"),
                Input("body", th + nu + om, 0.0, None)],
        outputs=[Output("tau", taus, unit="N.m")],
        parameters=one.parameters, constraints=one.constraints)


@functools.cache
def double_integrators_model(n: int) -> SymbolicPlant:
    """(3.9) for N robots: states ``[z (2N), v (2N)]``, ``dz/dt = v``, ``dv/dt = u + delta``."""
    z, v = indexed("z", 2 * n), indexed("v", 2 * n)
    u, dl = indexed("u", 2 * n), indexed("delta", 2 * n)
    return SymbolicPlant(
        name=f"double_integrators_{n}",
        description=f"{n} double integrators, thesis eq. (3.9)",
        states=[State(s, 0.0, "m") for s in z] + [State(s, 0.0, "m/s") for s in v],
        inputs=[Input("u", u, 0.0, "m/s2"), Input("delta", dl, 0.0, "m/s2")],
        outputs=[Output("z", z, unit="m"), Output("v", v, unit="m/s")],
        derivatives=v + [a + b for a, b in zip(u, dl)])


class DynamicRobots(SymbolicBlock):
    """N differential-drive robots (3.2)-(3.4), state per robot ``(z_x, z_y, theta, nu, omega)``.

    The state is the head point ``z`` (3.5) (the controlled point), the heading
    and the body velocities ``U = [nu, omega]``. With ``Mbar = diag(m, I - m d^2)``
    and ``Bbar = (1/r)[[1, 1], [R, -R]]``::

        dz/dt = H(theta) U,  dtheta/dt = omega,  dU/dt = Mbar^{-1}(Bbar tau - J^T Delta)   (3.4)

    State layout: ``[z (2N, robot-major), theta (N), nu (N), omega (N)]``.
    Inputs ``tau`` (2N, [tau_l, tau_r] per robot), ``Delta`` (3N, [D_x, D_y, D_theta]
    per robot). Outputs (no feedthrough) ``z`` (2N), ``v`` (2N), ``body`` (3N).
    Equations: :func:`dynamic_robots_model` (parameters m, I, R, r, d of ``params``).
    """

    def __init__(self, n: int, z0, theta0=0.0, params: RobotParameters | None = None, body0=None):
        self.n = robot_count(check_parameter(self, "n", n, integer=True, low=1))
        self.p = params or RobotParameters()
        self.z0 = network_signal("z0", check_parameter(self, "z0", z0, shape=None), self.n)
        self.theta0 = np.broadcast_to(np.asarray(check_parameter(self, "theta0", theta0, shape=None), float),
                                      (self.n,)).copy()
        self.U0 = (np.zeros((self.n, 2)) if body0 is None
                   else network_signal("body0", check_parameter(self, "body0", body0, shape=None), self.n))
        N = self.n
        x0 = np.concatenate([self.z0.ravel(), self.theta0, self.U0[:, 0], self.U0[:, 1]])
        inputs = [Port("tau", 2 * N, "N.m", "wheel torques [tau_l, tau_r] per robot"),
                  Port("Delta", 3 * N, None, "uncertainty [D_x, D_y, D_theta] of (3.2) per robot")]
        outputs = [Port("z", 2 * N, "m", "head positions", depends_on=()),
                   Port("v", 2 * N, "m/s", "head velocities", depends_on=()),
                   Port("body", 3 * N, None, "[theta (N), nu (N), omega (N)]", depends_on=())]
        p = self.p
        if wants_equations(N):
            super().__init__(dynamic_robots_model(N), x0, **_robot_params(p))
            declared_ports(self, inputs, outputs)
            return
        self.model, self.x0, self.n_states = None, x0, 5 * N
        self.set_ports(inputs=inputs, outputs=outputs)
        self._kn, self._kw = 1.0 / (p.r * p.m), p.R / (p.r * p.reduced_inertia)

    def compute_outputs(self, t, x, u):
        if self.model is not None:
            return SymbolicBlock.compute_outputs(self, t, x, u)
        x = np.asarray(x, dtype=float)
        N, d = self.n, self.p.d
        th, nu, w = x[2 * N:3 * N], x[3 * N:4 * N], x[4 * N:]
        c, s = np.cos(th), np.sin(th)
        v = np.empty(2 * N)
        v[0::2] = c * nu - d * s * w
        v[1::2] = s * nu + d * c * w
        return x[:2 * N], v, x[2 * N:]

    def derivatives(self, t, x, u):
        if self.model is not None:
            return self._f(t, x, self._flat(u), self.params_values)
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


class InputTransformation(SymbolicBlock):
    """(3.8) for N robots: ``tau = (H Mbar^{-1} Bbar)^{-1} (u - sigma)``.

    Inputs ``u`` (2N desired head accelerations), ``body`` (3N, from
    :class:`DynamicRobots`); output ``tau`` (2N). With the nominal model the
    head then moves as the double integrator (3.9) (``Delta`` gives (3.10)).
    Equations: :func:`input_transformation_model`.
    """

    def __init__(self, n: int, params: RobotParameters | None = None):
        self.n = robot_count(check_parameter(self, "n", n, integer=True, low=1))
        self.p = params or RobotParameters()
        N = self.n
        inputs = [Port("u", 2 * N, "m/s2", "desired head accelerations"),
                  Port("body", 3 * N, None, "[theta, nu, omega]")]
        outputs = [Port("tau", 2 * N, "N.m", "wheel torques [tau_l, tau_r]")]
        if wants_equations(N):
            super().__init__(input_transformation_model(N), **_robot_params(self.p))
            declared_ports(self, inputs, outputs)
            return
        self.model = None
        self.set_ports(inputs=inputs, outputs=outputs)

    def compute_outputs(self, t, x, u):
        if self.model is not None:
            return SymbolicBlock.compute_outputs(self, t, x, u)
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


class DoubleIntegrators(SymbolicBlock):
    """(3.9) for N robots: state ``[z (2N), v (2N)]``; inputs ``u``, ``delta`` (2N each).

    Equations: :func:`double_integrators_model`."""

    def __init__(self, n: int, z0, v0=None):
        self.n = robot_count(check_parameter(self, "n", n, integer=True, low=1))
        self.z0 = network_signal("z0", check_parameter(self, "z0", z0, shape=None), self.n)
        self.v0 = (np.zeros((self.n, 2)) if v0 is None
                   else network_signal("v0", check_parameter(self, "v0", v0, shape=None), self.n))
        N = self.n
        x0 = np.concatenate([self.z0.ravel(), self.v0.ravel()])
        inputs = [Port("u", 2 * N, "m/s2", "head accelerations"),
                  Port("delta", 2 * N, "m/s2", "lumped uncertainty delta (3.9)")]
        outputs = [Port("z", 2 * N, "m", depends_on=()), Port("v", 2 * N, "m/s", depends_on=())]
        if wants_equations(N):
            super().__init__(double_integrators_model(N), x0)
            declared_ports(self, inputs, outputs)
            return
        self.model, self.x0, self.n_states = None, x0, 4 * N
        self.set_ports(inputs=inputs, outputs=outputs)

    def compute_outputs(self, t, x, u):
        if self.model is not None:
            return SymbolicBlock.compute_outputs(self, t, x, u)
        x = np.asarray(x, dtype=float)
        return x[:2 * self.n], x[2 * self.n:]

    def derivatives(self, t, x, u):
        if self.model is not None:
            return self._f(t, x, self._flat(u), self.params_values)
        x = np.asarray(x, dtype=float)
        return np.concatenate([x[2 * self.n:], np.asarray(u[0], float) + np.asarray(u[1], float)])
