"""Parameter and Monte-Carlo sweeps of a scenario on dask.distributed.

``sweep(target, out_dir, grid={"k": [1, 2]}, seeds=50)`` runs every point of
the grid (the Cartesian product of its values, first key outermost) with the
``seed`` parameter set to 0 .. seeds-1 for each point. ``target`` is a
registered scenario's name, or a function ``fn(params) -> dict of metrics``
(``params`` = overrides, grid point and seed; it must be importable by the
workers, e.g. defined at module level). Runs go to a ``LocalCluster`` started
and closed by the call (one single-threaded worker process per core), to an
existing cluster (``scheduler="tcp://HOST:PORT"``), or to a given ``client``.
With ``run_timeout`` (``--run-timeout SECONDS``) a run still going after that
long is a failed run (``"error": "RunTimeout: ..."``, ``"timed_out": true``,
the time it took) and its worker process is restarted (killing the run); where
the worker cannot be restarted (no nanny) it is abandoned with the run in a
thread, and said. A run stuck in C code that holds the GIL cannot be stopped
from its own worker: it then blocks that worker.

A run's metrics are the scenario's ``metrics(params, results)`` flattened to
scalars (:func:`flatten`): nested keys joined by ``.``, the ``variants`` level
dropped, list items numbered from 1 (``FFOISM.IAE.x_e``, ``FFOISM.TV_tau[2]``),
non-numbers left out. Each run is a pure function of its parameters, so it
gives the same bits serially (:func:`run_one`) and on any worker.

Layout of ``out_dir`` (every file is written by the calling process as soon
as its run completes, atomically and as strict JSON: :mod:`.jsonfiles`):

* ``sweep.json``: the manifest (target, grid, seeds, overrides). Running the
  same sweep again skips the runs whose file holds a run record; a damaged run
  file (cut short, not JSON, not the record of its run) is named in a
  :class:`SweepWarning`, moved aside to ``runs/<name>.json.damaged-<n>`` and
  run again; a damaged ``sweep.json`` is refused, named. A different sweep in
  the same folder is refused.
* ``runs/<name>.json``: one per run, ``name`` = ``k=2,seed=7`` (grid keys in
  order, then seed; ``default`` for a single run; characters other than
  ``A-Za-z0-9._+-=,`` replaced by ``_`` with a hash of the exact name
  appended). It holds ``name``, ``params``, ``seconds`` and ``metrics``, or
  ``error`` (``"Type: message"``) for a run that raised. A non-finite metric
  is ``null`` there, with ``"non_finite": {"/metrics/<index>": "nan"}`` (or
  ``"inf"``, ``"-inf"``) beside it: every file is strict JSON that jq and
  ``json.load`` read; :func:`summarize` reads the numbers back.
* ``results/<name>/<variant>.csv`` with ``save_results`` (runs executed by
  this call only), written before the run's JSON.
* ``summary.csv``, ``summary.md``, ``summary.png``: per grid point and index
  n, mean, std (ddof 1), min, max over the successful runs (``nan`` where a
  run gave NaN); failed and missing runs. :func:`summarize` rebuilds them from
  the manifest and run files alone, and refuses a damaged one by its name.
"""

from __future__ import annotations

import ast
import contextlib
import csv
import hashlib
import io
import itertools
import json
import logging
import math
import os
import re
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np

from . import jsonfiles, registry
from ..engine import simulate

__all__ = ["sweep", "summarize", "run_one", "run_timed", "flatten", "parse_grid", "plan", "size", "read_manifest",
           "read_run", "SweepError", "SweepWarning", "MAX_RUNS"]

CONNECT_TIMEOUT = 5.0
_SAFE = re.compile(r"[^A-Za-z0-9._+=,-]")
_MANIFEST_BYTES, _RUN_BYTES = 4 << 20, 64 << 20  # the largest sweep.json and run file read

#: The most runs (grid points x seeds) a sweep may have unless the call raises it (``max_runs=``,
#: ``--max-runs N``): checked before anything runs or is planned; a day of one-second runs on one
#: core, and as many files in one folder.
MAX_RUNS = 100_000


