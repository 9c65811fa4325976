"""The exported unicycle run as a Co-Simulation FMU in masters nobody here wrote (libcosim: FMI 2.0 only; Ecos
and FMPy: 2.0 and 3.0) and in this project's master (``FmuBlock(path, interface="cs")``), all with the held
inputs v(t) = 1 + 0.5 sin t, w(t) = 0.3 cos 2t over 2 s at steps of 10 ms: the same pose at every
communication point to 1e-9, the heading equal to its closed form (theta' = w held over each step integrates
exactly: theta_k = h sum_{j<k} w(t_j)), a state's start value set through each master taken, and each master's
order of "set inputs / doStep / read outputs" shown on the zoo's ``Feedthrough`` FMU (y.real = u.real).
The runners (tests/real_masters.py) skip with the reason where libcosimpy or ecospy cannot be imported, and
libcosim skips an FMI 3.0 FMU with its own refusal."""

import numpy as np
import pytest

pytest.importorskip("fmpy")

from blocks.robots.models import unicycle  # noqa: E402
from tests.fmus import fmu_zoo  # noqa: E402
from tests.real_masters import RUNNERS, run_in_fmpy, run_in_this_master  # noqa: E402

H, T_END = 0.01, 2.0
INPUTS = {"v": lambda t: 1.0 + 0.5 * np.sin(t), "w": lambda t: 0.3 * np.cos(2.0 * t)}
OUTPUTS = ("q[1]", "q[2]", "q[3]")
VERSIONS = ("2.0", "3.0")
MASTERS = ("libcosim", "ecos", "fmpy")


@pytest.fixture(scope="module")
def fmus(exported_fmus):
    """{version: path} of the unicycle exported as a CS FMU, each built once (the session's export cache)."""
    jobs = {v: dict(plant=unicycle(), name=f"unicycle{v[0]}", fmi_version=v, interfaces=("cs",), step_size=H,
                    stop_time=T_END) for v in VERSIONS}
    return exported_fmus.get(jobs)


@pytest.fixture(scope="module")
def ours(fmus):
    """{(version, x start): this master's run}, computed once each."""
    cache = {}

    def get(version, x0=None):
        key = (version, x0)
        if key not in cache:
            cache[key] = run_in_this_master(fmus[version], INPUTS, OUTPUTS, H, T_END,
                                            None if x0 is None else {"x": x0})
        return cache[key]

    return get


def _closed_form_heading(times):
    w = INPUTS["w"](times[:-1])
    return np.concatenate([[0.0], np.cumsum(H * w)])


@pytest.mark.parametrize("master", MASTERS)
@pytest.mark.parametrize("version", VERSIONS)
def test_a_master_runs_the_exported_unicycle_as_this_master_does(fmus, ours, version, master):
    times, got = RUNNERS[master](fmus[version], INPUTS, OUTPUTS, H, T_END)
    ref_times, ref = ours(version)
    assert len(times) == round(T_END / H) + 1 and np.array_equal(times, ref_times)
    for name in OUTPUTS:
        np.testing.assert_allclose(got[name], ref[name], rtol=0, atol=1e-9, err_msg=f"{master} {name}")
    np.testing.assert_allclose(got["q[3]"], _closed_form_heading(times), rtol=0, atol=1e-12)
    assert got["q[1]"][-1] > 1.5 and abs(got["q[2]"][-1]) > 0.1  # the robot went somewhere: not a trivial run


@pytest.mark.parametrize("version", VERSIONS)
def test_the_masters_agree_with_one_another(fmus, version):
    """Pairwise to 1e-9 (not only each against this master); libcosim only for FMI 2.0."""
    runs = {m: RUNNERS[m](fmus[version], INPUTS, OUTPUTS, H, T_END)[1]
            for m in (MASTERS if version == "2.0" else ("ecos", "fmpy"))}
    names = list(runs)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            for out in OUTPUTS:
                np.testing.assert_allclose(runs[a][out], runs[b][out], rtol=0, atol=1e-9, err_msg=f"{a}/{b} {out}")


