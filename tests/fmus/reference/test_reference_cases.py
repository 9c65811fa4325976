"""Every Reference FMU, FMI version and interface it offers (diagrams.bench.reference_cases says how each is run
and against what): co-simulation at the model's default step against ``<Model>_out.csv`` (FMPy's co-simulation
where that file is not the model's: Roberts), model exchange against FMPy's ``simulate_fmu`` with CVODE at
rtol 1e-10. Feedthrough's types, StateSpace's sizes, the refusals and the defects have files of their own."""

import pytest

from diagrams.bench import reference_build as rb
from diagrams.bench import reference_cases as rc

MODELS = {"2.0": ["BouncingBall", "Dahlquist", "Feedthrough", "Resource", "Stair", "VanDerPol"],
          "3.0": ["BouncingBall", "Clocks", "Dahlquist", "Feedthrough", "Resource", "Roberts", "Stair", "StateSpace",
                  "VanDerPol"]}
CS = [(m, v) for v, ms in MODELS.items() for m in ms if m not in ("Clocks", "Feedthrough")]
ME = [(m, v) for v, ms in MODELS.items() for m in ms if m != "Clocks"]


def _case(built, model, version, interface):
    return rc.Case(model, version, interface, built.path(model, version), built.sources)


def _outputs(case):
    return [v.name for v in case.md.modelVariables if v.causality == "output"]


def test_every_model_of_the_sources_is_a_case_here(reference_fmus):
    assert {v: rb.models(reference_fmus.sources, v) for v in rb.VERSIONS} == MODELS
    assert sorted((c.model, c.version, c.interface) for c in rc.cases(reference_fmus)) == sorted(
        [(m, v, "cs") for m, v in CS + [("Feedthrough", "2.0"), ("Feedthrough", "3.0")]]
        + [(m, v, "me") for m, v in ME] + [("Clocks", "3.0", "se")])


@pytest.mark.parametrize("model, version", CS)
def test_co_simulation_at_the_default_step_equals_the_reference(reference_fmus, model, version):
    case = _case(reference_fmus, model, version, "cs")
    ref, what = rc.reference_csv(case)
    if model == "Roberts":  # its CSV is BouncingBall's: FMPy's co-simulation of the same case instead
        assert ref is None and "not this model's" in what
        t0, t_end, dt, _ = rc.experiment(case)
        ref = rc.fmpy_table(rc.run_fmpy(case), t0, dt, t_end)
    res = rc.run_master(case)
    rtol, atol, _ = rc.tolerance(case)
    found = rc.compare(rc.result_table(res, _outputs(case)), ref, rtol, atol)
    assert found.passed and found.compared >= len(ref.time), found


@pytest.mark.parametrize("model, version", ME)
def test_model_exchange_equals_fmpys_cvode(reference_fmus, model, version):
    """Feedthrough without its inputs (FMPy reads _in.csv as floats, which loses its 64-bit integers; its
    inputs are checked in test_reference_feedthrough); Stair's run up to FMPy's last row before the event that
    ends it (FMPy breaks off before taking it; the values after it are checked in test_reference_defects)."""
    case = _case(reference_fmus, model, version, "me")
    inputs = model != "Feedthrough"
    t0, t_end, dt, _ = rc.experiment(case)
    ref = rc.fmpy_table(rc.run_fmpy(case, inputs=inputs), t0, dt, t_end)
    res = rc.run_master(case, inputs=inputs)
    rtol, atol, _ = rc.tolerance(case)
    found = rc.compare(rc.result_table(res, _outputs(case)), ref, rtol, atol)
    assert found.passed and found.compared >= len(ref.time) >= 2, found


@pytest.mark.parametrize("interface", ["cs", "me"])
@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_resource_reads_the_file_in_its_resources(reference_fmus, version, interface):
    """Resource's y is the code of the first character of its ``resources/y.txt`` (its readme)."""
    case = _case(reference_fmus, "Resource", version, interface)
    first = (case.folder / "y.txt").read_bytes()[:1]
    res = rc.run_master(case)
    assert res["fmu.y"].dtype.kind == "i" and res["fmu.y"][:, 0].tolist() == [first[0]] * len(res.time)