class SweepError(ValueError):
    """A bad sweep argument, an unreachable scheduler, a folder holding another sweep, or a damaged
    sweep file (named)."""


class SweepWarning(UserWarning):
    """Something the user should know of (one line): a damaged run file moved aside and run again,
    more workers than cores."""


#: A Dask scheduler's address: ``[PROTOCOL://]HOST:PORT`` (an IPv6 host in brackets).
_ADDRESS = re.compile(r"(?:(?:tcp|tls|ws|wss|ucx)://)?(?:\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):([0-9]{1,5})")


def _check_cluster(scheduler, client, workers) -> None:
    """Refuse a malformed scheduler address, a bad worker count or one that does not apply; say
    (a SweepWarning) when more workers than cores are asked for."""
    if scheduler is not None:
        match = _ADDRESS.fullmatch(scheduler) if isinstance(scheduler, str) else None
        if not match or not 0 < int(match.group(1)) < 65536:
            raise SweepError(f"--scheduler {scheduler!r} is not a Dask scheduler address: tcp://HOST:PORT")
    if workers is None:
        return
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise SweepError(f"--workers {workers!r} must be a positive integer")
    if scheduler is not None or client is not None:
        raise SweepError("--workers applies to the local cluster only, not with --scheduler or a client")
    cores = os.cpu_count() or 1
    if workers > cores:
        warnings.warn(f"--workers {workers} is more than the {cores} cores of this machine: the runs share them, "
                      "each takes longer", SweepWarning, stacklevel=3)


# ------------------------------------------------------------------------ planning
def parse_grid(items) -> dict:
    """``["k=1,2,5", "mode=fast,slow", "g=[1,2],[3,4]"]`` -> ``{"k": [1, 2, 5], ...}`` (Python literals)."""
    grid = {}
    for item in items or ():
        key, eq, text = item.partition("=")
        key = key.strip()
        if not eq or not key:
            raise SweepError(f"--grid {item!r} must be written name=value1,value2,...")
        if not text.strip():
            raise SweepError(f"--grid {item!r} has no values")
        if key in grid:
            raise SweepError(f"--grid {key!r} is given twice")
        if len(text) > registry.MAX_VALUE_CHARS * 10:
            raise SweepError(f"--grid {key[:80]!r}: the values have {len(text)} characters, more than "
                             f"{registry.MAX_VALUE_CHARS * 10}")
        try:
            values = _literal(f"[{text}]", None)
            if values is None:
                parts = [t.strip() for t in text.split(",")]
                if not all(parts):
                    raise SweepError(f"--grid {item!r} has an empty value") from None
                values = [_literal(t, t) for t in parts]
        except (RecursionError, MemoryError):
            raise SweepError(f"--grid {key[:80]!r}: a value is nested too deep to read") from None
        grid[key] = values
    return grid


def _literal(text, otherwise):
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError, TypeError):
        return otherwise


def _text(v) -> str:
    return v if isinstance(v, str) else json.dumps(v, separators=(",", ":"))


def run_name(params: dict) -> str:
    """The file-safe name of a run (see the module docstring)."""
    raw = ",".join(f"{k}={_text(v)}" for k, v in params.items()) or "default"
    safe = _SAFE.sub("_", raw)
    if safe != raw or len(safe) > 120 or safe.startswith("."):
        safe = f"{safe[:100]}-{hashlib.sha1(raw.encode()).hexdigest()[:8]}"
    return safe


def size(grid: dict, seeds: int | None) -> int:
    """How many runs the sweep has: grid points (the product of the value counts) x seeds."""
    return math.prod(len(v) for v in grid.values()) * (seeds or 1)


def _check_size(grid: dict, seeds, max_runs) -> None:
    if isinstance(max_runs, bool) or not isinstance(max_runs, int) or max_runs < 1:
        raise SweepError(f"--max-runs {max_runs!r} must be a positive integer")
    n = size(grid, seeds)
    if n > max_runs:
        raise SweepError(f"the sweep has {n:.4g} runs (grid points x seeds), more than the limit of {max_runs}; "
                         "raise it with --max-runs N (max_runs=N) if you mean it")


