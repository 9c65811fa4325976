"""What FmuBlock refuses of the Reference FMUs, each at ``FmuBlock(...)`` in one line naming the feature, and
the FMI 3.0 co-simulation mode it runs them in.

* Clocks (FMI 3.0 Scheduled Execution only: constant, triggered and countdown input clocks and an output clock,
  ``Clocks/FMI3.xml``): scheduled execution is refused, and so is any FMU with Clock variables (clocked
  co-simulation or model exchange).
* FMI 3.0 co-simulation runs in its basic mode (``eventModeUsed``, ``earlyReturnAllowed`` false, no
  intermediate update callback), in which the Reference FMUs handle their events inside ``fmi3DoStep``
  (``src/fmi3Functions.c``: ``eventUpdate`` when ``!eventModeUsed``) and never return early; BouncingBall,
  which has event mode, early return and intermediate update, matches its ``_out.csv`` so
  (test_reference_cases). An FMU that returns early all the same is refused in one line.
* #6: an FMU without a binary for this platform but with its C sources is refused with a hint naming FMPy's
  function that builds one, which exists in the installed FMPy.
"""

import importlib
import inspect
import re
import zipfile

import pytest
from fmpy import platform, platform_tuple

from fmus import FmuBlock, FmuError


@pytest.mark.parametrize("interface", ["auto", "se"])
def test_scheduled_execution_is_refused_naming_it_and_its_clocks(reference_fmus, interface):
    with pytest.raises(FmuError) as err:
        FmuBlock(reference_fmus.path("Clocks", "3.0"), interface=interface)
    text = str(err.value)
    assert "\n" not in text and text == (
        "'Clocks.fmu': FMI 3.0 scheduled execution (its model partitions activated by clocks inClock1, inClock2, "
        "inClock3, outClock) is not supported; FmuBlock runs co-simulation and model exchange")


@pytest.mark.parametrize("interface", ["cs", "me"])
def test_the_interfaces_clocks_lacks_are_refused_naming_what_it_has(reference_fmus, interface):
    name = {"cs": "co-simulation", "me": "model exchange"}[interface]
    with pytest.raises(FmuError, match=rf"^'Clocks.fmu' has no {name} interface; it has: scheduled execution "
                                       r"\(not supported\)$"):
        FmuBlock(reference_fmus.path("Clocks", "3.0"), interface=interface)


def _rewritten(src, dst, edit_md=None, drop=None):
    """A copy of the FMU ``src`` with its model description edited and the entries ``drop(name)`` left out."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            if drop is not None and drop(item.filename):
                continue
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml" and edit_md is not None:
                data = edit_md(data.decode()).encode()
            zout.writestr(item, data)
    return dst


@pytest.mark.parametrize("interface", ["cs", "me"])
def test_clock_variables_of_a_co_simulation_or_model_exchange_fmu_are_refused(reference_fmus, tmp_path, interface):
    clock = '<Clock name="tick" valueReference="1001" causality="input" intervalVariability="triggered"/>\n'
    path = _rewritten(reference_fmus.path("Feedthrough", "3.0"), tmp_path / "Clocked.fmu",
                      lambda md: md.replace("<ModelVariables>", "<ModelVariables>\n" + clock, 1))
    kind = "co-simulation" if interface == "cs" else "model exchange"
    with pytest.raises(FmuError, match=rf"^'Clocked.fmu' has FMI 3.0 clocks \(tick\): clocked {kind} \(event mode, "
                                       r"clock activation\) is not supported$"):
        FmuBlock(path, interface=interface, validate=False)


def test_fmi3_co_simulation_is_instantiated_in_its_basic_mode(reference_fmus, monkeypatch):
    from fmpy.fmi3 import FMU3Slave

    seen = {}
    real = FMU3Slave.instantiate

    def spy(self, **kw):
        seen.update(kw)
        return real(self, **kw)

    monkeypatch.setattr(FMU3Slave, "instantiate", spy)
    blk = FmuBlock(reference_fmus.path("BouncingBall", "3.0"), interface="cs")
    assert (blk.kind.hasEventMode, blk.kind.canReturnEarlyAfterIntermediateUpdate) == (True, True)
    blk.start(0.0)
    try:
        assert (seen["eventModeUsed"], seen["earlyReturnAllowed"], seen["intermediateUpdate"]) == (False, False, None)
    finally:
        blk.stop()


def test_an_early_return_that_was_not_allowed_is_refused_in_one_line(reference_fmus):
    """The Reference FMUs never return early unasked; a doStep that does (here a stand-in for the binary's) is
    refused with the FMU, the times and the flag named."""
    from diagrams import Diagram, SimulationError, simulate

    blk = FmuBlock(reference_fmus.path("Dahlquist", "3.0"), interface="cs")
    d = Diagram()
    d.add("fmu", blk)
    real_start = blk.start

    def start(t0):
        real_start(t0)
        fmi = blk._fmi

        def early(c, t, h, no_set, event, terminate, early_flag, last):
            fmi._step_flags[2].value, fmi._step_flags[3].value = True, t + h / 2
            return 0
        fmi.functions["fmi3DoStep"] = early

    blk.start = start
    with pytest.raises(SimulationError, match=r"FMU 'fmu': fmi3DoStep from t = 0 s returned early, at t = 0.05 s, "
                                              r"although early return was not allowed \(earlyReturnAllowed = false\)"):
        simulate(d, 1.0, 0.1)
    assert blk.fmu is None


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_an_fmu_without_a_binary_for_this_platform_names_fmpys_builder(reference_fmus, tmp_path, version):
    folder = platform if version == "2.0" else platform_tuple
    path = _rewritten(reference_fmus.path("Dahlquist", version), tmp_path / "NoBinary.fmu",
                      drop=lambda name: name.startswith(f"binaries/{folder}/"))
    with pytest.raises(FmuError) as err:
        FmuBlock(path)
    text = str(err.value)
    assert "\n" not in text and f"has no binary for this platform ({folder}: no binaries/{folder}/" in text
    named = re.findall(r"\bfmpy(?:\.\w+)+", text)
    assert len(named) == 1, text
    module, _, function = named[0].rpartition(".")
    builder = getattr(importlib.import_module(module), function, None)
    assert callable(builder), f"{named[0]} is not a function of the installed FMPy"
    assert next(iter(inspect.signature(builder).parameters)) == "unzipdir"  # it builds an unzipped FMU
    assert "(<the unzipped folder>)" in text
