"""SymbolicPlant and the thesis plants: equations against hand-written formulas,
exact Jacobians against finite differences, dependency structure, validation."""

import math

import numpy as np
import pytest
import sympy as sp

from blocks.robots.models import PLANTS, differential_drive, dynamic_robot, unicycle
from blocks.symbolic import Constraint, Input, Output, SymbolicParameter, State, SymbolicPlant

RNG = np.random.default_rng(7)


from tests.example_plants import pendulum  # noqa: E402


def _point(plant):
    x = RNG.uniform(-1.0, 1.0, plant.n_states)
    u = RNG.uniform(-1.0, 1.0, plant.n_inputs)
    return list(x), list(u)


# ------------------------------------------------------------------- registry
def test_registry_names_match_plants():
    assert set(PLANTS) == {"unicycle", "differential_drive", "dynamic_robot"}
    for name, factory in PLANTS.items():
        plant = factory()
        assert isinstance(plant, SymbolicPlant) and plant.name == name
        assert plant.description


# -------------------------------------------------------- equations vs thesis
def test_unicycle_is_eq_2_2():
    plant = unicycle(d=0.1)
    num = plant.numeric()
    x, y, th = 0.3, -0.2, 0.7
    v, w = 1.3, -0.4
    d = 0.1
    J = np.array([[math.cos(th), -d * math.sin(th)], [math.sin(th), d * math.cos(th)], [0.0, 1.0]])
    np.testing.assert_allclose(num.derivatives([x, y, th], [v, w]), J @ [v, w], rtol=0, atol=1e-15)
    assert num.outputs([x, y, th], [v, w]) == [x, y, th]
    assert plant.parameter("d").default == 0.1 and unicycle().parameter("d").default == 0.0


def _reduced_matrices(m, I, R, r, d):
    M_bar = np.diag([m, I - m * d**2])
    B_bar = np.array([[1.0, 1.0], [R, -R]]) / r
    return M_bar, B_bar


def test_reduced_model_is_JT_M_J_of_eq_2_3():
    """(2.4)-(2.5): J^T M J = diag(m, I - m d^2), J^T B = (1/r)[[1,1],[R,-R]], V_bar = 0."""
    th, thd, m, I, R, r, d, t = sp.symbols("theta thetadot m I R r d t")
    M = sp.Matrix([[m, 0, m * d * sp.sin(th)], [0, m, -m * d * sp.cos(th)],
                   [m * d * sp.sin(th), -m * d * sp.cos(th), I]])
    Vm = sp.Matrix([[0, 0, m * d * thd * sp.cos(th)], [0, 0, m * d * thd * sp.sin(th)], [0, 0, 0]])
    B = sp.Matrix([[sp.cos(th), sp.cos(th)], [sp.sin(th), sp.sin(th)], [R, -R]]) / r
    J = sp.Matrix([[sp.cos(th), -d * sp.sin(th)], [sp.sin(th), d * sp.cos(th)], [0, 1]])
    J_dot = J.diff(th) * thd
    assert sp.simplify(J.T * M * J - sp.diag(m, I - m * d**2)) == sp.zeros(2, 2)
    assert sp.simplify(J.T * B - sp.Matrix([[1, 1], [R, -R]]) / r) == sp.zeros(2, 2)
    assert sp.simplify(J.T * (M * J_dot + Vm * J)) == sp.zeros(2, 2)


