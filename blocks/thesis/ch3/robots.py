"""Chapter 3's robots for N followers at once (see :mod:`.signals` for the layout), written as equations.

* :class:`DynamicRobots`        (3.2)-(3.4): wheel torques and the uncertainty ``Delta`` of (3.2) in,
  head position ``z`` (3.5), head velocity ``v`` and body state out;
* :class:`InputTransformation`  (3.8): desired head accelerations -> wheel torques (direct feedthrough);
* :class:`DoubleIntegrators`    (3.9): ``dz/dt = v``, ``dv/dt = u + delta``.

One definition of the physics: :func:`blocks.robots.models.dynamic_robot`, the sympy model of
one robot. :func:`one_dynamic_robot` renames it for chapter 3; :func:`dynamic_robots_model` is N
copies of it (:func:`~blocks.symbolic.replicate.replicate`: indexed symbols, shared parameters m, I,
R, r, d); :func:`one_input_transformation` derives (3.8) from the same model (the head acceleration
``d/dt H U`` is affine in the torques, ``G tau + sigma``, solved for ``tau``), replicated by
:func:`input_transformation_model`; :func:`one_double_integrator` is (3.9). The blocks are
:class:`~blocks.symbolic.SymbolicBlock` s of these models (built once per N, cached) for any N: up
to :data:`~.equations.SYMBOLIC_MAX_ROBOTS` robots the copies are written out (each its own C,
the scalar Python path), above it they are evaluated as one loop over the robots (a C ``for``
loop over one robot's statements; numpy arrays of the robots in Python), so a C text does not grow
with N. ``tests/blocks/thesis/ch3/test_ch3_equations.py`` ties both ways to each other and to the
hand-written physics of the test oracle ``tests/blocks/robots/dynamics_oracle.py``.
The uncertainty ``Delta = [D_x, D_y, D_theta]`` of (3.2) enters the physical model
(``DynamicRobots.Delta``), uniformly distributed on [-0.025, 0.025] as section 3.4 states;
through (3.10) it is a much larger ``delta`` on (3.9); :class:`DoubleIntegrators` takes
``delta`` directly.
"""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from ...core import Port, check_parameter
from ...robots.parameters import RobotParameters
from ...robots.models import dynamic_robot
from ...symbolic import Input, Output, State, SymbolicBlock, SymbolicPlant
from ...symbolic.derivation_cache import kept
from ...symbolic.replicate import STATES, replicate
from .equations import declared_ports, wants_equations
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


def _replicated(one, n: int, loop: bool | None, name: str, description: str, **kw) -> SymbolicPlant:
    """``one()`` replicated ``n`` times (:func:`~blocks.symbolic.replicate.replicate`, built once per
    structure). ``loop`` None: the copies of more than SYMBOLIC_MAX_ROBOTS robots are evaluated as one
    loop, fewer are written out (each copy's C of its own, the scalar Python path)."""
    loop = not wants_equations(n) if loop is None else bool(loop)
    return _built(one, n, loop, name, description, tuple(sorted(kw.items(), key=lambda item: item[0])))


@functools.cache
def _built(one, n, loop, name, description, kw):
    kw = dict(kw)
    if "groups" in kw:
        kw["groups"] = dict(kw["groups"])
    return replicate(one(), n, name, description, loop=loop, label="robot", **kw)


@functools.cache
def one_dynamic_robot() -> SymbolicPlant:
    """One robot of chapter 3 (3.2)-(3.5): states ``x, y`` (head point), ``theta, nu, omega``; inputs
    ``tau`` (``[tau_l, tau_r]``), ``Delta`` (``[D_x, D_y, D_theta]``); outputs ``z``, ``v`` (head velocity
    H U) and ``body`` (``[theta, nu, omega]``): :func:`~blocks.robots.models.dynamic_robot` renamed."""
    one, head, _ = _one_robot()
    x, y, th, v, w = one.state_symbols
    nu, om = sp.symbols("nu omega", real=True)
    sub = {v: nu, w: om}
    tl, tr, dx, dy, dt = one.input_symbols
    units = ("m", "m", "rad", "m/s", "rad/s")
    texts = ("head point x", "head point y", "heading", "linear velocity nu", "angular velocity omega")
    return SymbolicPlant(
        name="chapter3_robot", description="a dynamic robot of chapter 3, thesis eqs. (3.2)-(3.5)",
        states=[State(s, 0.0, u, d) for s, u, d in zip((x, y, th, nu, om), units, texts)],
        inputs=[Input("tau", (tl, tr), 0.0, "N.m"), Input("Delta", (dx, dy, dt), 0.0, None)],
        outputs=[Output("z", (x, y), unit="m"), Output("v", [e.xreplace(sub) for e in head], unit="m/s"),
                 Output("body", (th, nu, om), unit=None)],
        parameters=one.parameters, derivatives=[e.xreplace(sub) for e in one.derivative_expressions],
        constraints=one.constraints)


def dynamic_robots_model(n: int, loop: bool | None = None) -> SymbolicPlant:
    """N robots (3.2)-(3.4): :func:`one_dynamic_robot` replicated (per-robot symbols ``x_1``...,
    shared parameters m, I, R, r, d).

    States ``[x_1, y_1, .., x_N, y_N, theta_1..N, nu_1..N, omega_1..N]``; inputs ``tau``
    (``[tau_l, tau_r]`` per robot), ``Delta`` (``[D_x, D_y, D_theta]`` per robot); outputs
    ``z`` (head points), ``v`` (head velocities H U, (3.5)), ``body`` (``[theta, nu, omega]``).
    """
    return _replicated(one_dynamic_robot, n, loop, f"dynamic_robots_{n}",
                       f"{n} dynamic robots of chapter 3, thesis eqs. (3.2)-(3.5)",
                       groups=((STATES, (2, 1, 1, 1)), ("body", (1, 1, 1))))


