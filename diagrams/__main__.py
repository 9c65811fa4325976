"""Command line: ``python -m diagrams list | show NAME | run NAME --out DIR | reproduce --out DIR [--jobs N]
| draw NAME --out FILE | bench | sweep NAME --out DIR [--grid k=1,2] [--seeds N] | sweep-summary DIR | blocks [NAME]
| export-ssp NAME --out F.ssp [--set k=v] | run-ssp F.ssp --out DIR
| readings NAME --out DIR [--grid-size small|full] [--workers N]``.

Exit codes (the same as ``python -m fmus``, :mod:`blocks.cli`): 0 done; 2 bad arguments (an unknown
scenario, parameter or variant, a malformed value, a parameter out of its range, a bad sweep
request, a path that cannot be read or written: refused before any work); 1 a run that failed; 130
interrupted; 141 the reader of standard output went away (``| head``, quietly). Every error is one
line ``error: ...`` on standard error naming the culprit, never a traceback; a warning one line
``warning: ...``.
"""

from __future__ import annotations

import sys
import warnings

from blocks.cli import (BAD_ARGUMENTS, INTERRUPTED, RUN_FAILED, BadArgument, Parser, end_broken_pipe, error,
                        file_to_read, file_to_write, folder_to_write, one_line, positive_seconds)

#: The end of :func:`diagrams.ssp.load_ssp`'s message for an SSP without a step size, which names
#: the Python API; the command line names its option instead.
_SSP_NO_STEP = "pass load_ssp(..., dt=...)"


class _ProgressLine:
    """``run``'s ``\\r  variant: t = ... of ... s`` line on standard error (a long run shows it moves);
    :meth:`end` ends it, so that an error or a warning starts a line of its own."""

    def __init__(self):
        self.open = False

    def show(self, variant: str, t: float, t_end: float) -> None:
        done = t >= t_end
        self.open = True  # before the print: a Ctrl-C that lands in it still finds the line to end
        print(f"\r  {variant}: t = {t:.6g} of {t_end:g} s", end="\n" if done else "", file=sys.stderr, flush=True)
        self.open = not done

    def end(self) -> None:
        if self.open:
            print(file=sys.stderr, flush=True)
            self.open = False


def _variant(scenarios, args):
    """``(diagram, simulation settings)`` of ``args.name``'s variant ``args.variant`` (default: the first)
    with the ``--set`` overrides; ScenarioError for a variant it does not have."""
    sc = scenarios.get(args.name)
    variants = sc.variants(sc.params(scenarios.parse_overrides(args.set)))
    key = next(iter(variants), None) if args.variant is None else args.variant
    if key not in variants:
        raise scenarios.ScenarioError(f"scenario {args.name!r} has no variant {key!r}; variants: {', '.join(variants)}")
    return variants[key]


def _backend_option(parser) -> None:
    parser.add_argument("--backend", choices=("auto", "c", "python"), default="auto",
                        help="evaluate the blocks written as equations in fused generated C ('c'), in Python "
                             "('python'), or in C where a compiler is found ('auto', the default)")


def _max_runs_option(parser) -> None:
    from .scenarios.sweep import MAX_RUNS

    parser.add_argument("--max-runs", type=int, default=MAX_RUNS, metavar="N",
                        help=f"refuse a sweep of more runs (grid points x seeds) than N (default {MAX_RUNS})")