@pytest.mark.parametrize("master", MASTERS)
@pytest.mark.parametrize("version", VERSIONS)
def test_a_state_start_set_through_a_master_is_taken(fmus, ours, version, master):
    """x(0) = 0.5 through start_values (libcosim: an initial value; Ecos: a parameter set; FMPy: set before
    initialization). x does not feed back into the kinematics, so the pose is the one from x(0) = 0 shifted
    by 0.5 in x, and equal to this master's run with FmuBlock(start={"x": 0.5})."""
    run = RUNNERS[master]
    _, moved = run(fmus[version], INPUTS, OUTPUTS, H, T_END, {"x": 0.5})
    _, still = ours(version)
    assert moved["q[1]"][0] == 0.5
    np.testing.assert_allclose(moved["q[1]"] - still["q[1]"], 0.5, rtol=0, atol=1e-12)
    for name in ("q[2]", "q[3]"):
        np.testing.assert_allclose(moved[name], still[name], rtol=0, atol=1e-12)
    _, ref = ours(version, 0.5)
    for name in OUTPUTS:
        np.testing.assert_allclose(moved[name], ref[name], rtol=0, atol=1e-9, err_msg=name)


@pytest.fixture(scope="module")
def feedthrough(tmp_path_factory):
    folder = tmp_path_factory.mktemp("real_masters_zoo")
    return {v: fmu_zoo.build("Feedthrough", v, folder) for v in VERSIONS}


@pytest.mark.parametrize(("master", "version"), [("fmpy", "2.0"), ("fmpy", "3.0"), ("libcosim", "2.0"),
                                                 ("ecos", "2.0"), ("ecos", "3.0"), ("this", "2.0"), ("this", "3.0")])
def test_each_masters_order_of_inputs_and_outputs_on_a_feedthrough(feedthrough, master, version):
    """y = u with u(t_k) = k + 1: FMPy's loop reads the outputs at t_k after setting u(t_k), so y_k = u_k;
    libcosim and Ecos read them right after doStep, before u(t_k+1) is set, so y_k = u_k-1 (y_0 = u_0: the
    inputs at t_0 are set before initialization). This master sets u(t_k) before it reads y(t_k), as FMPy's loop."""
    real = "u.real" if version == "2.0" else "u.float64"
    times, got = RUNNERS[master](feedthrough[version], {real: lambda t: round(t / H) + 1.0},
                                 [real.replace("u.", "y.")], H, 5 * H)
    y = got[real.replace("u.", "y.")]
    expected = [1, 2, 3, 4, 5, 6] if master in ("fmpy", "this") else [1, 1, 2, 3, 4, 5]
    assert y.tolist() == expected


def test_libcosim_refuses_fmi3_with_its_reason(fmus):
    """libcosim loads FMI 1.0 and 2.0 only: an FMI 3.0 FMU makes the runner skip with libcosim's message."""
    with pytest.raises(pytest.skip.Exception, match=r"(Unsupported FMI version|cannot be imported)"):
        RUNNERS["libcosim"](fmus["3.0"], INPUTS, OUTPUTS, H, T_END)


def test_a_runner_names_an_unknown_variable(fmus):
    with pytest.raises(ValueError, match=r"unicycle2\.fmu: no variable 'q\[4\]', 'p' \(asked for as outputs\)"):
        run_in_fmpy(fmus["2.0"], INPUTS, ["q[1]", "q[4]", "p"], H, T_END)
    with pytest.raises(ValueError, match=r"no variable 'speed' \(asked for as start values\)"):
        run_in_fmpy(fmus["2.0"], INPUTS, OUTPUTS, H, T_END, {"speed": 1.0})


def test_a_runner_wants_a_whole_number_of_steps(fmus):
    with pytest.raises(ValueError, match=r"t_end = 0\.025 must be a positive whole number of steps of 0\.01"):
        run_in_fmpy(fmus["2.0"], INPUTS, OUTPUTS, H, 0.025)
