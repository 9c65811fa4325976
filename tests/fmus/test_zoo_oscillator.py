"""The zoo's Oscillator and InitFromInput, and the Oscillator variants built wrong on purpose
(tests/fmus/fmu_zoo), with FMPy as the independent master.

* InitFromInput: its state starts at the input set in Initialization Mode, x(t) = u e^-t; Oscillator: the closed
  form of the damped oscillator under a constant input, ME (CVode) and CS (RK4) to it and to each other;
* Oscillator's directional (FMI 2.0 and 3.0) and adjoint (FMI 3.0) derivatives are its analytic Jacobian, at
  parameters that are not the start values; a model without a Jacobian says it provides none;
* each wrong variant loads (validate=False) and what is wrong in it shows through FMPy's low-level calls, where the
  correct Oscillator, run through the same check, passes it.
"""

import ctypes
import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from tests.fmus.test_zoo import slave

VERSIONS = ("2.0", "3.0")
KINDS = ("ModelExchange", "CoSimulation")
K, C, D = 4.0, 0.5, 1.0  # Oscillator's parameters (start values)
U, X, DER_X, V, DER_V, PK, PC, PD, Y, W = range(1, 11)  # Oscillator's value references
JACOBIAN_ROWS, JACOBIAN_COLUMNS = (DER_X, DER_V, Y, W), (X, V, U)


def jacobian(k, c, d):
    """d (der(x), der(v), y, w) / d (x, v, u)"""
    return np.array([[0, 1, 0], [-k, -c, 1], [1, 0, d], [0, 1, 0]], float)


def oscillator(t, u=0.0, k=K, c=C, x0=1.0):
    """Closed form of x'' + c x' + k x = u (constant), x(0) = x0, x'(0) = 0 (underdamped): (x, v)"""
    a, wd, x_eq = c / 2, math.sqrt(k - c**2 / 4), u / k
    e = np.exp(-a * t)
    x = x_eq + (x0 - x_eq) * e * (np.cos(wd * t) + a / wd * np.sin(wd * t))
    v = -(x0 - x_eq) * e * (a**2 / wd + wd) * np.sin(wd * t)
    return x, v


def constant_input(value, stop_time):
    return np.array([(0.0, value), (stop_time, value)], dtype=[("time", float), ("u", float)])


def instance(zoo, name, version, tmp_path, messages, kind="ModelExchange"):
    """An instantiated FMPy instance of a zoo FMU logging (status, message) into messages (test_zoo's ``slave``),
    and its model description (read without validation: some of these FMUs are wrong on purpose)."""
    fmu, _ = slave(zoo, name, version, tmp_path, messages, kind=kind)
    return fmu, read_model_description(str(zoo[name, version]), validate=False)


def enter_initialization(fmu, version):
    if version == "2.0":
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
    else:
        fmu.enterInitializationMode(startTime=0.0)


def get(fmu, version, vrs):
    return list(fmu.getReal(vrs) if version == "2.0" else fmu.getFloat64(vrs))


def set_(fmu, version, vrs, values):
    (fmu.setReal if version == "2.0" else fmu.setFloat64)(vrs, values)


def states(fmu, version, n):
    x = (ctypes.c_double * n)()
    fmu.getContinuousStates(x, n)
    return list(x)


def derivatives(fmu, version, n):
    dx = (ctypes.c_double * n)()
    (fmu.getDerivatives if version == "2.0" else fmu.getContinuousStateDerivatives)(dx, n)
    return list(dx)


# ------------------------------------------------------------------------------------------------ the correct models
@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", ["Oscillator", "InitFromInput"])
def test_validate_fmu_finds_no_problem(zoo, name, version):
    assert validate_fmu(str(zoo[name, version])) == []


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("kind", KINDS)
def test_init_from_input_starts_at_the_input(zoo, version, kind):
    result = simulate_fmu(str(zoo["InitFromInput", version]), fmi_type=kind, stop_time=2.0, output_interval=0.01,
                          relative_tolerance=1e-8, input=constant_input(2.0, 2.0), output=["y", "x"])
    t = result["time"]
    assert result["y"][0] == 2.0 and result["x"][0] == 2.0
    assert np.abs(result["y"] - 2 * np.exp(-t)).max() < (1e-6 if kind == "ModelExchange" else 1e-12)