def _parser() -> Parser:
    ap = Parser(prog="python -m diagrams", description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("list", help="list the registered scenarios")
    shw = sub.add_parser("show", help="a scenario's parameters (defaults, units, what each accepts) and variants")
    shw.add_argument("name")
    run = sub.add_parser("run", help="run one scenario and write its CSV, metrics and figures")
    run.add_argument("name")
    run.add_argument("--out", required=True, help="output folder")
    run.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     help="override a scenario parameter (repeatable)")
    run.add_argument("--no-figures", action="store_true")
    _backend_option(run)
    sub.add_parser("bench", help="print the benchmarks")
    rep = sub.add_parser("reproduce", help="run every thesis scenario and write DIR/REPORT.md")
    rep.add_argument("--out", required=True, help="output folder")
    rep.add_argument("--only", action="append", default=None, metavar="NAME", help="run only these scenarios")
    _backend_option(rep)
    rep.add_argument("--jobs", type=int, default=None, metavar="N",
                     help="worker processes running the scenarios side by side (default: one per CPU, at most "
                          "one per scenario; 1: one after another in this process)")
    rep.add_argument("--readings", default=None, metavar="DIR",
                     help="folder of readings sweeps (python -m diagrams readings NAME --out DIR/NAME) for the "
                          "report's 'How the readings were chosen'")
    drw = sub.add_parser("draw", help="write a scenario's wiring as DOT (SVG/PNG with Graphviz)")
    drw.add_argument("name")
    drw.add_argument("--out", required=True, help="FILE.dot, FILE.svg, FILE.png or FILE.pdf")
    drw.add_argument("--variant", default=None, help="which variant's diagram (default: the first)")
    drw.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    swp = sub.add_parser("sweep", help="run a scenario over a parameter grid and/or seeds on dask.distributed")
    swp.add_argument("name")
    swp.add_argument("--out", required=True, help="output folder (a second call resumes the sweep in it)")
    swp.add_argument("--grid", action="append", default=[], metavar="NAME=V1,V2,...",
                     help="swept parameter and its values, Python literals (repeatable: Cartesian product)")
    swp.add_argument("--seeds", type=int, default=None, metavar="N", help="set the 'seed' parameter to 0..N-1")
    swp.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     help="fixed override of a scenario parameter (repeatable)")
    swp.add_argument("--scheduler", default=None, metavar="ADDRESS",
                     help="an existing Dask scheduler, tcp://HOST:PORT (default: a local cluster)")
    swp.add_argument("--workers", type=int, default=None, metavar="N",
                     help="worker processes of the local cluster (default: one per core)")
    swp.add_argument("--save-results", action="store_true", help="also write each run's result CSVs")
    swp.add_argument("--run-timeout", type=float, default=None, metavar="SECONDS",
                     help="a run still going after SECONDS is stopped (its worker restarted) and recorded as failed")
    _max_runs_option(swp)
    _backend_option(swp)
    blk = sub.add_parser("blocks", help="the block library: every block's ports, parameters and one line; "
                                        "NAME for one block in full")
    blk.add_argument("block", nargs="?", default=None, metavar="NAME")
    ssum = sub.add_parser("sweep-summary", help="rebuild a sweep folder's summary from its run files")
    ssum.add_argument("out", metavar="DIR")
    _max_runs_option(ssum)
    xsp = sub.add_parser("export-ssp", help="write a scenario's diagram as an SSP archive (FmuBlocks and plants)")
    xsp.add_argument("name")
    xsp.add_argument("--out", required=True, help="the .ssp file")
    xsp.add_argument("--variant", default=None, help="which variant's diagram (default: the first)")
    xsp.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    rsp = sub.add_parser("run-ssp", help="run an SSP archive in this master: DIR/result.csv")
    rsp.add_argument("ssp", metavar="F.ssp")
    rsp.add_argument("--out", required=True, help="output folder")
    rsp.add_argument("--dt", type=positive_seconds, default=None, metavar="SECONDS",
                     help="master step where the SSP gives none")
    rdg = sub.add_parser("readings", help="sweep a thesis table's open readings; score rankings and distance")
    rdg.add_argument("name", help="the table's scenario (thesis.ch2.comparison, thesis.ch4.comparison)")
    rdg.add_argument("--out", required=True, help="output folder (a second call resumes the sweep in it)")
    rdg.add_argument("--grid-size", default="full", metavar="small|full",
                     help="full: every combination; small: the previous defaults and the chosen reading")
    rdg.add_argument("--workers", type=int, default=None, metavar="N",
                     help="worker processes of the local cluster (default: one per core)")
    rdg.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     help="fixed override of a scenario parameter (repeatable)")
    return ap


# ------------------------------------------------------------------------ the commands
def _list(args, line):
    from . import scenarios

    for name in scenarios.names():
        print(f"{name:32s} {scenarios.describe(name)}")


def _show(args, line):
    from . import scenarios

    print(scenarios.show(args.name))


def _run(args, line):
    from . import scenarios

    folder_to_write(args.out)
    out = scenarios.run_scenario(args.name, scenarios.parse_overrides(args.set), args.out,
                                 figures=not args.no_figures, progress=lambda v: print(f"  {v} done", flush=True),
                                 on_time=line.show, backend=args.backend)
    print(f"{args.name}: wrote {len(out['files'])} files to {args.out}")


def _reproduce(args, line):
    from .scenarios.report import reproduce

    folder_to_write(args.out)
    try:
        report = reproduce(args.out, args.only, readings_dir=args.readings, backend=args.backend, jobs=args.jobs)
    except KeyboardInterrupt:
        return error("interrupted; REPORT.md not written", INTERRUPTED)
    print(f"wrote {report}")


def _draw(args, line):
    from . import scenarios
    from .draw import check_target, draw

    file_to_write(args.out)
    try:
        check_target(args.out)
    except ValueError as e:  # a suffix draw cannot write: a bad argument, checked before any build
        raise BadArgument(str(e)) from None
    for path in draw(_variant(scenarios, args)[0], args.out):
        print(f"wrote {path}")


def _sweep(args, line):
    from . import scenarios
    from .scenarios.sweep import parse_grid, sweep

    folder_to_write(args.out)
    try:
        out = sweep(args.name, args.out, parse_grid(args.grid), args.seeds, scenarios.parse_overrides(args.set),
                    scheduler=args.scheduler, workers=args.workers, save_results=args.save_results, progress=True,
                    backend=args.backend, max_runs=args.max_runs, run_timeout=args.run_timeout)
    except KeyboardInterrupt:
        return error(f"interrupted; run the same command again to resume the sweep in {args.out}", INTERRUPTED)
    print(f"{args.name}: {len(out['executed'])} runs executed, {len(out['skipped'])} already done, "
          f"{len(out['failed'])} failed; summary in {out['files'][1]}")
    if out["lost"]:
        return error(f"{len(out['lost'])} runs lost (worker failures); run the same command again to retry them",
                     RUN_FAILED)