def test_differential_drive_is_eqs_2_4_and_2_29():
    plant = differential_drive()
    num = plant.numeric()
    m, I, R, r, d = 4.0, 3.7, 0.15, 0.03, 0.1  # values of 2.5
    assert num.params == {"m": m, "I": I, "R": R, "r": r, "d": d}
    M_bar, B_bar = _reduced_matrices(m, I, R, r, d)
    H = np.linalg.solve(M_bar, B_bar)
    q = [0.2, -0.1, 0.9]
    U = [0.5, -0.3]
    tau, tau_d = np.array([0.02, -0.01]), np.array([0.1 * math.cos(2.0), 0.1 * math.sin(2.0)])  # (2.40) at t=1
    dH = np.array([[0.2 * math.sin(1.0), 0.1 * math.cos(1.0)], [0.2 * math.sin(1.0), 0.3 * math.cos(1.0)]])  # (2.41)
    u = list(tau) + list(tau_d) + list(dH.ravel())
    dx = num.derivatives(q + U, u)
    th, v, w = q[2], U[0], U[1]
    np.testing.assert_allclose(dx[:3], [v * math.cos(th) - d * w * math.sin(th),
                                        v * math.sin(th) + d * w * math.cos(th), w], rtol=0, atol=1e-15)
    np.testing.assert_allclose(dx[3:], (H + dH) @ tau - H @ tau_d, rtol=1e-13, atol=0)
    np.testing.assert_allclose(num.outputs(q + U, u), q + U, rtol=0, atol=0)
    # the (2.30) reading: tau_d added to dU/dt directly
    alt = differential_drive(disturbance="acceleration").numeric()
    np.testing.assert_allclose(alt.derivatives(q + U, u)[3:], (H + dH) @ tau + tau_d, rtol=1e-13, atol=0)


def test_dynamic_robot_is_eqs_3_4_and_3_5():
    plant = dynamic_robot()
    num = plant.numeric()
    m, I, R, r, d = 0.032, 1.7e-4, 0.0265, 0.02, 0.04  # values of 3.4, I = 1.7^{-4} read as 1.7e-4
    assert num.params == {"m": m, "I": I, "R": R, "r": r, "d": d}
    M_bar, B_bar = _reduced_matrices(m, I, R, r, d)
    q, U = [0.1, 0.4, -0.6], [0.25, 0.3]
    tau, Delta = np.array([2e-4, -1e-4]), np.array([0.01, -0.02, 0.003])
    th = q[2]
    J = np.array([[math.cos(th), -d * math.sin(th)], [math.sin(th), d * math.cos(th)], [0.0, 1.0]])
    dx = num.derivatives(q + U, list(tau) + list(Delta))
    np.testing.assert_allclose(dx[:3], J @ U, rtol=0, atol=1e-15)
    expected = np.linalg.solve(M_bar, B_bar @ tau) - np.linalg.solve(M_bar, J.T @ Delta)
    np.testing.assert_allclose(dx[3:], expected, rtol=1e-12, atol=0)
    y = num.outputs(q + U, list(tau) + list(Delta))
    np.testing.assert_allclose(y, q + U + list(J[:2] @ U), rtol=0, atol=1e-15)  # q, U, (3.5)


def test_inertia_condition_is_enforced_with_a_clear_error():
    with pytest.raises(ValueError, match=r"differential_drive.*violate I - d\*\*2\*m > 0 \(m=4\.0, I=0\.01, d=0\.1\)"):
        differential_drive(I=0.01)
    with pytest.raises(ValueError, match=r"dynamic_robot.*I - d\*\*2\*m > 0.*d=0\.1"):
        dynamic_robot().numeric({"d": 0.1})


def test_parameter_range_error_names_plant_parameter_value_and_range():
    with pytest.raises(ValueError) as error:
        differential_drive().numeric({"m": -1.0})
    text = str(error.value)
    assert "differential_drive" in text and "'m'" in text and "-1.0" in text and "[0, inf] kg" in text
    with pytest.raises(ValueError, match=r"pendulum.*'L' = 200\.0 m is outside its range \[0\.01, 100\] m"):
        pendulum().numeric({"L": 200.0})
    with pytest.raises(ValueError, match=r"unknown parameter 'mass'"):
        differential_drive().numeric({"mass": 1.0})
    with pytest.raises(ValueError, match=r"'g' must be a number"):
        pendulum().numeric({"g": "heavy"})
    with pytest.raises(ValueError, match=r"'g' = nan"):
        pendulum().numeric({"g": float("nan")})
    with pytest.raises(ValueError, match="disturbance must be 'torque' or 'acceleration'"):
        differential_drive(disturbance="force")


