"""Command line: list what can be exported and export it as an FMU.

    python -m fmus list
    python -m fmus export TARGET [--fmi 2.0|3.0] [--interfaces cs,me] [--out FILE.fmu] [--name ID] [--source-only]

TARGET is a name of ``python -m fmus list`` (the plants, the thesis' controllers, a closed loop per
chapter: :mod:`fmus.export.registry`) or ``module:function`` returning a symbolic model, a block with
equations or a diagram of them. Errors print one line ``error: ...`` on stderr. Exit status 2: bad
arguments (an unknown command or option, a missing or unknown TARGET, FMI version or interface),
nothing done; status 1: the export failed (the target cannot be exported, the output folder does
not exist, the binary could not be built).
"""

from __future__ import annotations

import argparse
import logging
import sys
from typing import Sequence


class _Parser(argparse.ArgumentParser):
    """argparse with one-line usage errors (exit status 2)."""

    def error(self, message: str):
        self.exit(2, f"error: {message} (see `{self.prog} --help`)\n")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m fmus", description="Export plants, controllers and closed loops as FMUs.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    commands.add_parser("list", help="list the registered exportables")
    export = commands.add_parser("export", help="export a model, block or diagram as an FMU")
    export.add_argument("name", metavar="TARGET", help="a name of `python -m fmus list`, or module:function")
    export.add_argument("--fmi", default="2.0", metavar="VERSION", help="FMI version: 2.0 or 3.0 (default 2.0)")
    export.add_argument("--interfaces", default="cs,me", metavar="LIST",
                        help="comma-separated interfaces: cs (Co-Simulation), me (Model Exchange); default cs,me")
    export.add_argument("--out", default=None, metavar="FILE", help="output file (default ID.fmu)")
    export.add_argument("--name", dest="name_opt", default=None, metavar="ID",
                        help="model identifier (a C identifier; default the target's name with _ for . and :)")
    export.add_argument("--source-only", action="store_true", help="do not build the binary for this platform")
    return parser


def _error(message) -> int:
    print(f"error: {' '.join(str(message).split(chr(10))[0].split())}", file=sys.stderr)
    return 1


def main(argv: Sequence[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    from fmus.export import FMUBuildError
    from blocks.symbolic.plant import is_identifier
    from fmus.export.registry import EXPORTABLES, identifier, load

    if args.command == "list":
        width = max(map(len, EXPORTABLES))
        for name, (_, line) in EXPORTABLES.items():
            print(f"{name:<{width}}  {line}")
        return 0
    from fmus.export import export_fmu
    from fmus.export.fmu import resolve_interfaces, resolve_version

    try:
        version, interfaces = resolve_version(args.fmi), resolve_interfaces(args.interfaces)
        name = args.name_opt or identifier(args.name)
        if not is_identifier(name):
            raise ValueError(f"the model name must be a C identifier (letters, digits, _), got {name!r}")
        target = load(args.name)
    except ValueError as error:
        parser.error(str(error))  # exit status 2
    out = args.out or f"{name}.fmu"
    logging.basicConfig(level=logging.INFO, format="%(message)s", stream=sys.stderr)  # what it builds, as it builds
    try:
        path = export_fmu(target, out, fmi_version=version, interfaces=interfaces, binary=not args.source_only,
                          name=name)
    except (ValueError, TypeError, FMUBuildError, OSError) as error:
        return _error(error)
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
