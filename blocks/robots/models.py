"""The thesis' robot models as `SymbolicPlant` definitions.

* `unicycle`            kinematics (2.2) / (3.1) with look-ahead distance d;
* `differential_drive`  chapter 2 Euler-Lagrange dynamics (2.3)-(2.5) with the
                        disturbance torque of (2.4) and the parametric
                        uncertainty Delta_H of (2.29)-(2.30) as inputs;
* `dynamic_robot`       chapter 3 dynamics (3.2)-(3.4) with the uncertainty
                        vector Delta_i of (3.2) as an input.

`PLANTS` maps each name to its factory (keyword arguments set the parameter
defaults).  Readings of ambiguous passages are stated in each docstring.
"""

from __future__ import annotations

import math
from typing import Callable

import sympy as sp

from ..symbolic import Constraint, Input, Output, State, SymbolicParameter, SymbolicPlant

__all__ = ["unicycle", "differential_drive", "dynamic_robot", "PLANTS"]

_INF = math.inf


def _pose():
    """Pose states q = [x, y, theta] of the robot's reference point (2.2)."""
    x, y, th = sp.symbols("x y theta", real=True)
    states = [
        State(x, 0.0, "m", "x coordinate of the reference point in the global frame (O, X, Y)"),
        State(y, 0.0, "m", "y coordinate of the reference point in the global frame (O, X, Y)"),
        State(th, 0.0, "rad", "heading angle theta"),
    ]
    return (x, y, th), states


def _kinematics(th, v, w, d):
    """q' = J(q) U, eq. (2.2) / (3.1)."""
    return [sp.cos(th) * v - d * sp.sin(th) * w, sp.sin(th) * v + d * sp.cos(th) * w, w]


def _pose_output(x, y, th) -> Output:
    return Output("q", [x, y, th], unit=("m", "m", "rad"),
                  description=("pose x (2.2)", "pose y (2.2)", "pose theta (2.2)"))


def unicycle(d: float = 0.0, velocity_port: bool = False) -> SymbolicPlant:
    """Nonholonomic kinematics (2.2): q' = J(q) [v, w]^T.

    x' = v cos(theta) - d w sin(theta),  y' = v sin(theta) + d w cos(theta),
    theta' = w.  Inputs: linear velocity v (m/s) and angular velocity w (rad/s);
    output the pose q = [x, y, theta].  d (m) is the distance from the rear axle
    to the point (x, y) that the model tracks (the constraint (2.1)); d = 0 is
    the plain unicycle.  The thesis uses d = 0.1 m in 2.5.  ``velocity_port=True`` takes
    both velocities through one input port U = [v, w] (the ports of the fast copy
    :class:`blocks.robots.unicycle.Unicycle`).
    """
    (x, y, th), states = _pose()
    v, w = sp.symbols("v w", real=True)
    dd = sp.Symbol("d", real=True)
    return SymbolicPlant(
        name="unicycle",
        description="Nonholonomic unicycle kinematics with look-ahead distance d, thesis eq. (2.2)",
        states=states,
        inputs=([Input("U", [v, w], 0.0, ("m/s", "rad/s"), ("linear velocity nu", "angular velocity omega"))]
                if velocity_port else [Input("v", [v], 0.0, "m/s", "linear velocity nu"),
                                       Input("w", [w], 0.0, "rad/s", "angular velocity omega")]),
        outputs=[_pose_output(x, y, th)],
        parameters=[SymbolicParameter(dd, d, "m", 0.0, _INF, "distance d between the rear axle and the tracked point (2.1)")],
        derivatives=_kinematics(th, v, w, dd),
    )


