"""Wall time of a Monte-Carlo sweep of ``thesis.ch2.comparison`` (seeds 0..N-1, the four
variants per run): serially in one process, and on a LocalCluster (one single-threaded
worker process per core), with the speed-up and the scheduling overhead per run.

``python -m diagrams.bench.sweep [--runs 100] [--t-end 10] [--workers N]``. The thesis'
20 s runs take about 5 s each here, so ``t_end`` is shortened to 10 s by default (said in
the output). Both ways are checked to give the same metrics, bit for bit.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import tempfile
import time
from pathlib import Path

from ..scenarios.sweep import run_one, sweep

SCENARIO = "thesis.ch2.comparison"


def noop(params: dict) -> dict:
    """A run that does nothing: the sweep machinery's cost alone."""
    return {"x": 0.0}


def _cluster(workers):
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=workers, processes=True, threads_per_worker=1, dashboard_address=None,
                           scheduler_kwargs={"dashboard_address": ":0"}, silence_logs=logging.ERROR)
    return cluster, Client(cluster)


def rows(runs: int = 100, t_end: float = 10.0, workers: int | None = None) -> list[tuple[str, str]]:
    """``[(what, figure)]`` for the table."""
    workers = workers or os.cpu_count()
    over = {"t_end": t_end}
    t0 = time.perf_counter()
    serial = [run_one(SCENARIO, {**over, "seed": s})["metrics"] for s in range(runs)]
    t_serial = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        cluster, client = _cluster(workers)
        t_start = time.perf_counter() - t0
        try:
            t0 = time.perf_counter()
            sweep(SCENARIO, Path(tmp) / "mc", seeds=runs, overrides=over, client=client)
            t_sweep = time.perf_counter() - t0
            recs = [json.loads((Path(tmp) / "mc" / "runs" / f"seed={s}.json").read_text()) for s in range(runs)]
            same = all(rec["metrics"] == m for rec, m in zip(recs, serial))
            on_worker = sum(rec["seconds"] for rec in recs) / runs
            n_noop = 500
            t0 = time.perf_counter()
            sweep(noop, Path(tmp) / "noop", seeds=n_noop, client=client)
            t_noop = time.perf_counter() - t0
        finally:
            client.close()
            cluster.close()
    ideal = t_serial / workers
    return [
        ("scenario", f"{SCENARIO}, {runs} runs (seeds 0..{runs - 1}), t_end = {t_end:g} s"
                     + (" (shortened from the thesis' 20 s)" if t_end < 20 else "")),
        ("serial, one process", f"{t_serial:.1f} s ({t_serial / runs:.2f} s per run)"),
        (f"LocalCluster start-up, {workers} workers", f"{t_start:.1f} s"),
        (f"sweep on the {workers} workers (cluster up)", f"{t_sweep:.1f} s"),
        ("time per run measured on the workers", f"{on_worker:.2f} s"),
        ("speed-up (sweep only / with start-up)",
         f"{t_serial / t_sweep:.2f} x / {t_serial / (t_sweep + t_start):.2f} x"),
        ("overhead per run: (sweep - serial / workers) / runs", f"{1e3 * (t_sweep - ideal) / runs:.0f} ms"),
        (f"no-op sweep, {n_noop} runs: time per run", f"{1e3 * t_noop / n_noop:.1f} ms"),
        ("metrics identical, serial vs workers", "yes" if same else "NO"),
    ]


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(prog="python -m diagrams.bench.sweep", description=__doc__)
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args(argv)
    table = rows(args.runs, args.t_end, args.workers)
    width = max(len(w) for w, _ in table)
    for what, figure in table:
        print(f"{what:{width}s}  {figure}")


if __name__ == "__main__":
    main()