def _sweep_summary(args, line):
    from .scenarios.sweep import summarize

    folder_to_write(args.out, "DIR")
    for path in summarize(args.out, args.max_runs):
        print(f"wrote {path}")


def _export_ssp(args, line):
    from . import scenarios
    from .ssp import export_ssp

    file_to_write(args.out)
    diagram, sim = _variant(scenarios, args)
    print(f"wrote {export_ssp(diagram, args.out, dt=sim['dt'], t_end=sim['t_end'])}")


def _run_ssp(args, line):
    from pathlib import Path

    from . import simulate
    from .ssp import SspError, load_ssp

    file_to_read(args.ssp, "F.ssp")
    folder_to_write(args.out)
    try:
        d = load_ssp(args.ssp, dt=args.dt)
    except SspError as e:
        if str(e).endswith(_SSP_NO_STEP):  # a missing option, not a broken file
            raise BadArgument(f"{str(e)[:-len(_SSP_NO_STEP)]}give the master step: --dt SECONDS") from None
        raise
    exp = d.experiment
    res = simulate(d, exp["t_end"], exp["dt"], t0=exp["t0"])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    res.to_csv(out / "result.csv")
    print(f"wrote {out / 'result.csv'} ({len(res.time)} points, t = {exp['t0']:g}..{exp['t_end']:g} s, "
          f"dt = {exp['dt']:g} s)")


def _blocks(args, line):
    from .catalogue import CatalogueError, format_block, format_list

    try:
        print(format_list() if args.block is None else format_block(args.block))
    except CatalogueError as e:
        raise BadArgument(str(e)) from None


def _readings(args, line):
    from . import scenarios
    from .scenarios.readings import readings

    folder_to_write(args.out)
    try:
        out = readings(args.name, args.out, args.grid_size, scenarios.parse_overrides(args.set),
                       workers=args.workers, progress=True)
    except KeyboardInterrupt:
        return error(f"interrupted; run the same command again to resume the readings in {args.out}", INTERRUPTED)
    choice = out["choice"]["label"] if out["choice"] else "none (no sound combination scored)"
    print(f"{args.name}: {len(out['executed'])} runs executed, {len(out['skipped'])} already done, "
          f"{len(out['failed'])} failed, {out['seconds']:.1f} s; chosen by the rule: {choice}; "
          f"summary in {out['files'][1]}")
    if out["lost"] or out["failed"]:
        return error(f"{len(out['lost'])} runs lost, {len(out['failed'])} failed; see {out['files'][1]}", RUN_FAILED)


def _bench(args, line):
    from .bench import run as bench

    bench()


_COMMANDS = {"list": _list, "show": _show, "run": _run, "reproduce": _reproduce, "draw": _draw, "sweep": _sweep,
             "sweep-summary": _sweep_summary, "export-ssp": _export_ssp, "run-ssp": _run_ssp, "blocks": _blocks,
             "readings": _readings, "bench": _bench}


def _bad_arguments() -> tuple:
    """The errors that mean a bad argument (exit 2): a refusal before any work."""
    from blocks import ParameterError

    from .errors import RunRequestError
    from .scenarios import ScenarioError
    from .scenarios.jsonfiles import JsonFileError
    from .scenarios.readings import ReadingsError
    from .scenarios.sweep import SweepError

    return BadArgument, ScenarioError, SweepError, ReadingsError, ParameterError, RunRequestError, JsonFileError


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    line = _ProgressLine()

    def show_warning(message, category, filename, lineno, file=None, text=None) -> None:
        line.end()
        print(f"warning: {one_line(message)}", file=sys.stderr, flush=True)

    shown, warnings.showwarning = warnings.showwarning, show_warning
    try:
        code = _COMMANDS[args.cmd](args, line) or 0
        sys.stdout.flush()  # a reader gone away (| head) is found here, not at the interpreter's exit
        return code
    except BrokenPipeError:
        return end_broken_pipe()
    except KeyboardInterrupt:
        line.end()
        return error("interrupted", INTERRUPTED)
    except Exception as e:  # noqa: BLE001 - whatever went wrong, one line naming it, never a traceback
        line.end()
        if isinstance(e, _bad_arguments()):
            return error(e, BAD_ARGUMENTS)
        if isinstance(e, (ValueError, RuntimeError, OSError)):
            return error(e, RUN_FAILED)
        return error(f"{type(e).__name__}: {e}", RUN_FAILED)
    finally:
        warnings.showwarning = shown


if __name__ == "__main__":
    sys.exit(main())