# ------------------------------------------------------------------ numerics
@pytest.mark.parametrize("make", [unicycle, differential_drive, dynamic_robot, pendulum])
def test_jacobians_match_central_differences(make):
    plant = make()
    num = plant.numeric()
    x, u = _point(plant)
    if plant.name == "dynamic_robot":  # keep torques at the scale of the chapter 3 robot
        u = [1e-4 * v for v in u]
    jac = {"dfdx": num.dfdx(x, u), "dfdu": num.dfdu(x, u), "dgdx": num.dgdx(x, u), "dgdu": num.dgdu(x, u)}
    for fun, name_x, name_u in ((num.derivatives, "dfdx", "dfdu"), (num.outputs, "dgdx", "dgdu")):
        for name, base, other, is_x in ((name_x, x, u, True), (name_u, u, x, False)):
            exact = np.array(jac[name], dtype=float).reshape(len(fun(x, u)), len(base))
            fd = np.zeros_like(exact)
            for j in range(len(base)):
                h = 1e-6 * max(1.0, abs(base[j]))
                plus, minus = list(base), list(base)
                plus[j] += h
                minus[j] -= h
                fp = fun(plus, other) if is_x else fun(other, plus)
                fm = fun(minus, other) if is_x else fun(other, minus)
                fd[:, j] = (np.array(fp) - np.array(fm)) / (2 * h)
            scale = max(1.0, np.abs(exact).max(initial=0.0))
            np.testing.assert_allclose(fd, exact, rtol=0, atol=1e-6 * scale, err_msg=f"{plant.name} {name}")