def plan(grid: dict, seeds: int | None) -> list[tuple[str, dict]]:
    """``[(name, swept params)]`` in run order: grid points (first key outermost), then seeds."""
    keys = list(grid)
    runs = []
    for values in itertools.product(*(grid[k] for k in keys)):
        for seed in range(seeds) if seeds else [None]:
            p = dict(zip(keys, values)) | ({} if seed is None else {"seed": seed})
            runs.append((run_name(p), p))
    return runs


def _target_id(target) -> str:
    return target if isinstance(target, str) else f"{target.__module__}:{target.__qualname__}"


def _validate(target, grid: dict, seeds, overrides: dict, max_runs: int) -> None:
    if seeds is not None and (isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1):
        raise SweepError(f"--seeds {seeds!r} must be a positive integer")
    for key, values in grid.items():
        if not values:
            raise SweepError(f"--grid {key!r} has no values")
    _check_size(grid, seeds, max_runs)
    for key, values in grid.items():
        if len({_text(v) for v in values}) < len(values):  # names would collide
            raise SweepError(f"--grid {key!r} repeats a value: {values!r}")
    both = set(grid) & set(overrides)
    if seeds:
        both |= {"seed"} & (set(grid) | set(overrides))
    if both:
        raise SweepError(f"parameter(s) {', '.join(sorted(both))} set twice (--grid, --set, --seeds)")
    if isinstance(target, str):
        sc = registry.get(target)
        if seeds and "seed" not in sc.defaults:
            raise SweepError(f"scenario {target!r} has no 'seed' parameter, so --seeds does not apply")
        sc.params({**overrides, **{k: v[0] for k, v in grid.items()}})
        for k, values in grid.items():  # every swept value is checked before any run
            for v in values[1:]:
                sc.params({**overrides, k: v})
    elif not callable(target):
        raise SweepError(f"target {target!r} is neither a scenario name nor a function")


# ------------------------------------------------------------------------ one run
def flatten(metrics, prefix: str = "") -> dict[str, float]:
    """Nested metrics -> ``{"a.b[1]": float}`` (the top-level ``variants`` level dropped; non-numbers left out)."""
    out = {}
    if isinstance(metrics, dict):
        for k, v in metrics.items():
            name = "" if (not prefix and k == "variants") else f"{prefix}.{k}" if prefix else str(k)
            out.update(flatten(v, name))
    elif isinstance(metrics, (list, tuple, np.ndarray)):
        for i, v in enumerate(metrics, start=1):
            out.update(flatten(v, f"{prefix}[{i}]"))
    elif isinstance(metrics, (int, float, np.integer, np.floating)):
        out[prefix or "value"] = float(metrics)
    return out


def run_one(target, params: dict, keep_results: bool = False, backend: str = "auto") -> dict:
    """Run ``target`` with ``params``: ``{"metrics", "seconds"[, "results"]}`` or ``{"error", "seconds"}``.
    ``backend`` is :func:`~diagrams.engine.simulate`'s (the C backend's libraries are cached on disk
    and shared by the workers: a sweep over parameter values builds once).

    This is what a worker executes; any exception is caught and returned as ``"Type: message"``.
    """
    t0 = time.perf_counter()
    try:
        results = None
        if isinstance(target, str):
            sc = registry.get(target)
            p = sc.params(params)
            results = {v: simulate(d, **sim, backend=backend) for v, (d, sim) in sc.variants(p).items()}
            metrics = sc.metrics(p, results) if sc.metrics else {}
        else:
            metrics = target(dict(params))
        out = {"metrics": flatten(metrics)}
        if keep_results and results is not None:
            out["results"] = results
    except Exception as exc:  # noqa: BLE001 - a failed run is recorded, the sweep goes on
        out = {"error": f"{type(exc).__name__}: {exc}"}
    out["seconds"] = time.perf_counter() - t0
    return out


def _worker_address():
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):  # not in a worker
        return None