@pytest.mark.parametrize("version", VERSIONS)
def test_init_from_input_follows_the_input_in_initialization_mode_only(zoo, version, tmp_path):
    messages = []
    fmu, _ = instance(zoo, "InitFromInput", version, tmp_path, messages)
    enter_initialization(fmu, version)
    for u in (3.0, -1.5):
        set_(fmu, version, [1], [u])
        assert get(fmu, version, [2, 3, 4]) == [u, -u, u]  # x, der(x), y
        assert states(fmu, version, 1) == [u]
    fmu.exitInitializationMode()
    set_(fmu, version, [1], [7.0])  # in Event Mode: x keeps its start value
    assert get(fmu, version, [2, 4]) == [-1.5, -1.5] and states(fmu, version, 1) == [-1.5]
    assert messages == []
    fmu.freeInstance()


@pytest.mark.parametrize("version", VERSIONS)
def test_oscillator_matches_its_closed_form(zoo, version):
    fmu, u = str(zoo["Oscillator", version]), 1.0
    kwargs = dict(stop_time=10.0, output_interval=0.01, input=constant_input(u, 10.0), output=["y", "w"])
    me = simulate_fmu(fmu, fmi_type="ModelExchange", relative_tolerance=1e-10, **kwargs)
    cs = simulate_fmu(fmu, fmi_type="CoSimulation", **kwargs)
    assert np.array_equal(me["time"], cs["time"])
    x, v = oscillator(cs["time"], u)
    assert np.abs(cs["y"] - (x + D * u)).max() < 1e-9 and np.abs(cs["w"] - v).max() < 1e-9
    assert np.abs(me["y"] - (x + D * u)).max() < 1e-6 and np.abs(me["w"] - v).max() < 1e-6
    assert np.abs(me["y"] - cs["y"]).max() < 1e-4 and np.abs(me["w"] - cs["w"]).max() < 1e-4


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("kind", KINDS)
def test_oscillator_directional_derivatives_are_its_jacobian(zoo, version, kind, tmp_path):
    messages = []
    fmu, _ = instance(zoo, "Oscillator", version, tmp_path, messages, kind)
    k, c, d = 9.0, 0.2, -0.5  # not the start values: the Jacobian is the model's
    set_(fmu, version, [PK, PC, PD], [k, c, d])
    enter_initialization(fmu, version)
    fmu.exitInitializationMode()
    J = jacobian(k, c, d)
    for seed in np.eye(3).tolist() + [[0.3, -2.0, 1.5]]:
        sensitivity = fmu.getDirectionalDerivative(JACOBIAN_ROWS, JACOBIAN_COLUMNS, seed)
        assert np.allclose(sensitivity, J @ seed, rtol=0, atol=1e-15)
    assert fmu.getDirectionalDerivative([DER_V], [U], [1.0]) == [1.0]
    assert fmu.getDirectionalDerivative([Y], [X, U], [1.0, 1.0]) == [1.0 + d]
    if version == "3.0":  # seed^T J: a seed per unknown, a sensitivity per known
        for seed in np.eye(4).tolist() + [[1.0, -0.5, 2.0, 0.25]]:
            sensitivity = fmu.getAdjointDerivative(JACOBIAN_ROWS, JACOBIAN_COLUMNS, seed, nSensitivity=3)
            assert np.allclose(sensitivity, np.array(seed) @ J, rtol=0, atol=1e-15)
    assert messages == []
    fmu.freeInstance()


@pytest.mark.parametrize("version", VERSIONS)
def test_directional_derivatives_that_are_not_provided_fail(zoo, version, tmp_path):
    messages = []
    fmu, _ = instance(zoo, "Integrator", version, tmp_path, messages)  # no Jacobian
    enter_initialization(fmu, version)
    fmu.exitInitializationMode()
    with pytest.raises(FMICallException):
        fmu.getDirectionalDerivative([3], [2], [1.0])
    assert messages[-1][1].endswith("GetDirectionalDerivative: directional derivatives are not provided")
    fmu.freeInstance()
    fmu, _ = instance(zoo, "Oscillator", version, tmp_path, messages)
    enter_initialization(fmu, version)
    with pytest.raises(FMICallException):
        fmu.getDirectionalDerivative([X], [V], [1.0])  # x is no unknown
    assert "no partial derivative of x (value reference 2) by v (value reference 4)" in messages[-1][1]
    fmu.freeInstance()


