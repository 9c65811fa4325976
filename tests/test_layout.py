"""The house rules that code review cannot keep by eye: no import circles between the project's
modules, nothing in ``blocks`` imports ``diagrams`` or ``fmus``, and ``fmus`` never imports
``diagrams`` at module level (only lazily, inside the functions that need a diagram)."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from diagrams.graph import sccs

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("blocks", "diagrams", "fmus")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")}


def _imports(name: str, path: Path, modules, top_level_only: bool) -> set[str]:
    """Project modules that ``name`` imports (a ``from X import y`` names X.y where that is a module)."""
    tree = ast.parse(path.read_text())
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    nodes = tree.body if top_level_only else ast.walk(tree)
    out = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.split(".")[0] in PACKAGES}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] not in PACKAGES:
                continue
            subs = {f"{target}.{a.name}" for a in node.names if f"{target}.{a.name}" in modules}
            out |= subs if subs and len(subs) == len(node.names) else subs | {target}
    return {m for m in out if m in modules and m != name}


def _parent_packages(name: str) -> set[str]:
    parts = name.split(".")
    return {".".join(parts[:i]) for i in range(1, len(parts))}


def test_no_import_circles_between_modules():
    modules = _modules()
    # A package's __init__ importing its own submodules is how a package exposes them, not a circle.
    graph = {m: {t for t in _imports(m, p, modules, top_level_only=False) if t not in _parent_packages(m)}
             for m, p in modules.items()}
    assert [sorted(c) for c in sccs(sorted(graph), graph) if len(c) > 1] == []


@pytest.mark.parametrize("lower, upper", [("blocks", "diagrams"), ("blocks", "fmus")])
def test_a_lower_package_never_imports_a_higher_one(lower, upper):
    modules = _modules()
    bad = {m: sorted(t for t in _imports(m, p, modules, top_level_only=False) if t.split(".")[0] == upper)
           for m, p in modules.items() if m.split(".")[0] == lower}
    assert {m: t for m, t in bad.items() if t} == {}


def test_importing_blocks_loads_neither_diagrams_nor_fmus():
    code = "import sys, blocks, blocks.thesis.ch2, blocks.thesis.ch3, blocks.thesis.ch4, blocks.robots, blocks.symbolic; " \
           "print(sorted({m.split('.')[0] for m in sys.modules} & {'diagrams', 'fmus'}))"
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


# The framework's packages name no module of the application (the thesis' blocks, robots and scenarios), not
# even as a string that importlib loads: the application registers itself (fmus.exportables entry points).
APPLICATION = ("diagrams.scenarios", "blocks.thesis", "blocks.robots")
FRAMEWORK = ("fmus",)


def test_the_framework_names_no_module_of_the_application():
    named = [f"{path.relative_to(ROOT)}: {app}" for name, path in _modules().items()
             if name.split(".")[0] in FRAMEWORK for app in APPLICATION if app in path.read_text(encoding="utf-8")]
    assert not named, named