def run_timed(target, params: dict, keep_results: bool, backend: str, timeout: float) -> dict:
    """:func:`run_one` in a thread of this process, waited for at most ``timeout`` seconds; past
    that, the failed run's record with ``"timed_out": True`` and ``"worker"``, this worker's address
    (the caller restarts it: a thread cannot be stopped)."""
    answer = {}
    t0 = time.perf_counter()
    run = threading.Thread(target=lambda: answer.update(run_one(target, params, keep_results, backend)),
                           name="sweep-run", daemon=True)
    run.start()
    run.join(timeout)
    if answer:
        return answer
    return {"error": f"RunTimeout: the run took longer than the run timeout of {timeout:g} s; stopped",
            "seconds": time.perf_counter() - t0, "timed_out": True, "worker": _worker_address()}


# ------------------------------------------------------------------------ files
def _normal(obj):
    """``obj`` as it reads back from a sweep file (tuples as lists, numpy as plain numbers)."""
    return jsonfiles.loads(jsonfiles.dumps({"v": registry.jsonable(obj)}))["v"]


def _manifest(target, grid, seeds, overrides) -> dict:
    return _normal({"target": _target_id(target), "grid": grid, "seeds": seeds, "overrides": overrides})


def read_manifest(out_dir, max_runs: int = MAX_RUNS) -> dict:
    """``out_dir/sweep.json``'s manifest, checked (at most ``max_runs`` runs); SweepError naming the
    file if it is damaged."""
    path = Path(out_dir) / "sweep.json"
    try:
        man = jsonfiles.read_json(path, _MANIFEST_BYTES)
    except jsonfiles.JsonFileError as exc:
        raise SweepError(f"{exc}; it names the sweep in {path.parent}: mend it or use another folder") from None
    seeds = man.get("seeds")
    if not ({"target", "grid", "seeds", "overrides"} <= set(man) and isinstance(man["target"], str)
            and isinstance(man["grid"], dict) and all(isinstance(v, list) and v for v in man["grid"].values())
            and (seeds is None or (type(seeds) is int and seeds >= 1)) and isinstance(man["overrides"], dict)):
        raise SweepError(f"{path}: not a sweep manifest (target, grid of value lists, seeds, overrides)")
    try:
        _check_size(man["grid"], seeds, max_runs)
    except SweepError as exc:
        raise SweepError(f"{path}: {exc}") from None
    return man


def read_run(path: Path, name: str, params: dict) -> dict:
    """The record in run file ``path`` of run ``name`` with ``params``, or JsonFileError naming the
    file: cut short, not strict JSON, or not this run's record (``name``, ``params``, ``seconds``, and
    ``metrics`` (numbers) or ``error`` (text))."""
    rec = jsonfiles.read_json(path, _RUN_BYTES)
    metrics, seconds = rec.get("metrics"), rec.get("seconds")
    why = ("not this run's name" if rec.get("name") != name else
           "not this run's parameters" if jsonfiles.dumps({"v": rec.get("params")}) != jsonfiles.dumps(
               {"v": _normal(params)}) else
           "no time in seconds" if not (type(seconds) in (int, float) and seconds >= 0) else
           "neither metrics nor an error" if ("metrics" in rec) == ("error" in rec) else
           "an error that is not text" if "error" in rec and not isinstance(rec["error"], str) else
           "metrics that are not numbers" if "metrics" in rec and not (
               isinstance(metrics, dict) and all(type(v) in (int, float) for v in metrics.values())) else None)
    if why:
        raise jsonfiles.JsonFileError(path, f"not a run record of {name} ({why})")
    return rec


def _set_aside(path: Path) -> Path:
    """Move a damaged file to ``<name>.damaged-<n>``, the first ``n`` free; return where."""
    n = 1
    while (aside := path.with_name(f"{path.name}.damaged-{n}")).exists():
        n += 1
    os.replace(path, aside)
    return aside


def _done(out: Path, runs) -> set:
    """The runs whose file holds their record; a damaged one is moved aside (a SweepWarning names it)."""
    done = set()
    for name, params in runs:
        path = out / "runs" / f"{name}.json"
        if not path.exists():
            continue
        try:
            read_run(path, name, params)
        except jsonfiles.JsonFileError as exc:
            aside = _set_aside(path)
            warnings.warn(f"{exc}: damaged; moved aside to {aside.name} and run again", SweepWarning, stacklevel=3)
            continue
        done.add(name)
    return done


