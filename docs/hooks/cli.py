"""MkDocs hook: the command-line page generated from the argument parsers themselves.

A line ``<!-- cli: diagrams -->`` (or ``fmus``) in a page is replaced, at every build, by the
reference of ``python -m diagrams`` (``python -m fmus``): each subcommand's help, usage and
arguments, read from ``diagrams.__main__._parser()`` (``fmus.__main__._parser()``), so the page
cannot drift from the code. :func:`reference` is also what ``tests/test_docs.py`` checks.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MARKER = re.compile(r"^<!-- cli: (diagrams|fmus) -->$", re.MULTILINE)
WIDTH = 100


def _parser(package: str) -> argparse.ArgumentParser:
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    return importlib.import_module(f"{package}.__main__")._parser()


def _formatted(parser: argparse.ArgumentParser):
    parser.formatter_class = lambda prog: argparse.HelpFormatter(prog, width=WIDTH, max_help_position=32)
    return parser


def _cell(text) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def _subcommands(parser: argparse.ArgumentParser):
    """``[(name, help, subparser)]`` in the order the parser declares them."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {a.dest: a.help for a in action._choices_actions}
            return [(name, helps.get(name, ""), sub) for name, sub in action.choices.items()]
    return []


def _argument(action: argparse.Action) -> tuple[str, str]:
    if action.option_strings:
        names = ", ".join(f"`{o}`" for o in action.option_strings)
        if action.nargs != 0:
            names += f" `{action.metavar or action.dest.upper()}`"
    else:
        names = f"`{action.metavar or action.dest}`"
    what = action.help or ""
    if action.choices and not isinstance(action, argparse._SubParsersAction):
        what += f" (one of {', '.join(map(str, action.choices))})"
    if action.required and action.option_strings:
        what += " (required)"
    if action.option_strings and action.nargs != 0 and action.default not in (None, [], argparse.SUPPRESS) \
            and "default" not in what:
        what += f" (default `{action.default}`)"
    return names, what


def reference(package: str) -> str:
    """The Markdown reference of ``python -m <package>``, generated from its parser."""
    parser = _formatted(_parser(package))
    prog = parser.prog
    lines = [f"## `{prog}`", "", "```text", parser.format_usage().strip(), "```", ""]
    if parser.description:
        lines += ["```text", parser.description.strip(), "```", ""]
    for name, help_text, sub in _subcommands(parser):
        _formatted(sub)
        lines += [f"### `{prog} {name}`", "", _cell(help_text).replace("\\|", "|") + ".", "",
                  "```text", sub.format_usage().strip(), "```", ""]
        rows = [_argument(a) for a in sub._actions if not isinstance(a, argparse._HelpAction)]
        if rows:
            lines += ["| argument | what it is |", "|---|---|"]
            lines += [f"| {n} | {_cell(w) or '&nbsp;'} |" for n, w in rows]
            lines.append("")
    return "\n".join(lines)


def on_page_markdown(markdown: str, page, config, files) -> str:
    return MARKER.sub(lambda m: reference(m.group(1)), markdown)