@pytest.mark.parametrize("make", [unicycle, differential_drive, dynamic_robot, pendulum])
def test_backends_agree_and_numpy_broadcasts(make):
    plant = make()
    fast, vec = plant.numeric(backend="math"), plant.numeric(backend="numpy")
    x, u = _point(plant)
    assert isinstance(fast.derivatives(x, u), list)
    np.testing.assert_allclose(vec.derivatives(x, u), fast.derivatives(x, u), rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(vec.outputs(x, u), fast.outputs(x, u), rtol=1e-15, atol=1e-15)
    A, B, C, D = fast.linearize(x, u)
    assert A.shape == (plant.n_states, plant.n_states) and B.shape == (plant.n_states, plant.n_inputs)
    assert C.shape == (plant.n_outputs, plant.n_states) and D.shape == (plant.n_outputs, plant.n_inputs)
    np.testing.assert_allclose(vec.dfdx(x, u), A, rtol=1e-15, atol=1e-15)
    X = RNG.uniform(-1, 1, (plant.n_states, 6))
    batch = vec.derivatives(X, u)
    assert batch.shape == (plant.n_states, 6)
    for k in range(6):
        np.testing.assert_allclose(batch[:, k], fast.derivatives(list(X[:, k]), u), rtol=1e-14, atol=1e-15)
    assert vec.dfdx(X, u).shape == (plant.n_states, plant.n_states, 6)
    with pytest.raises(ValueError, match="unknown backend"):
        plant.numeric(backend="jax")


def test_pendulum_numeric_matches_hand_written_equations():
    num = pendulum().numeric({"L": 2.0})
    th, om, tau = 0.4, -0.7, 0.3
    g, L, m, c = 9.81, 2.0, 1.0, 0.1
    np.testing.assert_allclose(num.derivatives([th, om], [tau]),
                               [om, -g / L * math.sin(th) - c / (m * L * L) * om + tau / (m * L * L)], rtol=1e-15)
    assert num.outputs([th, om], [tau]) == [th, tau * om]


# ------------------------------------------------------- structure and layout
def test_dependencies_and_feedthrough_come_from_the_expressions():
    uni = unicycle()
    assert uni.feedthrough == {"q": ()} and not uni.has_direct_feedthrough
    dtheta = uni.derivative_dependencies[2]
    assert [(d.known, d.index, d.kind) for d in dtheta] == [("input", 1, "constant")]
    dx = uni.derivative_dependencies[0]
    assert [(d.known, d.index) for d in dx] == [("state", 2), ("input", 0), ("input", 1)]
    pend = pendulum()
    assert pend.feedthrough == {"angle": (), "power": ("tau",)} and pend.has_direct_feedthrough
    kinds = {(d.known, d.index): d.kind for d in pend.derivative_dependencies[1]}
    assert kinds == {("state", 0): "dependent", ("state", 1): "tunable", ("input", 0): "tunable"}
    dd = differential_drive()
    assert dd.feedthrough == {"q": (), "U": ()}
    # dv/dt depends on tau, tau_d, and Delta_H row 1, not on Delta_H row 2
    deps = {d.index for d in dd.derivative_dependencies[3] if d.known == "input"}
    assert deps == {0, 1, 2, 3, 4, 5}


def test_port_layout_of_differential_drive():
    layout = differential_drive().port_layout()
    assert [(p.name, p.size, p.offset) for p in layout.inputs] == [("tau", 2, 0), ("tau_d", 2, 2), ("Delta_H", 4, 4)]
    assert [(p.name, p.size, p.offset) for p in layout.outputs] == [("q", 3, 0), ("U", 2, 3)]
    assert layout.input("tau").names == ("tau[1]", "tau[2]") and layout.input("tau").units == ("N.m", "N.m")
    assert layout.output("q").units == ("m", "m", "rad") and layout.output("U").slice == slice(3, 5)
    assert layout.n_states == 5 and layout.n_inputs == 8 and layout.n_outputs == 5
    assert layout.state_names == ("x", "y", "theta", "v", "w")
    assert layout.input("Delta_H").start == (0.0,) * 4
    with pytest.raises(KeyError, match="no input port 'torque'"):
        layout.input("torque")


# ---------------------------------------------------------- construction errors
def _parts():
    x, u, k = sp.symbols("x u k")
    return x, u, k, [State(x, 0.0, "m")], [Input("u", [u], 0.0, "m/s")], [SymbolicParameter(k, 1.0, "1/s", 0.0, 10.0)]


def test_construction_errors_name_the_plant_and_the_problem():
    x, u, k, states, inputs, params = _parts()
    ok = dict(name="toy", description="toy", states=states, inputs=inputs,
              outputs=[Output("y", [x], "m")], parameters=params)
    SymbolicPlant(**ok, derivatives=[-k * x + u])
    z = sp.Symbol("z")
    with pytest.raises(ValueError, match=r"plant 'toy': derivative of state 'x' uses unknown symbols \['z'\]"):
        SymbolicPlant(**ok, derivatives=[z * x])
    with pytest.raises(ValueError, match="1 derivative expressions for 2 states"):
        SymbolicPlant(**{**ok, "states": states + [State(sp.Symbol("v"))]}, derivatives=[u])
    with pytest.raises(ValueError, match="plant name must be a C identifier"):
        SymbolicPlant(**{**ok, "name": "my plant"}, derivatives=[u])
    with pytest.raises(ValueError, match=r"name 'x' is used twice \(state and output\)"):
        SymbolicPlant(**{**ok, "outputs": [Output("x", [x])]}, derivatives=[u])
    with pytest.raises(ValueError, match=r"parameter 'k' = 1\.0 1/s is outside its range \[2, 3\] 1/s"):
        SymbolicPlant(**{**ok, "parameters": [SymbolicParameter(k, 1.0, "1/s", 2.0, 3.0)]}, derivatives=[u])
    with pytest.raises(ValueError, match=r"violate k > 5 \(k=1\.0\): k must exceed 5"):
        SymbolicPlant(**ok, derivatives=[u], constraints=[Constraint(sp.StrictGreaterThan(k, 5), "k must exceed 5")])
    with pytest.raises(ValueError, match="'time' is reserved"):
        SymbolicPlant(**{**ok, "outputs": [Output("time", [x])]}, derivatives=[u])
    with pytest.raises(ValueError, match="port 'u': start has 1 entries for 2 elements"):
        Input("u", sp.symbols("a b"), start=[0.0])
    with pytest.raises(ValueError, match="invalid range"):
        SymbolicParameter(k, 1.0, "1", 3.0, 2.0)
    with pytest.raises(ValueError, match="must be finite"):
        State(x, float("inf"))


@pytest.mark.parametrize("backend", ["math", "numpy"])
def test_float_constants_keep_every_digit_in_python(backend):
    """sympy's Python printers write a Float with 15 digits (1/3 as 0.333333333333333); the model's
    functions keep the double's 17, as its C does."""
    u = sp.Symbol("u")
    third, near = sp.Float(1 / 3), sp.Float(0.30000000000000004)
    m = SymbolicPlant("floats", "floats", inputs=[Input("u", [u])], outputs=[Output("y", [third * u, near * u])])
    assert [float(v) for v in m.numeric(backend=backend).outputs([], [3.0])] == [(1 / 3) * 3.0, 0.30000000000000004 * 3.0]
