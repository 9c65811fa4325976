"""``python -m diagrams reproduce``: run every thesis scenario and write ``REPORT.md``.

For each scenario: its tables (every index of every variant) beside the
thesis' own values, its figures, and the readings of the text it uses. A scenario
whose table has declared open readings (:mod:`.readings`) gets "How the readings were
chosen": with ``readings_dir`` (``--readings DIR``, the folder of
``python -m diagrams readings NAME --out DIR/NAME``, or that table's folder itself) the
sweep's summary table and figure, the chosen reading, and the thesis' ranking claims no
sound reading reproduces with the closest figures; without it, the chosen and the previous
readings and the command that produces the evidence. No summary is committed: it is a
result of the blocks' code, which changes, and a stale one would be evidence of nothing.

The scenarios run side by side in ``jobs`` worker processes (``--jobs N``), the longest
first (:data:`COST`); the report is assembled in name order, so its files are the same whatever
``jobs`` is, but for the wall times. The first failure stops the other workers and is raised here
with its class and message; Ctrl-C ends the workers.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import multiprocessing.forkserver as forkserver
import os
import pickle
import shutil
import signal
import threading
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

from . import readings as rd
from . import registry
from .index import INDEX

__all__ = ["reproduce", "table_markdown", "readings_section", "longest_first", "default_jobs", "COST"]


def _fmt(v) -> str:
    if isinstance(v, (int, float)):
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return "" if v is None else str(v)


def table_markdown(metrics: dict) -> str:
    """Markdown table: rows = variant x index, columns = components, thesis value beside ours."""
    ours, theirs = metrics.get("variants", {}), metrics.get("thesis", {})
    rows = []
    for variant, indices in ours.items():
        for index, comps in indices.items():
            if not isinstance(comps, dict):
                rows.append((variant, index, {"value": comps}, {}))
                continue
            ref = theirs.get(variant, {}).get(index, {}) if isinstance(theirs.get(variant), dict) else {}
            rows.append((variant, index, comps, ref if isinstance(ref, dict) else {}))
    if not rows:
        return "(no table)\n"
    out = ["| variant | index | component | this project | thesis |", "|---|---|---|---|---|"]
    for variant, index, comps, ref in rows:
        for comp, value in comps.items():
            out.append(f"| {variant} | {index} | {comp} | {_fmt(value)} | {_fmt(ref.get(comp))} |")
    return "\n".join(out) + "\n"


def _readings_folder(readings_dir, name: str) -> Path | None:
    if readings_dir is None:
        return None
    base = Path(readings_dir)
    for folder in (base / name, base):
        path = folder / "readings.json"
        if path.exists() and json.loads(path.read_text()).get("table") == name:
            return folder
    return None


def _value(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def readings_section(name: str, readings_dir=None, out_dir=None) -> list[str]:
    """REPORT.md's "How the readings were chosen" for scenario ``name`` (lines; empty if it declares none).

    ``readings_dir``: where to look for its readings sweep (see the module docstring); the
    figure is copied to ``out_dir/name/readings.png`` so that the report's link holds.
    """
    if name not in rd.TABLES:
        return []
    t = rd.TABLES[name]
    lines = ["### How the readings were chosen", "",
             "Rule (README, \"How the readings were chosen\"): a reading must be consistent with the text and "
             "the physics; among those, the one holding the most of the thesis' ranking claims, then the "
             "closest to its figures (mean |ln(ours / thesis)|; within "
             f"{rd.TIE:g} of the closest, the one changing the fewest previous defaults), is the default.", ""]
    chosen = ", ".join(f"{k} = {_value(v)}" for k, v in t.chosen.items())
    previous = ", ".join(f"{k} = {_value(v)}" for k, v in t.previous.items())
    lines += [f"Chosen reading (the scenario's defaults): {chosen}. Previous defaults: {previous} "
              f"(`diagrams.scenarios.readings.previous_overrides({name!r})`).", ""]
    lines += ["Swept readings:", ""] + [
        f"- **{r.name}** {', '.join(map(_value, r.values))}: {r.reason}"
        + "".join(f" *Unsound: {_value(v)}*, {why}." for v, why in r.unsound.items()) for r in t.readings]
    lines += [f"- not swept, **{k}**: {v}" for k, v in t.fixed.items()] + [""]
    folder = _readings_folder(readings_dir, name)
    if folder is None:
        lines += ["The sweep that supports the choice is not part of this report; it is produced by "
                  f"`python -m diagrams readings {name} --out DIR/{name}` and included by "
                  "`python -m diagrams reproduce --out OUT --readings DIR`.", ""]
        return lines
    info = json.loads((folder / "readings.json").read_text())
    lines += [rd.summary_markdown(info, heading="####")]
    if out_dir is not None and (folder / "readings.png").exists():
        dest = Path(out_dir) / name / "readings.png"
        dest.parent.mkdir(parents=True, exist_ok=True)
        if dest.resolve() != (folder / "readings.png").resolve():
            shutil.copyfile(folder / "readings.png", dest)
        lines += [f"![readings]({name}/readings.png)", ""]
    declared = rd._label(t.chosen)
    if info["choice"] is None:
        lines += ["No sound combination was scored: the rule chooses nothing.", ""]
    elif info["choice"] != declared:
        lines += [f"**The rule chooses {info['choice']}, but the defaults are {declared}**: the defaults "
                  "were chosen on another sweep (another code or grid).", ""]
    else:
        lines += [f"The rule chooses {declared}: the defaults.", ""]
    missed = rd.unreproduced(info)
    if missed:
        lines += ["Claims of the thesis that no sound reading reproduces (closest sound combination, "
                  "ours against the thesis'):", ""]
        lines += [f"- {m['column']}: {m['claim']}: closest at {m['closest']}: {_fmt(m['ours'][0])} vs "
                  f"{_fmt(m['ours'][1])} (thesis {_fmt(m['thesis'][0])} vs {_fmt(m['thesis'][1])})" for m in missed]
        lines += [""]
    elif info["choice"] is not None:
        lines += ["Every ranking claim of the thesis holds under some sound reading.", ""]
    return lines


#: Seconds each thesis scenario took in a serial ``reproduce`` on this project's 2-core machine
#: (2026-12-21), by backend ("auto" counts as "c"): the pool starts the longest first, so that the
#: last to finish is a short one. Only the order depends on it, never a result; a scenario not
#: listed counts 0 (started last).
COST = {"c": {"thesis.ch3.hexagon": 6.6, "thesis.ch3.scale": 6.4, "thesis.ch4.comparison": 3.4,
              "thesis.ch4.figure_eight": 3.1, "thesis.ch2.comparison": 2.3, "thesis.ch2.triangle": 1.6},
        "python": {"thesis.ch3.hexagon": 20.2, "thesis.ch2.comparison": 17.4, "thesis.ch2.triangle": 15.5,
                   "thesis.ch3.scale": 14.7, "thesis.ch4.comparison": 5.5, "thesis.ch4.figure_eight": 2.2}}


def longest_first(names, backend: str = "auto") -> list[str]:
    """``names`` by :data:`COST` on ``backend``, the largest first (ties and unlisted ones in name order)."""
    cost = COST["python" if backend == "python" else "c"]
    return sorted(names, key=lambda n: (-cost.get(n, 0.0), n))


def default_jobs(n_scenarios: int) -> int:
    """``--jobs``' default: the machine's CPU count, at most one per scenario."""
    return max(1, min(os.cpu_count() or 1, n_scenarios))


def _run_one(name: str, out: Path, backend: str) -> dict:
    """One scenario run into ``out/name``: its ``wall`` time (its module imported before the clock
    starts), ``metrics``, PNG ``figures`` (relative to ``out``), ``description`` and ``readings``."""
    sc = registry.get(name)
    t = time.perf_counter()
    run = registry.run_scenario(name, out_dir=out / name, backend=backend)
    wall = time.perf_counter() - t
    return {"wall": wall, "metrics": run["metrics"], "description": sc.description, "readings": sc.readings,
            "figures": [str(Path(p).relative_to(out)) for p in run["files"] if Path(p).suffix == ".png"]}


def _crosses(exc: BaseException) -> bool:
    """Whether ``exc`` comes back from pickling as itself: the same class and message."""
    try:
        back = pickle.loads(pickle.dumps(exc))
    except Exception:  # noqa: BLE001 - any failure to cross the process boundary
        return False
    return type(back) is type(exc) and str(back) == str(exc)


def _portable(exc: Exception) -> Exception:
    """``exc`` if it crosses to the parent process as itself; else (an error whose constructor takes
    more than its message, say) the nearest of its classes that does, with the same message."""
    if _crosses(exc):
        return exc
    for cls in type(exc).__mro__[1:]:
        try:
            substitute = cls(str(exc))
        except Exception:  # noqa: BLE001
            continue
        if _crosses(substitute):
            return substitute
    return RuntimeError(str(exc))  # not reached: Exception(message) crosses


def _worker_start(environ: dict) -> None:
    """A worker takes the caller's environment of now (the fork server's is that of its start) and
    ignores Ctrl-C: the parent stops it (the terminal sends SIGINT to both)."""
    os.environ.clear()
    os.environ.update(environ)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _run_in_worker(name: str, out: Path, backend: str, scenario=None):
    """:func:`_run_one` in a worker process; ``scenario``: one registered by the caller (not shipped),
    registered here too. An error comes back with its class and message (see :func:`_portable`)."""
    if scenario is not None and name not in registry.names():
        registry.register(scenario)
    try:
        return _run_one(name, out, backend)
    except Exception as exc:  # noqa: BLE001
        portable = _portable(exc)
        if portable is exc:
            raise
        raise portable from exc


def _shipped_or_pickled(name: str):
    """None for a shipped scenario (the worker imports it by name), else the registered Scenario,
    checked to cross to a worker process (ScenarioError if it cannot)."""
    if name in INDEX:
        return None
    sc = registry.get(name)
    try:
        pickle.dumps(sc)
    except Exception as exc:  # noqa: BLE001
        raise registry.ScenarioError(
            f"scenario {name!r} cannot be sent to a worker process ({type(exc).__name__}: {exc}); define its "
            "functions at a module's top level, or run it with jobs=1 (--jobs 1)") from None
    return sc


#: What the fork server imports once for every worker it forks: the thesis' scenarios, and what a
#: run imports on first use (the figures' matplotlib; the C printer's sympy comes with the engine).
PRELOAD = ("diagrams.scenarios.report", *sorted({m for n, (m, _) in INDEX.items() if n.startswith("thesis.")}),
           "matplotlib.figure", "matplotlib.backends.backend_agg")


def _context():
    """'forkserver' where the platform has it (the workers are forks of a server that imported
    :data:`PRELOAD` once), else 'spawn'."""
    if "forkserver" not in mp.get_all_start_methods():
        return mp.get_context("spawn")
    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(list(PRELOAD))
    if threading.current_thread() is threading.main_thread():  # the server starts ignoring Ctrl-C (as
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # the workers do): no traceback of its
        try:  # imports on a Ctrl-C
            forkserver.ensure_running()
        finally:
            signal.signal(signal.SIGINT, previous)
    return ctx


def _stop(pool: ProcessPoolExecutor) -> None:
    """Cancel what has not started and end the running workers now (a failure or Ctrl-C)."""
    for process in list((getattr(pool, "_processes", None) or {}).values()):  # no public way before 3.14
        process.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


def _run_parallel(todo: list[str], out: Path, backend: str, jobs: int, done) -> dict:
    """Every scenario of ``todo`` in a pool of ``jobs`` worker processes, longest first:
    ``{name: _run_one's answer}``; ``done()`` after each. The first failure stops the rest and is
    raised (a worker that died: RuntimeError naming the scenarios not finished)."""
    sent = {name: _shipped_or_pickled(name) for name in todo}
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=_context(), initializer=_worker_start,
                               initargs=(dict(os.environ),))
    out = out.absolute()  # the workers' working folder is the fork server's
    runs = {}
    try:
        futures = {pool.submit(_run_in_worker, name, out, backend, sent[name]): name
                   for name in longest_first(dict.fromkeys(todo), backend)}  # a name given twice runs once
        for future in as_completed(futures):
            try:
                runs[futures[future]] = future.result()
            except BrokenProcessPool as exc:
                unfinished = ", ".join(n for n in futures.values() if n not in runs)
                raise RuntimeError(f"a worker process died while running one of {unfinished} ({exc})") from None
            done()
    except BaseException:
        _stop(pool)
        raise
    pool.shutdown(wait=True)
    return runs


def _section(name: str, run: dict, readings_dir, out: Path) -> list[str]:
    """REPORT.md's section of one scenario run (:func:`_run_one`'s answer)."""
    lines = [f"## {name}", "", run["description"], "", f"Wall time: {run['wall']:.1f} s.", "",
             table_markdown(run["metrics"])]
    lines += [f"![{Path(p).stem}]({p})" for p in run["figures"]] + [""]
    if run["readings"]:
        lines += ["Readings of the text:", ""] + [f"- **{k}**: {v}" for k, v in run["readings"].items()] + [""]
    return lines + readings_section(name, readings_dir, out)


def reproduce(out_dir, names=None, progress: bool = True, readings_dir=None, backend: str = "auto",
              jobs: int | None = None) -> Path:
    """Run the thesis scenarios (all by default) into ``out_dir``; return the report's path.

    ``readings_dir``: a folder of readings sweeps for the "How the readings were chosen" sections;
    ``backend``: :func:`~diagrams.engine.simulate`'s; ``jobs``: worker processes running the
    scenarios side by side (default :func:`default_jobs`; 1: one after another in this process). The
    files written are the same whatever ``jobs`` is, but for the wall times. A scenario registered
    by the caller is sent to the workers pickled: its functions must be a module's top-level ones."""
    start = time.perf_counter()
    if readings_dir is not None and not Path(readings_dir).is_dir():
        raise rd.ReadingsError(f"--readings {readings_dir}: no such folder")
    todo = list(names or [n for n in registry.names() if n.startswith("thesis.")])
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise registry.ScenarioError(f"--jobs {jobs} must be a positive integer")
    for name in todo:
        if name not in INDEX:
            registry.get(name)  # an unknown name is refused before anything runs (a shipped one is not imported)
    jobs = default_jobs(len(todo)) if jobs is None else min(jobs, max(1, len(todo)))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(todo), desc="reproducing", unit="scenario")
    done = bar.update if bar else (lambda: None)
    try:
        if jobs == 1:
            runs = {}
            for name in todo:
                runs[name] = _run_one(name, out, backend)
                done()
        else:
            runs = _run_parallel(todo, out, backend, jobs, done)
    finally:
        if bar:
            bar.close()
    sections = []
    for name in todo:
        sections += _section(name, runs[name], readings_dir, out)
    total = time.perf_counter() - start
    head = ["# Reproduction of the thesis' simulations", "",
            "Generated by `python -m diagrams reproduce`. Each table sets this project's "
            "figures beside the thesis' own; the readings of the text each scenario uses follow it.", "",
            f"Wall time: {total:.1f} s in all, {jobs} job{'s' if jobs > 1 else ''} "
            f"({'worker processes side by side' if jobs > 1 else 'one scenario after another'}, `--jobs`).", ""]
    report = out / "REPORT.md"
    report.write_text("\n".join(head + sections) + "\n")
    (out / "index.json").write_text(json.dumps({"scenarios": todo}, indent=2) + "\n")
    return report