def _body(m_default, I_default, R_default, r_default, d_default):
    """Shared parameters, states and reduced matrices of (2.4)/(3.3)."""
    (x, y, th), states = _pose()
    v, w = sp.symbols("v w", real=True)
    m, I, R, r, d = sp.symbols("m I R r d", real=True)
    states += [State(v, 0.0, "m/s", "linear velocity nu (body velocity U[1])"),
               State(w, 0.0, "rad/s", "angular velocity omega (body velocity U[2])")]
    params = [
        SymbolicParameter(m, m_default, "kg", 0.0, _INF, "robot mass m"),
        SymbolicParameter(I, I_default, "kg.m2", 0.0, _INF, "total moment of inertia I"),
        SymbolicParameter(R, R_default, "m", 0.0, _INF, "half of the robot width (the width is 2R)"),
        SymbolicParameter(r, r_default, "m", 0.0, _INF, "wheel radius r"),
        SymbolicParameter(d, d_default, "m", 0.0, _INF, "distance d between the rear axle and the tracked point"),
    ]
    constraints = [
        Constraint(sp.StrictGreaterThan(m, 0), "the mass m must be positive"),
        Constraint(sp.StrictGreaterThan(r, 0), "the wheel radius r must be positive"),
        Constraint(sp.StrictGreaterThan(I - m * d**2, 0),
                   "I - m d^2 > 0 is needed for the reduced inertia matrix M-bar = diag(m, I - m d^2) "
                   "of (2.5)/(3.3) to be invertible and positive definite"),
    ]
    M_bar = sp.diag(m, I - m * d**2)  # J^T M J, (2.5)
    B_bar = sp.Matrix([[1, 1], [R, -R]]) / r  # J^T B, (2.5)
    outputs = [_pose_output(x, y, th),
               Output("U", [v, w], unit=("m/s", "rad/s"), description=("linear velocity nu", "angular velocity omega"))]
    symbols = dict(x=x, y=y, th=th, v=v, w=w, m=m, I=I, R=R, r=r, d=d)
    return symbols, states, params, constraints, M_bar, B_bar, outputs


def differential_drive(m: float = 4.0, I: float = 3.7, R: float = 0.15, r: float = 0.03, d: float = 0.1,
                       disturbance: str = "torque") -> SymbolicPlant:
    """Chapter 2 robot dynamics (2.3)-(2.5) with the uncertainty of (2.29)-(2.30).

    States q = [x, y, theta] and U = [v, w]; q' = J(q) U (2.2) and

        U' = (H_bar + Delta_H) tau - H_bar tau_d,   H_bar = M_bar^-1 B_bar,

    M_bar = diag(m, I - m d^2), B_bar = (1/r) [[1, 1], [R, -R]] (2.5); V_bar = 0
    and friction neglected as in (2.5).  Inputs: wheel torques tau = [tau_l,
    tau_r] (N.m), disturbance tau_d = [tau_dl, tau_dr] and Delta_H (2x2 flattened
    row-major [dH11, dH12, dH21, dH22]; zero = nominal model).

    Readings: tau_d enters through B_bar as in (2.3)-(2.4) (tau_bar_d = B_bar
    tau_d on the left-hand side, hence the minus sign); ``disturbance=
    "acceleration"`` instead adds tau_d to U' directly as (2.30) writes it (then
    tau_d has units m/s2 and rad/s2).  Delta_H multiplies tau as in (2.30).  The
    third row of B in (2.3) gives w' proportional to R (tau_l - tau_r); the
    model follows the text.  Defaults are the values of 2.5: m = 4 kg,
    I = 3.7 kg m^2, R = 0.15 m, r = 0.03 m, d = 0.1 m.  I - m d^2 > 0 is enforced.
    """
    if disturbance not in ("torque", "acceleration"):
        raise ValueError(f"plant 'differential_drive': disturbance must be 'torque' or 'acceleration', "
                         f"got {disturbance!r}")
    s, states, params, constraints, M_bar, B_bar, outputs = _body(m, I, R, r, d)
    tau = sp.Matrix(sp.symbols("tau_l tau_r", real=True))
    tau_d = sp.Matrix(sp.symbols("tau_dl tau_dr", real=True))
    dH = sp.Matrix(2, 2, sp.symbols("dH11 dH12 dH21 dH22", real=True))
    H_bar = M_bar.inv() * B_bar
    if disturbance == "torque":
        dist_term, dist_units = -H_bar * tau_d, "N.m"
        dist_text = ("disturbance torque on the left wheel, enters through B_bar (2.4)",
                     "disturbance torque on the right wheel, enters through B_bar (2.4)")
    else:
        dist_term, dist_units = tau_d, ("m/s2", "rad/s2")
        dist_text = ("disturbance added to dv/dt (2.30)", "disturbance added to dw/dt (2.30)")
    U_dot = (H_bar + dH) * tau + dist_term
    h_units = ("1/(kg.m)", "1/(kg.m)", "rad/(kg.m2)", "rad/(kg.m2)")
    return SymbolicPlant(
        name="differential_drive",
        description="Differential-drive robot dynamics, thesis eqs. (2.2)-(2.5) with uncertainty (2.29)-(2.30)",
        states=states,
        inputs=[
            Input("tau", list(tau), 0.0, "N.m", ("left wheel torque tau_l (2.3)", "right wheel torque tau_r (2.3)")),
            Input("tau_d", list(tau_d), 0.0, dist_units, dist_text),
            Input("Delta_H", list(dH), 0.0, h_units,
                  tuple(f"uncertainty Delta_H[{i},{j}] of H (2.30), zero = nominal" for i in (1, 2) for j in (1, 2))),
        ],
        outputs=outputs,
        parameters=params,
        derivatives=_kinematics(s["th"], s["v"], s["w"], s["d"]) + list(U_dot),
        constraints=constraints,
    )