# ------------------------------------------------------------------------------------------ wrong on purpose
# each check passes on Oscillator and fails on the variant: what is wrong shows through FMPy's low-level calls
@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", ["Oscillator", "OscillatorHiddenDependency"])
def test_hidden_dependency_shows_as_an_output_moving_with_an_undeclared_input(zoo, name, version, tmp_path):
    messages = []
    fmu, md = instance(zoo, name, version, tmp_path, messages)
    enter_initialization(fmu, version)
    fmu.exitInitializationMode()
    y = next(o for o in md.outputs if o.variable.name == "y")
    declared = "u" in {v.name for v in y.dependencies}
    before = get(fmu, version, [Y])
    set_(fmu, version, [U], [1.0])
    moves = get(fmu, version, [Y]) != before
    assert moves and declared == (name == "Oscillator")
    fmu.freeInstance()


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", ["Oscillator", "OscillatorWrongDerivative"])
def test_wrong_derivative_links_show_as_states_that_are_other_variables(zoo, name, version, tmp_path):
    """The i-th continuous state is the variable whose derivative is the i-th of ModelStructure's Derivatives."""
    messages = []
    fmu, md = instance(zoo, name, version, tmp_path, messages)
    assert [u.variable.name for u in md.derivatives] == ["der(x)", "der(v)"]
    linked = [u.variable.derivative for u in md.derivatives]
    assert [v.name for v in linked] == (["x", "v"] if name == "Oscillator" else ["v", "x"])
    enter_initialization(fmu, version)
    fmu.exitInitializationMode()
    agree = states(fmu, version, 2) == get(fmu, version, [v.valueReference for v in linked])
    assert agree == (name == "Oscillator")
    fmu.freeInstance()


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", ["Oscillator", "OscillatorNoRestore"])
def test_no_restore_shows_as_states_kept_by_set_fmu_state(zoo, name, version, tmp_path):
    messages = []
    fmu, _ = instance(zoo, name, version, tmp_path, messages, "CoSimulation")
    enter_initialization(fmu, version)
    fmu.exitInitializationMode()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.5)
    saved = get(fmu, version, [X, V])
    state = fmu.getFMUstate() if version == "2.0" else fmu.getFMUState()
    fmu.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.5)
    later = get(fmu, version, [X, V])
    (fmu.setFMUstate if version == "2.0" else fmu.setFMUState)(state)  # OK in both
    restored = get(fmu, version, [X, V])
    assert restored == (saved if name == "Oscillator" else later) and saved != later
    fmu.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.5)  # the time is restored in both
    assert (get(fmu, version, [X, V]) == later) == (name == "Oscillator")
    assert messages == []
    fmu.freeInstance()


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", ["Oscillator", "OscillatorWrongDirectional"])
def test_wrong_directional_derivative_shows_against_finite_differences(zoo, name, version, tmp_path):
    """The model is linear: a difference quotient of getDerivatives is its Jacobian's column to rounding."""
    messages = []
    fmu, _ = instance(zoo, name, version, tmp_path, messages)
    enter_initialization(fmu, version)
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    x0, h = states(fmu, version, 2), 1e-3
    f0 = derivatives(fmu, version, 2)
    fmu.setContinuousStates((ctypes.c_double * 2)(x0[0] + h, x0[1]), 2)
    column = (np.array(derivatives(fmu, version, 2)) - f0) / h
    assert np.allclose(column, [0, -K], atol=1e-9)
    directional = fmu.getDirectionalDerivative([DER_X, DER_V], [X], [1.0])
    assert np.allclose(directional, column, atol=1e-9) == (name == "Oscillator")
    if version == "3.0":
        assert fmu.getAdjointDerivative([DER_V], [X], [1.0], nSensitivity=1) == [-K if name == "Oscillator" else K]
    assert messages == []
    fmu.freeInstance()
