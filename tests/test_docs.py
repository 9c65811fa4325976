"""The documentation tells the truth: every Python block of README.md and of the pages under docs/
runs, the command-line page is generated from the parsers, README's links lead to files that exist,
and README's test command is the one `.ci/run` runs.

A page's ```python blocks run in order in one namespace (a page reads as one session), in a
temporary working folder, with matplotlib's file-only backend. A block that cannot run here opts
out with a first line ``# not run: <why>``; the reason is required. ``mkdocs build --strict`` (in
`.ci/run`) checks the pages' links and the API reference.
"""

from __future__ import annotations

import re
import runpy
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md"] + sorted(p for p in (ROOT / "docs").rglob("*.md"))
FENCE = re.compile(r"^```python\n(.*?)^```$", re.MULTILINE | re.DOTALL)
OPT_OUT = re.compile(r"\A# not run: (\S.*)")
SLOW = ("export_fmu", "export_ssp", "sweep(", "FmuBlock(")


def python_blocks(page: Path) -> list[tuple[int, str]]:
    """``[(line number, code)]`` of the page's ```python blocks."""
    text = page.read_text(encoding="utf-8")
    return [(text.count("\n", 0, m.start()) + 2, m.group(1)) for m in FENCE.finditer(text)]


def _page_param(page: Path):
    code = "".join(c for _, c in python_blocks(page))
    marks = [pytest.mark.slow] if any(s in code for s in SLOW) else []
    return pytest.param(page, id=str(page.relative_to(ROOT)), marks=marks)


@pytest.mark.parametrize("page", [_page_param(p) for p in PAGES if python_blocks(p)])
def test_the_python_blocks_of_a_page_run(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__doc_page__"}
    try:
        for line, code in python_blocks(page):
            opted = OPT_OUT.match(code)
            if opted:
                continue
            try:
                exec(compile(code, f"{page.relative_to(ROOT)}:{line}", "exec"), namespace)
            except Exception as exc:
                raise AssertionError(f"{page.relative_to(ROOT)}, the block at line {line} failed: "
                                     f"{type(exc).__name__}: {exc}") from exc
    finally:
        plt.close("all")


def test_opting_out_says_why():
    for page in PAGES:
        for line, code in python_blocks(page):
            first = code.splitlines()[0] if code.strip() else ""
            if first.startswith("# not run"):
                assert OPT_OUT.match(code), f"{page.name}:{line}: '# not run: <why>' needs its reason"


def _cli_hook():
    return runpy.run_path(str(ROOT / "docs" / "hooks" / "cli.py"))


@pytest.mark.parametrize("package", ["diagrams", "fmus"])
def test_the_command_line_page_names_every_subcommand_and_option(package):
    import argparse
    import importlib

    hook = _cli_hook()
    text = hook["reference"](package)
    parser = importlib.import_module(f"{package}.__main__")._parser()
    (subs,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    for name, sub in subs.choices.items():
        assert f"### `python -m {package} {name}`" in text
        for action in sub._actions:
            for option in action.option_strings:
                if option not in ("-h", "--help"):
                    assert f"`{option}`" in text, (name, option)
    page = (ROOT / "docs" / "command-line.md").read_text()
    assert f"<!-- cli: {package} -->" in page
    assert hook["on_page_markdown"](page, None, None, None).count(f"## `python -m {package}`") == 1


def test_readme_starts_with_the_two_set_up_commands_and_ci_runs_the_second():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) < 250
    fence = lines.index("```bash")
    first, second = lines[fence + 1], lines[fence + 2]
    assert first.startswith('pip install -e . && python -m diagrams reproduce --out results')
    assert second.startswith('pip install -e ".[test]" && python -m pytest ')
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert "python -m pytest" in ci  # the very command README gives, alone on its line
    assert any('-e ".[test' in line for line in ci)


def test_readme_links_lead_to_files():
    text = (ROOT / "README.md").read_text()
    targets = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text)
    assert targets
    for target in targets:
        if "://" not in target:
            assert (ROOT / target).exists(), target