def _check_folder(out: Path, manifest: dict, max_runs: int) -> bool:
    """True if ``out`` already holds this sweep; refuse another sweep or a non-sweep folder."""
    path = out / "sweep.json"
    if path.exists():
        old = read_manifest(out, max_runs)
        diff = [k for k in manifest
                if old.get(k) != manifest[k] or (k == "grid" and list(old[k]) != list(manifest[k]))]
        if diff:
            raise SweepError(f"{out} holds a different sweep ("
                             + "; ".join(f"{k}: {json.dumps(old.get(k))} there, {json.dumps(manifest[k])} here"
                                         for k in diff) + "); use another folder")
        return True
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise SweepError(f"{out} exists and is not a sweep folder (no sweep.json)")
    return False


def _save(out: Path, name: str, params: dict, rec: dict) -> dict:
    if "results" in rec:
        folder = out / "results" / name
        folder.mkdir(parents=True, exist_ok=True)
        for variant, res in rec.pop("results").items():
            with jsonfiles.atomic_path(folder / f"{_SAFE.sub('_', variant)}.csv") as tmp:
                res.to_csv(tmp)
    rec = {"name": name, "params": registry.jsonable(params), **rec}
    jsonfiles.write_atomic(out / "runs" / f"{name}.json", jsonfiles.dumps(rec))
    return rec


