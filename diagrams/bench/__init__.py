"""The benchmarks of ``python -m diagrams bench``: each module times one thing against a baseline
run in the same process and prints a table of ratios (machines differ by 2-4x; ratios travel).

* :mod:`.unicycle`    the master (Python and C backends) against hand-written pure-Python and numpy RK4 loops;
* :mod:`.backends`    the C backend against the Python backend on the thesis' scenarios, and build times;
* :mod:`.fractional`  accuracy and cost per step of the fractional operators;
* :mod:`.predictive`  cost per sample of chapter 4's discrete laws;
* :mod:`.formation`   chapter 3's formation of 10 to 1000 robots against a numpy loop;
* :mod:`.fmu_plant`   the unicycle loop with its plant native and as an imported FMU (ME, CS; FMI 2.0, 3.0);
* :mod:`.sweep`       a sweep on dask.distributed against a serial loop (``python -m diagrams.bench.sweep``);
* :mod:`.reference_fmus`  the Modelica Reference FMUs in this master and in FMPy, against their reference
  results (``python -m diagrams.bench.reference_fmus``; built by :mod:`.reference_build`, the cases in
  :mod:`.reference_cases`).
"""

__all__ = ["run"]


def run() -> None:
    """Print every benchmark table but the sweep's (the command line's ``bench``)."""
    from . import backends, fmu_plant, formation, fractional, predictive, unicycle

    for i, mod in enumerate((unicycle, backends, fractional, predictive, formation, fmu_plant)):
        if i:
            print()
        mod.print_table()
