"""A small parameter sweep and a small Monte-Carlo run on dask.distributed.

1. The registered scenario ``examples.pid_msd`` (PID position control of a mass-spring-damper) over
   a 3 x 2 grid of its gains Kp and Kd, with a shorter run (``overrides``). Each run's metrics
   go to ``sweep_gains/runs/<name>.json`` as it completes; ``summary.csv``, ``summary.md`` and
   ``summary.png`` follow. Calling ``sweep`` again with the same arguments runs nothing: every run
   file is there (a missing or damaged one would be run again).
2. A function of your own as the target: ``fn(params) -> metrics``, with ``seeds=`` setting
   ``params["seed"]`` to 0..N-1 (here a random mass for each seed). It must be importable by the
   workers: defined at the top level of a module (or of the script, as here).

Both go to one small cluster of two threads in this process (``Client(processes=False)``), which starts
in a fraction of a second: for six short runs, worker processes would take longer to start (each
imports numpy, SciPy and python-control) than the runs take. Leave ``client=`` out and ``sweep``
starts a ``LocalCluster`` of one worker process per core and closes it; ``scheduler="tcp://HOST:PORT"``
sends the runs to a cluster that is already running.

The same sweep on the command line: ``python -m diagrams sweep examples.pid_msd --out sweep_gains
--grid kp=10,20,40 --grid kd=2,4 --set t_end=4``.

    python examples/small_sweep.py
"""

import csv

import control

import numpy as np
from dask.distributed import Client

from blocks import StateSpace, Step
from diagrams import Diagram, metrics, simulate
from diagrams.scenarios.sweep import summarize, sweep


def settle_with_random_mass(params):
    """A mass-spring-damper's step response with its mass drawn from the seed: a metrics dict."""
    mass = np.random.default_rng(params["seed"]).uniform(0.5, 1.5)
    d = Diagram("msd")
    d.add("force", Step(t_step=0.0, after=1.0, unit="N"))
    d.add("msd", StateSpace(control.tf2ss([1.0], [mass, 0.5, 2.0])))  # m x'' + c x' + k x = F
    d.connect("force.y", "msd.u", check_units=False)
    res = simulate(d, t_end=params.get("t_end", 5.0), dt=1e-3)
    error = 0.5 - res["msd.y"]  # the static gain is 1/k = 0.5 m/N
    return {"mass": mass, "IAE": float(metrics.iae(res.time, error)[0])}


GRID = {"kp": [10.0, 20.0, 40.0], "kd": [2.0, 4.0]}


def main():
    with Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None) as client:
        out = sweep("examples.pid_msd", "sweep_gains", grid=GRID, overrides={"t_end": 4.0}, client=client)
        print(f"executed {len(out['executed'])} runs, failed {len(out['failed'])}; files: "
              + ", ".join(p.name for p in out["files"]))
        with open("sweep_gains/summary.csv", newline="") as f:
            for row in csv.DictReader(f):
                if row["index"] == "PID.overshoot_percent":
                    print(f"  kp = {row['kp']:>5s}, kd = {row['kd']:>4s}: overshoot {float(row['mean']):5.1f} %")
        again = sweep("examples.pid_msd", "sweep_gains", grid=GRID, overrides={"t_end": 4.0}, client=client)
        print(f"the same call again: {len(again['executed'])} executed, {len(again['skipped'])} skipped")
        summarize("sweep_gains")  # rebuilds the summary from the run files alone

        mc = sweep(settle_with_random_mass, "monte_carlo", seeds=8, client=client)
        print(f"Monte-Carlo: {len(mc['executed'])} runs, failed {len(mc['failed'])}; summary in monte_carlo/summary.md")
        with open("monte_carlo/summary.csv", newline="") as f:
            for row in csv.DictReader(f):
                print(f"  {row['index']:5s}: mean {float(row['mean']):.4f}, min {float(row['min']):.4f}, "
                      f"max {float(row['max']):.4f} over {row['n']} runs")
        if out["failed"] or mc["failed"]:
            raise SystemExit("some runs failed: see their files under runs/")


if __name__ == "__main__":
    main()
