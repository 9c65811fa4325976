"""``check_block`` on FMUs: the Reference FMUs and the OpenModelica FMU pass every check that applies; the zoo's
FMUs built wrong on purpose are each reported by the check that concerns them, naming the variable."""

import pytest

from blocks.testing import BlockCheckError, check_block
from fmus import FmuBlock

REFERENCE = [(m, v) for m in ("VanDerPol", "Dahlquist", "BouncingBall", "Feedthrough", "Stair", "Resource")
             for v in ("2.0", "3.0")] + [("StateSpace", "3.0")]


@pytest.mark.parametrize("interface", ["me", "cs"])
@pytest.mark.parametrize("model, version", REFERENCE)
def test_the_reference_fmus_pass(reference_fmus, model, version, interface):
    blk = FmuBlock(reference_fmus.path(model, version), interface=interface)
    report = check_block(blk, n=6)
    assert {"contract", "reset"} <= set(report.ran), str(report)
    assert "FMU state" in report.ran  # every Reference FMU can get and set its state
    if model == "VanDerPol" and interface == "me":
        assert {"directional derivatives", "derivative links", "run alone"} <= set(report.ran)
    if model == "Feedthrough":
        assert "feedthrough" in report.ran
    assert blk.fmu is None  # started for the checks, stopped after


@pytest.mark.parametrize("interface", ["me", "cs"])
def test_the_openmodelica_fmu_passes(external_fmus, interface):
    path = external_fmus / "openmodelica-1.11-watertank" / "WaterTank_TestSingleWaterTank.fmu"
    report = check_block(FmuBlock(path, interface=interface, validate=False))  # (its InitialUnknowns break a rule)
    assert {"contract", "reset", "derivative links", "run alone"} <= set(report.ran), str(report)
    assert report.skipped["FMU state"] == "canGetAndSetFMUstate is false"


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("interface", ["me", "cs"])
def test_the_right_oscillator_passes(zoo, version, interface):
    report = check_block(FmuBlock(zoo[("Oscillator", version)], interface=interface), n=8)
    assert {"feedthrough", "derivative links", "FMU state", "run alone"} <= set(report.ran), str(report)
    assert ("directional derivatives" in report.ran) == (interface == "me")


WRONG = [  # (model, interfaces, the check, words of its problem)
    ("OscillatorHiddenDependency", ("me", "cs"), "hidden dependencies", "output 'y' moves with input 'u'"),
    ("OscillatorWrongDerivative", ("me", "cs"), "derivative links", "'der(x)'"),
    ("OscillatorNoRestore", ("me", "cs"), "FMU state", "SetFMUstate does not restore"),
    ("OscillatorWrongDirectional", ("me",), "directional derivatives", "d der(v) / d x is 4"),
]


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("model, interfaces, check, words", WRONG)
def test_an_fmu_built_wrong_is_reported_by_name(zoo, version, model, interfaces, check, words):
    for interface in interfaces:
        with pytest.raises(BlockCheckError) as err:
            check_block(FmuBlock(zoo[(model, version)], interface=interface), n=8)
        mine = [p for p in err.value.problems if p.startswith(check + ": ")]
        assert mine and words in mine[0], err.value.problems
