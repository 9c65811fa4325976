"""The block catalogue: every block blocks exports is listed with its ports and parameters, from the classes."""

import inspect
import re

import pytest

import blocks
from diagrams.__main__ import main
from diagrams.catalogue import CatalogueError, entries, entry, format_block


def _exported_blocks():
    return sorted(n for n in blocks.__all__ if inspect.isclass(getattr(blocks, n))
                  and issubclass(getattr(blocks, n), blocks.Block) and n != "Block")


def test_the_list_names_every_block_the_package_exports(capsys):
    assert main(["blocks"]) == 0
    out = capsys.readouterr().out
    listed = re.findall(r"^(\w+): ", out, flags=re.M)
    assert listed == _exported_blocks()
    assert f"{len(listed)} blocks; python -m diagrams blocks NAME" in out
    assert {"PID", "Relay", "Lookup2D", "TransportDelay", "WhiteNoise", "Chirp", "Gain"} <= set(listed)


def test_a_block_built_with_its_defaults_shows_its_ports_feedthrough_and_parameter_ranges(capsys):
    main(["blocks"])
    out = capsys.readouterr().out
    relay = out.split("\nRelay: ")[1].split("\n\n")[0]
    assert "(hybrid (events); Python only; ports as built with the default arguments)" in relay
    noise = out.split("\nUniformNoise: ")[1].split("\n\n")[0]
    assert "(discrete (Ts = 0.01 s); equations: fuses into C, exports as an FMU; ports as built" in noise
    assert (entry("Gain").equations, entry("TransportDelay").equations, entry("StateSpace").equations) == (True, False, None)
    assert "out y[1] -  no direct feedthrough" in relay and "on_point = 0.5 -, any" in relay
    pid = entry("PID")
    assert pid.source == "instance" and ("out", "u", 1, None, "depends on r, y", "command (limited)") in pid.ports
    assert ("tf", 0.01, "s", "> 0", "derivative filter time constant") in pid.parameters


def test_a_block_that_needs_arguments_is_described_from_its_class_and_says_so():
    e = entry("StateSpace")
    assert e.source == "class" and e.needs == ["sys"]
    assert "described from its class: it needs sys" in format_block("StateSpace")
    assert {x.name: x.source for x in entries()}["Function"] == "class"


def test_one_block_in_full(capsys):
    assert main(["blocks", "PID"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("PID(kp=1.0, ki=0.0, kd=0.0, tf=0.01, *, b=1.0")
    assert "anti_windup = 'none'" in out and "kb = 1.0 1/s, >= 0  - back-calculation gain 1/Tt" in out
    assert "in  r[1] -  - setpoint" in out and inspect.getdoc(blocks.PID).splitlines()[2] in out


def test_an_unknown_block_exits_2_naming_the_near_ones(capsys):
    assert main(["blocks", "pid"]) == 2
    assert capsys.readouterr().err.strip() == ("error: no block named 'pid' in the library; did you mean PID? "
                                               "(python -m diagrams blocks lists them)")
    with pytest.raises(CatalogueError, match=r"no block named 'Nothing' in the library \(python -m diagrams"):
        entry("Nothing")