@contextlib.contextmanager
def _connect(client, scheduler, workers, timeout):
    if client is not None:
        yield client
        return
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=timeout)
        except Exception as exc:  # noqa: BLE001 - name the address whatever went wrong
            raise SweepError(f"cannot connect to the Dask scheduler at {scheduler!r}: {exc}") from None
        with client:
            yield client
        return
    # no dashboard; the scheduler's remaining HTTP routes (health, metrics) on a free port, not 8787
    with LocalCluster(n_workers=workers or os.cpu_count(), processes=True, threads_per_worker=1,
                      dashboard_address=None, scheduler_kwargs={"dashboard_address": ":0"},
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        yield client


# ------------------------------------------------------------------------ the sweep
def sweep(target, out_dir, grid: dict | None = None, seeds: int | None = None, overrides: dict | None = None, *,
          scheduler: str | None = None, client=None, workers: int | None = None, save_results: bool = False,
          progress: bool = False, callback=None, connect_timeout: float = CONNECT_TIMEOUT,
          backend: str = "auto", max_runs: int = MAX_RUNS, run_timeout: float | None = None) -> dict:
    """Run the sweep into ``out_dir`` (see the module docstring); return ``{"runs", "executed",
    "skipped", "failed", "lost", "files"}`` (run names; ``lost``: runs whose worker failed, no
    file written, retried by the next call; ``files``: the summary's paths).

    ``callback(name, record)`` is called after each run's file is written (an exception it
    raises, e.g. KeyboardInterrupt, cancels the remaining runs and propagates).
    Everything is validated, and the cluster reached, before ``out_dir`` is created; a sweep of
    more than ``max_runs`` runs (:data:`MAX_RUNS`) is refused before it is planned. ``run_timeout``:
    seconds after which a run is stopped and recorded as failed (see the module docstring).
    """
    grid, overrides, out = dict(grid or {}), dict(overrides or {}), Path(out_dir)
    _validate(target, grid, seeds, overrides, max_runs)
    if run_timeout is not None and not (type(run_timeout) in (int, float) and 0 < run_timeout < math.inf):
        raise SweepError(f"--run-timeout {run_timeout!r} must be a positive number of seconds")
    _check_cluster(scheduler, client, workers)
    runs = plan(grid, seeds)
    manifest = _manifest(target, grid, seeds, overrides)
    resumed = _check_folder(out, manifest, max_runs)
    done = _done(out, runs) if resumed else set()
    todo = [(n, p) for n, p in runs if n not in done]
    executed, lost = [], []
    if todo:
        with _connect(client, scheduler, workers, connect_timeout) as c:
            (out / "runs").mkdir(parents=True, exist_ok=True)
            if not resumed:
                jsonfiles.write_atomic(out / "sweep.json", jsonfiles.dumps(manifest))
            executed, lost = _execute(c, target, out, todo, overrides, save_results, progress, callback,
                                      len(runs), len(done), backend, run_timeout)
    files = summarize(out, max_runs)
    failed = [n for n, p in runs if (out / "runs" / f"{n}.json").exists()
              and "error" in read_run(out / "runs" / f"{n}.json", n, p)]
    return {"runs": [n for n, _ in runs], "executed": executed, "skipped": [n for n, _ in runs if n in done],
            "failed": failed, "lost": lost, "files": files}


def _restart(client, worker) -> None:
    """Restart the worker left with a hung run (its nanny kills the process); say so where it cannot."""
    failed = None
    try:
        status = client.restart_workers([worker], raise_for_error=False) if worker else {None: "unknown worker"}
        failed = next((f"{v}" for v in status.values() if v != "OK"), None)
    except Exception as exc:  # noqa: BLE001 - whatever the cluster says, the sweep goes on
        failed = f"{type(exc).__name__}: {exc}"
    if failed:
        warnings.warn(f"the worker {worker} with a hung run could not be restarted ({' '.join(failed.split())}); "
                      "it is abandoned with the run in a thread", SweepWarning, stacklevel=4)


def _execute(client, target, out, todo, overrides, save_results, progress, callback, total, skipped, backend,
             run_timeout=None):
    from distributed import as_completed
    from tqdm import tqdm

    def submit(p):
        if run_timeout is None:
            return client.submit(run_one, target, {**overrides, **p}, save_results, backend, pure=False)
        return client.submit(run_timed, target, {**overrides, **p}, save_results, backend, run_timeout, pure=False)

    futures = {submit(p): (n, p) for n, p in todo}
    executed, lost = [], []
    bar = tqdm(total=total, initial=skipped, unit="run", file=sys.stderr, disable=not progress,
               desc=_target_id(target))
    try:
        for fut in as_completed(futures):
            name, params = futures[fut]
            if fut.status != "finished":
                lost.append(name)
                why = fut.exception() if fut.status == "error" else fut.status
                print(f"warning: run {name} lost ({why!r}); the next call retries it", file=sys.stderr)
            else:
                answer = fut.result()
                worker = answer.pop("worker", None)
                rec = _save(out, name, params, answer)
                if answer.get("timed_out"):
                    _restart(client, worker)
                executed.append(name)
                bar.update(1)
                if callback:
                    callback(name, rec)
            fut.release()
    finally:
        bar.close()
        client.cancel([f for f in futures if not f.done()])
    return executed, lost


# ------------------------------------------------------------------------ summary
def summarize(out_dir, max_runs: int = MAX_RUNS) -> list[Path]:
    """Write ``summary.csv``, ``summary.md`` and ``summary.png`` from ``sweep.json`` and ``runs/*.json``
    (a manifest of more than ``max_runs`` runs refused)."""
    out = Path(out_dir)
    if not (out / "sweep.json").exists():
        raise SweepError(f"{out} is not a sweep folder (no sweep.json)")
    man = read_manifest(out, max_runs)
    keys = list(man["grid"])
    points, indices, failed, missing, ok = {}, {}, [], [], 0
    for name, params in plan(man["grid"], man["seeds"]):
        raw = [params[k] for k in keys]
        g = points.setdefault(tuple(map(_text, raw)), {"raw": raw, "values": {}, "failed": 0})
        path = out / "runs" / f"{name}.json"
        try:
            rec = read_run(path, name, params) if path.exists() else None
        except jsonfiles.JsonFileError as exc:
            raise SweepError(f"{exc}: damaged; run the same sweep again to redo it (the damaged file is "
                             "moved aside)") from None
        if rec is None:
            missing.append(name)
        elif "error" in rec:
            failed.append((name, rec["error"]))
            g["failed"] += 1
        else:
            ok += 1
            for index, v in rec["metrics"].items():
                indices.setdefault(index, None)
                g["values"].setdefault(index, []).append(v)
    rows = []
    for point, g in points.items():
        for index in indices if g["values"] else [""]:  # one row for a point without any successful run
            v = np.asarray(g["values"].get(index, []), dtype=float)
            with np.errstate(invalid="ignore", over="ignore"):  # a NaN or infinite run: its statistics say so
                stats = dict(mean=v.mean(), std=v.std(ddof=1) if v.size > 1 else None, min=v.min(), max=v.max()
                             ) if v.size else dict.fromkeys(("mean", "std", "min", "max"))
            rows.append(dict(point=point, raw=g["raw"], index=index, n=v.size, failed=g["failed"], **stats))
    stat_keys = ("mean", "std", "min", "max")
    header = keys + ["index", "n", "failed", *stat_keys]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([*r["point"], r["index"], r["n"], r["failed"],
                    *("" if r[k] is None else repr(float(r[k])) for k in stat_keys)])
    paths = [out / "summary.csv", out / "summary.md", out / "summary.png"]
    jsonfiles.write_atomic(paths[0], buf.getvalue())
    md = [f"# Sweep of {man['target']}", "",
          f"{ok + len(failed) + len(missing)} runs: {ok} done, {len(failed)} failed, {len(missing)} missing. "
          f"Grid: {json.dumps(man['grid'])}; seeds: {man['seeds']}; overrides: {json.dumps(man['overrides'])}.",
          "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    md += ["| " + " | ".join([*map(_md, r["point"]), r["index"], str(r["n"]), str(r["failed"]),
                              *("" if r[k] is None else f"{r[k]:.4g}" for k in stat_keys)]) + " |" for r in rows]
    if failed:
        md += ["", "## Failed runs", "", "| run | error |", "|---|---|"] + [f"| {n} | {_md(e)} |" for n, e in failed]
    if missing:
        md += ["", f"Missing runs (not run yet): {', '.join(missing)}."]
    jsonfiles.write_atomic(paths[1], "\n".join(md) + "\n")
    with np.errstate(invalid="ignore", over="ignore"):
        _figure(rows, keys, list(indices), paths[2])
    return paths


