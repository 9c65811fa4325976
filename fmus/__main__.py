"""Command line: list what can be exported and export it as an FMU.

    python -m fmus list
    python -m fmus export TARGET [--fmi 2.0|3.0] [--interfaces cs,me] [--out FILE.fmu] [--name ID] [--source-only]

TARGET is a name of ``python -m fmus list`` (what installed applications register:
:mod:`fmus.export.registry`) or ``module:function`` returning a symbolic model, a block with
equations or a diagram of them. Errors print one line ``error: ...`` on stderr, never a traceback
(:mod:`blocks.cli`, as ``python -m diagrams``). Exit status 2: bad arguments (an unknown command or
option, a missing or unknown TARGET, FMI version or interface, a model name that is not a C
identifier, an output file that cannot be written: its folder missing), nothing done; status 1:
the export failed (the target function raised or exited, returned nothing that can be exported,
the binary could not be built); 130 interrupted; 141 the reader of standard output went away.
"""

from __future__ import annotations

import os
import sys
from typing import Sequence

from blocks.cli import INTERRUPTED, RUN_FAILED, Parser, end_broken_pipe, error, file_to_write


def _parser() -> Parser:
    parser = Parser(prog="python -m fmus", description="Export plants, controllers and closed loops as FMUs.")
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


def _target(name: str):
    """What the target builds, or ``(None, exit status)`` after its one-line error: a ValueError of
    :func:`~fmus.export.registry.load` is a bad argument (raised as such); a target function that
    raises (:class:`~fmus.export.registry.TargetFailed`), exits or returns nothing exportable is an
    export that failed."""
    from fmus.export.registry import TargetFailed, load

    try:
        target = load(name)
    except ValueError:
        raise  # unknown, cannot be imported, no such function: a bad argument
    except TargetFailed as exc:  # the target's function raised
        return None, error(exc, RUN_FAILED)
    except SystemExit as exc:
        return None, error(f"export target {name!r} exited (SystemExit: {exc.code!r}) instead of returning a model",
                           RUN_FAILED)
    except Exception as exc:  # noqa: BLE001 - its module failed to load: whatever it raised, one line
        return None, error(f"export target {name!r} failed: {type(exc).__name__}: {exc}", RUN_FAILED)
    if target is None or isinstance(target, (str, bytes, os.PathLike, bool, int, float, complex)):
        return None, error(f"export target {name!r} returned {type(target).__name__} {str(target)[:60]!r}, not a "
                           "symbolic model, a block with equations or a diagram", RUN_FAILED)
    return target, None


def _export(parser, args) -> int:
    import logging

    from blocks.symbolic.plant import is_identifier
    from fmus.export import FMUBuildError, export_fmu
    from fmus.export.fmu import resolve_interfaces, resolve_version
    from fmus.export.registry import identifier

    def check_name(name):
        if not is_identifier(name):
            raise ValueError(f"the model name must be a C identifier (letters, digits, _), got {name!r}")
        return name

    try:  # the options first, then the target (its function runs), then what follows from its name
        version, interfaces = resolve_version(args.fmi), resolve_interfaces(args.interfaces)
        name = None if args.name_opt is None else check_name(args.name_opt)
        out = None if args.out is None else file_to_write(args.out)
        target, failed = _target(args.name)
        name = check_name(identifier(args.name)) if name is None else name
        out = file_to_write(f"{name}.fmu") if out is None else out
    except ValueError as exc:
        parser.error(str(exc))  # exit status 2
    if failed is not None:
        return failed
    logging.basicConfig(level=logging.INFO, format="%(message)s", stream=sys.stderr)  # what it builds, as it builds
    try:
        path = export_fmu(target, out, fmi_version=version, interfaces=interfaces, binary=not args.source_only,
                          name=name)
    except (ValueError, TypeError, FMUBuildError, OSError) as exc:
        return error(exc, RUN_FAILED)
    except Exception as exc:  # noqa: BLE001 - one line, never a traceback
        return error(f"{type(exc).__name__}: {exc}", RUN_FAILED)
    print(path)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "list":
            from fmus.export.registry import exportables

            known = exportables()
            width = max(map(len, known), default=0)
            for name, (_, line) in known.items():
                print(f"{name:<{width}}  {line}")
            code = 0
        else:
            code = _export(parser, args)
        sys.stdout.flush()  # a reader gone away (| head) is found here, not at the interpreter's exit
        return code
    except BrokenPipeError:
        return end_broken_pipe()
    except KeyboardInterrupt:
        return error("interrupted", INTERRUPTED)


if __name__ == "__main__":
    sys.exit(main())