def _torques_for(a) -> list:
    """``tau = (H P)^{-1} (a - sigma)`` (3.8) for the head acceleration ``a``, derived from
    :func:`_one_robot` (see :func:`one_input_transformation`)."""
    one, head, acc = _one_robot()
    x, y, th0, v0, w0 = one.state_symbols
    tau = sp.Matrix(one.input_symbols[:2])
    f = sp.Matrix(one.derivative_expressions)
    H = head.jacobian([v0, w0])  # (3.5): head velocity = H(theta) U
    P = f[3:5, :].jacobian(tau)  # Mbar^{-1} Bbar (3.4), so G = H P (3.6)
    sigma = acc.xreplace({s: 0 for s in one.input_symbols})  # dH/dt U (3.7)
    Hinv = (H.adjugate() / sp.trigsimp(H.det())).applyfunc(sp.trigsimp)
    body_acc = (Hinv * (sp.Matrix(a) - sigma)).applyfunc(lambda e: sp.trigsimp(sp.expand(e)))  # [a_nu, a_w]
    return list(P.inv().applyfunc(sp.factor) * body_acc)  # tau = (H P)^{-1} (u - sigma)   (3.8)


@functools.cache
def one_input_transformation() -> SymbolicPlant:
    """(3.8) for one robot, ``tau = G^{-1}(u - sigma)`` with ``G tau + sigma`` the head acceleration
    of :func:`~blocks.robots.models.dynamic_robot` at ``Delta = 0``: ``G = H P`` (3.6), ``H`` the
    head Jacobian (3.5), ``P = Mbar^{-1} Bbar`` the torque gain of (3.4), ``sigma = dH/dt U`` (3.7),
    all read off the model's expressions. Inputs ``u`` (``[u_x, u_y]``), ``body``
    (``[theta, nu, omega]``); output ``tau``."""
    one = _one_robot()[0]
    th0, v0, w0 = one.state_symbols[2:]
    a = sp.symbols("a_x a_y", real=True)
    sol = kept("chapter3.input_transformation", lambda: _torques_for(a))  # trigsimp: 0.4-0.6 s; read: 75 ms
    ux, uy, nu, om = sp.symbols("u_x u_y nu omega", real=True)
    sub = {a[0]: ux, a[1]: uy, v0: nu, w0: om}
    return SymbolicPlant(
        name="chapter3_input_transformation", description="input transformation (3.8) of a dynamic robot of chapter 3",
        inputs=[Input("u", (ux, uy), 0.0, "m/s2"), Input("body", (th0, nu, om), 0.0, None)],
        outputs=[Output("tau", [e.xreplace(sub) for e in sol], unit="N.m")],
        parameters=one.parameters, constraints=one.constraints)


def input_transformation_model(n: int, loop: bool | None = None) -> SymbolicPlant:
    """(3.8) for N robots: :func:`one_input_transformation` replicated; inputs ``u`` (2N, per robot),
    ``body`` (``[theta (N), nu (N), omega (N)]``), output ``tau`` (2N, per robot)."""
    return _replicated(one_input_transformation, n, loop, f"input_transformation_{n}",
                       f"input transformation (3.8) of {n} dynamic robots of chapter 3", groups=(("body", (1, 1, 1)),))


@functools.cache
def one_double_integrator() -> SymbolicPlant:
    """(3.9) for one robot: states ``z_x, z_y, v_x, v_y``, ``dz/dt = v``, ``dv/dt = u + delta``."""
    zx, zy, vx, vy, ux, uy, dx, dy = sp.symbols("z_x z_y v_x v_y u_x u_y delta_x delta_y", real=True)
    return SymbolicPlant(
        name="chapter3_double_integrator", description="a double integrator, thesis eq. (3.9)",
        states=[State(zx, 0.0, "m"), State(zy, 0.0, "m"), State(vx, 0.0, "m/s"), State(vy, 0.0, "m/s")],
        inputs=[Input("u", (ux, uy), 0.0, "m/s2"), Input("delta", (dx, dy), 0.0, "m/s2")],
        outputs=[Output("z", (zx, zy), unit="m"), Output("v", (vx, vy), unit="m/s")],
        derivatives=[vx, vy, ux + dx, uy + dy])


def _axis_index(name: str, i: int) -> str:
    """``z_x`` of robot i is ``z_{2i+1}``, ``z_y`` is ``z_{2i+2}`` (the flat (3.9) vectors' names)."""
    base, axis = name.rsplit("_", 1)
    return f"{base}_{2 * i + 1 + (axis == 'y')}"


def double_integrators_model(n: int, loop: bool | None = None) -> SymbolicPlant:
    """(3.9) for N robots: :func:`one_double_integrator` replicated; states ``[z (2N), v (2N)]``."""
    return _replicated(one_double_integrator, n, loop, f"double_integrators_{n}",
                       f"{n} double integrators, thesis eq. (3.9)", groups=((STATES, (2, 2)),), index_name=_axis_index)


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
        super().__init__(dynamic_robots_model(N), x0, **_robot_params(self.p))
        declared_ports(self, inputs, outputs)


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
        super().__init__(input_transformation_model(N), **_robot_params(self.p))
        declared_ports(self, inputs, outputs)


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
        super().__init__(double_integrators_model(N), x0)
        declared_ports(self, inputs, outputs)
