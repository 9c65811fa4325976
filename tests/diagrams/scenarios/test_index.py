"""The index of shipped scenarios is the registry's table of contents: tied to what the modules register,
and listing them imports none of them."""

import subprocess
import sys
from importlib import import_module
from pathlib import Path

from diagrams.scenarios import describe, get, names
from diagrams.scenarios.index import INDEX
from diagrams.scenarios.registry import _REGISTRY

ROOT = Path(__file__).resolve().parents[3]


def test_every_indexed_scenario_is_registered_by_its_module_with_its_line():
    for name, (module, line) in INDEX.items():
        import_module(module)
        assert name in _REGISTRY, f"{module} does not register {name}"
        assert _REGISTRY[name].description == line
    shipped = {n for n, s in _REGISTRY.items() if s.build.__module__.startswith("diagrams.scenarios")}
    assert shipped <= set(INDEX)  # nothing shipped is missing from the index
    assert set(INDEX) <= set(names()) and describe("thesis.ch3.hexagon") == get("thesis.ch3.hexagon").description


def test_listing_imports_no_scenario_module():
    code = ("import sys; from diagrams.__main__ import main; main(['list']); "
            "print(sorted(m for m in sys.modules if m.startswith('diagrams.scenarios.') and "
            "m.split('.')[2] in ('examples', 'thesis')), file=sys.stderr)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stderr.strip() == "[]"
    assert any(line.startswith("examples.pid_msd ") for line in out.stdout.splitlines())