def dynamic_robot(m: float = 0.032, I: float = 1.7e-4, R: float = 0.0265, r: float = 0.02,
                  d: float = 0.04) -> SymbolicPlant:
    """Chapter 3 robot dynamics (3.2)-(3.4) with the uncertainty vector Delta_i.

    States q = [x, y, theta] (robot head, (3.1)) and U = [v, w];

        U' = M_bar^-1 B_bar tau - M_bar^-1 J^T(q) Delta          (3.4)

    with M_bar = J^T M J = diag(m, I - m d^2), B_bar = J^T B = (1/r)[[1, 1],
    [R, -R]], V_bar = 0 (3.3).  Inputs: wheel torques tau = [tau_l, tau_r] (N.m)
    and Delta = [Delta_x, Delta_y, Delta_theta] (N, N, N.m), the disturbances and
    uncertain dynamics of (3.2) (zero = nominal).  Outputs: pose q, body
    velocities U and the head velocity [x', y'] = H(theta) U of (3.5), the
    velocity of the double integrator (3.9).

    Readings: the parameters of 3.4 are the defaults, with I = 1.7^{-4} read as
    1.7e-4 kg m^2; the +-0.025 uniform uncertainty of 3.4 is a bound on Delta
    in (3.2) (physical units), not on delta of (3.9)-(3.10): feed it to the
    ``Delta`` input.  I - m d^2 > 0 is enforced (the text only asks != 0).
    """
    s, states, params, constraints, M_bar, B_bar, outputs = _body(m, I, R, r, d)
    th, v, w, dd = s["th"], s["v"], s["w"], s["d"]
    tau = sp.Matrix(sp.symbols("tau_l tau_r", real=True))
    Delta = sp.Matrix(sp.symbols("Delta_x Delta_y Delta_theta", real=True))
    J = sp.Matrix([[sp.cos(th), -dd * sp.sin(th)], [sp.sin(th), dd * sp.cos(th)], [0, 1]])
    M_inv = M_bar.inv()
    U_dot = M_inv * B_bar * tau - M_inv * J.T * Delta
    head_velocity = J[:2, :] * sp.Matrix([v, w])
    outputs.append(Output("v_xy", list(head_velocity), unit="m/s",
                          description=("head velocity v_x = dx/dt (3.5)", "head velocity v_y = dy/dt (3.5)")))
    return SymbolicPlant(
        name="dynamic_robot",
        description="Nonholonomic robot dynamics of chapter 3, thesis eqs. (3.1)-(3.5)",
        states=states,
        inputs=[
            Input("tau", list(tau), 0.0, "N.m", ("left wheel torque tau_l (3.2)", "right wheel torque tau_r (3.2)")),
            Input("Delta", list(Delta), 0.0, ("N", "N", "N.m"),
                  ("uncertainty Delta_x of (3.2)", "uncertainty Delta_y of (3.2)", "uncertainty Delta_theta of (3.2)")),
        ],
        outputs=outputs,
        parameters=params,
        derivatives=_kinematics(th, v, w, dd) + list(U_dot),
        constraints=constraints,
    )


PLANTS: dict[str, Callable[..., SymbolicPlant]] = {
    "unicycle": unicycle,
    "differential_drive": differential_drive,
    "dynamic_robot": dynamic_robot,
}
