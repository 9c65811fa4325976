"""A block's class name and its name in the diagram reach the fused C only inside comments (issue #27,
finding 6.2): a class named ``*/ int injected = 42; /*`` and a block name holding a line splice and a
trigraph neither change what the C computes nor stop it compiling; blocks whose equations are named
after their class (a state space) or chosen by it (a dead zone) still fuse."""

import re

import control
import pytest

from blocks import DeadZone, Gain, Sine, StateSpace
from diagrams import Diagram, compile_diagram, simulate
from diagrams.engine.native import find_compiler
from tests.same_results import same

try:
    find_compiler()
except Exception as exc:  # noqa: BLE001
    pytest.skip(f"no C compiler: {exc}", allow_module_level=True)

INJECTION = "*/ int injected = 42; /*"
BLOCK_NAME = "lag*??= \\\n int injected = 42; \u00e9"  # a star, a trigraph, a line splice, a non-ASCII letter


def _diagram(hostile: bool) -> Diagram:
    kinds = [type(INJECTION, (cls,), {}) if hostile else cls for cls in (DeadZone, Gain, StateSpace)]
    dead, gain, lti = kinds
    d = Diagram()
    d.add("src", Sine(amplitude=2.0, omega=3.0))
    d.add("dz", dead(-0.5, 0.5))
    d.add("k", gain(3.0))
    d.add(BLOCK_NAME if hostile else "lag", lti(control.tf2ss([1.0], [0.2, 1.0])))
    d.connect("src.y", "dz.u")
    d.connect("dz.y", "k.u")
    d.connect("k.y", f"{BLOCK_NAME if hostile else 'lag'}.u")
    return d


def test_hostile_class_and_block_names_fuse_compile_and_compute_the_same():
    compiled = compile_diagram(_diagram(True), 1e-3, backend="c")
    assert compiled.backend == "c" and sorted(compiled.native.fused) == sorted(["src", "dz", "k", BLOCK_NAME])
    text = compiled.native.source.text
    assert INJECTION not in text
    code = re.sub(r"/\*.*?\*/", " ", text, flags=re.DOTALL)  # the C once its comments are gone
    assert "injected" not in code
    hostile = simulate(compiled, 2.0, 1e-3)
    plain = simulate(_diagram(False), 2.0, 1e-3, backend="python")
    assert [n.replace(BLOCK_NAME, "lag") for n in hostile.names] == plain.names
    for a, b in zip(hostile.names, plain.names):
        assert (hostile[a] == plain[b]).all(), a
    same(simulate(_diagram(True), 2.0, 1e-3, backend="python"), hostile)
