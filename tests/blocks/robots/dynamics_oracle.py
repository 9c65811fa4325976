"""A test oracle: the chapter 3 robot hand-written in numpy, (3.1)-(3.10) for any leading axes, against
which the sympy model (:func:`blocks.robots.models.dynamic_robot`, the one source of the physics) and the
formation blocks of chapter 3 are tested at random states and inputs. Not part of the library: the
library's robots are the sympy models."""

from __future__ import annotations

import numpy as np

from blocks.checks import last_axis_pair as _last2
from blocks.robots.parameters import RobotParameters

__all__ = ["RobotParameters", "kinematic_matrix", "dynamic_matrices", "head_jacobian", "head_velocity",
           "body_velocity", "drift_acceleration", "input_gain", "torques_from_acceleration",
           "acceleration_from_torques", "equivalent_disturbance", "double_integrator_derivative"]


def kinematic_matrix(theta, d: float) -> np.ndarray:
    """``J(q)`` (3.1), shape ``(..., 3, 2)``: ``dq/dt = J [nu, omega]``."""
    c, s = np.cos(theta), np.sin(theta)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([c, -d * s], -1), np.stack([s, d * c], -1), np.stack([z, o], -1)], -2)


def dynamic_matrices(theta, theta_dot, p: RobotParameters):
    """``M(q)``, ``V_m(q, dq)``, ``B(q)`` of (3.2), shapes ``(..., 3, 3)``, ``(..., 3, 3)``, ``(..., 3, 2)``."""
    theta = np.asarray(theta, dtype=float)
    w = np.broadcast_to(np.asarray(theta_dot, dtype=float), theta.shape)
    c, s = np.cos(theta), np.sin(theta)
    z, o = np.zeros_like(c), np.ones_like(c)
    md = p.m * p.d
    M = np.stack([np.stack([p.m * o, z, md * s], -1),
                  np.stack([z, p.m * o, -md * c], -1),
                  np.stack([md * s, -md * c, p.I * o], -1)], -2)
    V = np.stack([np.stack([z, z, md * w * c], -1),
                  np.stack([z, z, md * w * s], -1),
                  np.stack([z, z, z], -1)], -2)
    B = np.stack([np.stack([c, c], -1), np.stack([s, s], -1), np.stack([p.R * o, -p.R * o], -1)], -2) / p.r
    return M, V, B


def head_jacobian(theta, d: float) -> np.ndarray:
    """``H(theta)`` (3.5), shape ``(..., 2, 2)``; ``det H = d``."""
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([np.stack([c, -d * s], -1), np.stack([s, d * c], -1)], -2)


def head_velocity(theta, nu, omega, d: float) -> np.ndarray:
    """``v = H(theta) [nu, omega]`` (3.5), shape ``(..., 2)``."""
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([c * nu - d * s * omega, s * nu + d * c * omega], -1)


def body_velocity(v, theta, d: float) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of (3.5): ``(nu, omega) = H^{-1}(theta) v`` for ``v`` of shape ``(..., 2)``."""
    v = _last2("v", v)
    c, s = np.cos(theta), np.sin(theta)
    return c * v[..., 0] + s * v[..., 1], (-s * v[..., 0] + c * v[..., 1]) / d


def drift_acceleration(theta, nu, omega, d: float) -> np.ndarray:
    """``sigma = dH/dt [nu, omega]`` (3.7), shape ``(..., 2)``::

        sigma_1 = -nu w sin(theta) - d w^2 cos(theta)
        sigma_2 =  nu w cos(theta) - d w^2 sin(theta)
    """
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([-nu * omega * s - d * omega**2 * c, nu * omega * c - d * omega**2 * s], -1)


def input_gain(theta, p: RobotParameters) -> np.ndarray:
    """``G = H Mbar^{-1} Bbar`` (3.6), ``(..., 2, 2)``, with ``Mbar = diag(m, I - m d^2)``
    and ``Bbar = J^T B = (1/r) [[1, 1], [R, -R]]`` (3.3)."""
    P = np.array([[1 / p.m, 1 / p.m], [p.R / p.reduced_inertia, -p.R / p.reduced_inertia]]) / p.r
    return head_jacobian(theta, p.d) @ P


def torques_from_acceleration(u, theta, nu, omega, p: RobotParameters) -> np.ndarray:
    """Wheel torques ``[tau_l, tau_r]`` (3.8) giving head acceleration ``u`` (3.9).

        tau = (H Mbar^{-1} Bbar)^{-1} (u - sigma)                              (3.8)

    Closed form, with ``[a_nu, a_w] = H^{-1} (u - sigma)`` the body accelerations::

        tau_l = r/2 (m a_nu + (I - m d^2) a_w / R)
        tau_r = r/2 (m a_nu - (I - m d^2) a_w / R)
    """
    u = _last2("u", u)
    a_nu, a_w = body_velocity(u - drift_acceleration(theta, nu, omega, p.d), theta, p.d)
    k = p.reduced_inertia / p.R
    return 0.5 * p.r * np.stack([p.m * a_nu + k * a_w, p.m * a_nu - k * a_w], -1)


def acceleration_from_torques(tau, theta, nu, omega, p: RobotParameters, disturbance=None) -> np.ndarray:
    """Head acceleration (3.6) under torques ``tau`` and disturbance ``Delta`` ``(..., 3)``::

        dU/dt = Mbar^{-1} (Bbar tau - J^T Delta)                               (3.4)
        d2[x, y]/dt2 = H dU/dt + sigma                                         (3.6)

    With ``tau`` from (3.8) this is ``u + delta`` (3.9)-(3.10).
    """
    tau = _last2("tau", tau)
    du = np.stack([(tau[..., 0] + tau[..., 1]) / (p.r * p.m),
                   p.R * (tau[..., 0] - tau[..., 1]) / (p.r * p.reduced_inertia)], -1)
    acc = (head_jacobian(theta, p.d) @ du[..., None])[..., 0] + drift_acceleration(theta, nu, omega, p.d)
    if disturbance is not None:
        acc = acc + equivalent_disturbance(disturbance, theta, p)
    return acc


def equivalent_disturbance(disturbance, theta, p: RobotParameters) -> np.ndarray:
    """``delta = -H Mbar^{-1} J^T Delta`` (3.10), ``Delta = [D_x, D_y, D_theta]`` ``(..., 3)``.

    Note the scale: with section 3.4's robot, ``|D_theta| = 0.025`` alone gives
    ``|delta| = d * 0.025 / (I - m d^2)``, about 8.4 m/s^2.
    """
    D = np.asarray(disturbance, dtype=float)
    if D.shape[-1:] != (3,):
        raise ValueError(f"disturbance must have shape (..., 3), got {D.shape}")
    c, s = np.cos(theta), np.sin(theta)
    g_nu = (c * D[..., 0] + s * D[..., 1]) / p.m
    g_w = (-p.d * s * D[..., 0] + p.d * c * D[..., 1] + D[..., 2]) / p.reduced_inertia
    return -np.stack([c * g_nu - p.d * s * g_w, s * g_nu + p.d * c * g_w], -1)


def double_integrator_derivative(v, u, delta=None) -> tuple[np.ndarray, np.ndarray]:
    """Equivalent model (3.9): ``dz/dt = v``, ``dv/dt = u + delta``; returns ``(dz/dt, dv/dt)``."""
    v, u = _last2("v", v), _last2("u", u)
    return v.copy(), u + (0.0 if delta is None else _last2("delta", delta))
