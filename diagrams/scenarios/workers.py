"""Thesis scenarios run side by side in worker processes (``reproduce --jobs N``).

The longest first (:data:`COST`), so that the last to finish is a short one; workers forked from a
server that imported the scenarios once (:data:`PRELOAD`; 'spawn' where there is no fork server),
each with the caller's environment of now, ignoring Ctrl-C (the parent ends them). The first
failure stops the other workers and is raised in the caller with its class and message (an error
that does not survive pickling comes back as its nearest class that does, same message).
"""

from __future__ import annotations

import multiprocessing as mp
import multiprocessing.forkserver as forkserver
import os
import pickle
import signal
import threading
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

from . import registry
from .index import INDEX

__all__ = ["run_one", "run_parallel", "longest_first", "default_jobs", "COST", "PRELOAD"]


#: Seconds each thesis scenario took in a serial ``reproduce`` on this project's 2-core machine
#: (2026-12-21, the mean of two alternated runs), by backend ("auto" counts as "c"): the pool starts
#: the longest first, so that the last to finish is a short one. Only the order depends on it, never
#: a result; a scenario not listed counts 0 (started last).
COST = {"c": {"thesis.ch3.hexagon": 5.3, "thesis.ch3.scale": 3.4, "thesis.ch2.comparison": 2.1,
              "thesis.ch4.comparison": 2.0, "thesis.ch2.triangle": 1.8, "thesis.ch4.figure_eight": 1.3},
        "python": {"thesis.ch3.hexagon": 17.4, "thesis.ch2.comparison": 15.4, "thesis.ch2.triangle": 15.3,
                   "thesis.ch3.scale": 6.1, "thesis.ch4.figure_eight": 2.8, "thesis.ch4.comparison": 2.6}}


def longest_first(names, backend: str = "auto") -> list[str]:
    """``names`` by :data:`COST` on ``backend``, the largest first (ties and unlisted ones in name order)."""
    cost = COST["python" if backend == "python" else "c"]
    return sorted(names, key=lambda n: (-cost.get(n, 0.0), n))


def default_jobs(n_scenarios: int) -> int:
    """``--jobs``' default: the machine's CPU count, at most one per scenario."""
    return max(1, min(os.cpu_count() or 1, n_scenarios))


def run_one(name: str, out: Path, backend: str) -> dict:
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
    """:func:`run_one` in a worker process; ``scenario``: one registered by the caller (not shipped),
    registered here too. An error comes back with its class and message (see :func:`_portable`)."""
    if scenario is not None and name not in registry.names():
        registry.register(scenario)
    try:
        return run_one(name, out, backend)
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
PRELOAD = ("diagrams.scenarios.workers", *sorted({m for n, (m, _) in INDEX.items() if n.startswith("thesis.")}),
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


def run_parallel(todo: list[str], out: Path, backend: str, jobs: int, done) -> dict:
    """Every scenario of ``todo`` in a pool of ``jobs`` worker processes, longest first:
    ``{name: run_one's answer}``; ``done()`` after each. The first failure stops the rest and is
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
