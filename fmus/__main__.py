"""Command line: list the exportable plants and export one as an FMU.

    python -m fmus list
    python -m fmus export NAME [--fmi 2.0|3.0] [--interfaces cs,me] [--out FILE.fmu] [--source-only]

Errors print one line ``error: ...`` on stderr. Exit status 2: bad arguments (an unknown command
or option, a missing NAME, an unknown plant, FMI version or interface), nothing done; status 1: the
export failed (the output folder does not exist, the binary could not be built, an
FMU failed).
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
    parser = _Parser(prog="python -m fmus", description="Export the thesis plants as FMUs.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    commands.add_parser("list", help="list the exportable plants")
    export = commands.add_parser("export", help="export a plant as an FMU")
    export.add_argument("name", metavar="NAME", help="plant name (see `python -m fmus list`)")
    export.add_argument("--fmi", default="2.0", metavar="VERSION", help="FMI version: 2.0 or 3.0 (default 2.0)")
    export.add_argument("--interfaces", default="cs,me", metavar="LIST",
                        help="comma-separated interfaces: cs (Co-Simulation), me (Model Exchange); default cs,me")
    export.add_argument("--out", default=None, metavar="FILE", help="output file (default NAME.fmu)")
    export.add_argument("--source-only", action="store_true", help="do not build the binary for this platform")
    return parser


def _error(message) -> int:
    print(f"error: {' '.join(str(message).split(chr(10))[0].split())}", file=sys.stderr)
    return 1


def main(argv: Sequence[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    from blocks.robots.models import PLANTS

    from fmus.export import FMUBuildError

    if args.command == "list":
        for name in sorted(PLANTS):
            print(f"{name}\t{PLANTS[name]().description}")
        return 0
    from fmus.export import export_fmu
    from fmus.export.fmu import resolve_interfaces, resolve_model, resolve_version

    try:
        plant = resolve_model(args.name)
        version, interfaces = resolve_version(args.fmi), resolve_interfaces(args.interfaces)
    except ValueError as error:
        parser.error(str(error))  # exit status 2
    out = args.out or f"{args.name}.fmu"
    logging.basicConfig(level=logging.INFO, format="%(message)s", stream=sys.stderr)  # what it builds, as it builds
    try:
        path = export_fmu(plant, out, fmi_version=version, interfaces=interfaces, binary=not args.source_only)
    except (ValueError, FMUBuildError, OSError) as error:
        return _error(error)
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