def _md(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def _figure(rows, keys, indices, path: Path) -> None:
    """One panel per index: the mean against the first grid key (one line per value of the
    other keys), min-max as error bars, +-1 std as a band."""
    from ..plots import figure, save

    n = max(1, len(indices))
    cols = min(4, n)
    fig, axes = figure(math.ceil(n / cols), cols, size=(3.2 * cols, 2.4 * math.ceil(n / cols)))
    ticks = list(dict.fromkeys(r["point"][0] for r in rows)) if keys else ["all runs"]
    numeric = bool(keys) and all(type(r["raw"][0]) in (int, float) for r in rows)
    for ax, index in zip(axes.flat, indices):
        series = {}
        for r in rows:
            if r["index"] == index and r["n"]:
                x = r["raw"][0] if numeric else ticks.index(r["point"][0]) if keys else 0
                label = ", ".join(f"{k}={p}" for k, p in zip(keys[1:], r["point"][1:]))
                series.setdefault(label, []).append((x, r["mean"], r["std"] or 0.0, r["min"], r["max"]))
        for label, pts in series.items():
            x, mean, std, lo, hi = (np.array(c, dtype=float) for c in zip(*sorted(pts)))
            spread = np.maximum([mean - lo, hi - mean], 0.0)  # the mean can round past min or max
            bars = ax.errorbar(x, mean, yerr=spread, fmt="o-", ms=3, lw=1, capsize=3,
                               label=label or None)
            ax.fill_between(x, mean - std, mean + std, alpha=0.2, color=bars[0].get_color())
        ax.set_title(index, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
        if not numeric:
            ax.set_xticks(range(len(ticks)), ticks)
        if keys:
            ax.set_xlabel(keys[0], fontsize=7)
        if len(series) > 1:
            ax.legend(fontsize=6)
    for ax in list(axes.flat)[len(indices):]:
        ax.set_visible(False)
    save(fig, path)
