"""The Modelica Reference FMUs in this master and in FMPy: ``python -m diagrams.bench.reference_fmus``.

One row per model, FMI version and interface (:mod:`.reference_cases` says how each is run and against what):
the reference, this master's largest deviation from it and whether that is within the case's tolerance, and
FMPy's ``simulate_fmu`` of the same case beside it against the same reference (for model exchange, whose
reference is FMPy's CVODE at rtol 1e-10, FMPy at its default tolerance). Values of integer, Boolean, string
and binary variables count as deviations where they differ at all ("n values differ"). The FMUs are built
first, or taken from the cache (:mod:`.reference_build`).
"""

from __future__ import annotations

import argparse
import time
import warnings

__all__ = ["rows", "print_table"]


def _fmt(found, seconds, judge: bool = True, lacks=()) -> str:
    """``pass 1.3e-07 (0.31 s)``: the verdict (``judge``), the largest deviation, the values that differ, the
    columns not recorded at all (``lacks``), the wall time."""
    bad = len(found.mismatches) + len(found.missing)
    dev = f"{found.deviation:.2g}" if found.deviation else "0"
    verdict = ("pass " if found.passed else "FAIL ") if judge else ""
    return (f"{verdict}{dev}{f', {bad} values differ' if bad else ''}"
            f"{', records no ' + ', '.join(lacks) if lacks else ''} ({seconds:.2f} s)")


def _timed(fn, *args, **kw):
    t0 = time.perf_counter()
    try:
        return fn(*args, **kw), time.perf_counter() - t0, None
    except Exception as exc:  # noqa: BLE001 - a case that cannot run is a row of the table
        return None, time.perf_counter() - t0, " ".join(str(exc).split())[:240]


def _row(case) -> list[tuple]:
    """``[(case, variant, reference, master, fmpy, note)]`` of one case."""
    from fmus import FmuBlock

    from . import reference_cases as rc

    if case.interface == "se":
        _, _, refused = _timed(FmuBlock, case.path, interface="se")
        _, _, fmpy = _timed(rc.run_fmpy, case)
        return [(case, "", "-", f"refused: {refused}", f"refused: {fmpy}" if fmpy else "runs", "")]
    t0, t_end, dt, note = rc.experiment(case)
    rtol, atol, why = rc.tolerance(case)
    outs = [v.name for v in case.md.modelVariables if v.causality == "output"]
    variants = [("", True)] if case.model != "Feedthrough" else [("no inputs", False), ("_in.csv", True)]
    out = []
    for variant, inputs in variants:
        res, t_master, err = _timed(rc.run_master, case, inputs=inputs)
        if case.model == "Feedthrough" and inputs:
            what, ref_of = "the inputs (model.c)", lambda times: rc.feedthrough_expected(case, times)
        elif case.interface == "cs":
            ref, what = rc.reference_csv(case)
            if ref is None:
                ref, what = rc.fmpy_table(rc.run_fmpy(case, inputs=inputs), t0, dt), "FMPy CS"
            ref_of = lambda times, ref=ref: ref  # noqa: E731
        else:
            ref = rc.fmpy_table(rc.run_fmpy(case, inputs=inputs), t0, dt, t_end)
            what, ref_of = f"FMPy CVODE {rc.FMPY_RTOL:g}", lambda times, ref=ref: ref  # noqa: E731
        master = f"error: {err}" if err else _fmt(
            rc.compare(rc.result_table(res, outs), ref_of(res.time), rtol, atol), t_master)
        if what == "FMPy CS":
            fmpy = "(the reference)"
        else:
            rec, t_fmpy, ferr = _timed(rc.run_fmpy, case, inputs=inputs, rtol=None if case.interface == "me"
                                       else rc.FMPY_RTOL)
            me = case.interface == "me"
            if ferr:
                fmpy = f"error: {ferr}"
            else:  # (model exchange: its last row before an event that ends the run left out, as in the reference)
                table = rc.fmpy_table(rec, t0, dt, t_end if me else None)
                ref = ref_of(table.time)
                lacks = [n for n in ref.columns if n not in table.columns]  # FMPy records no String, Binary
                found = rc.compare(table, ref, rtol, atol, [n for n in ref.columns if n in table.columns])
                fmpy = _fmt(found, t_fmpy, not (me and what.startswith("FMPy")), lacks)
        out.append((case, variant, what, master, fmpy, "; ".join(n for n in (note, why) if n)))
    return out


def rows(models=None) -> tuple[list[tuple], object]:
    """Every row of the table (``models``: only those), and the build (reference_build.Built)."""
    from . import reference_build as rb
    from . import reference_cases as rc

    built = rb.build()
    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # FMPy's "missing input" notes and the like
        for case in rc.cases(built):
            if models is None or case.model in models:
                out += _row(case)
    return out, built


def print_table(models=None) -> bool:
    """Print the table; True if every case of this master passed (or was refused as it should be)."""
    table, built = rows(models)
    print(f"Reference FMUs ({built.sources}), {'built' if built.fresh else 'from the cache; built'} in "
          f"{built.seconds:.1f} s with {built.cmake}: {built.folder}")
    print("master: this project's diagrams.simulate with fmus.FmuBlock; FMPy: fmpy.simulate_fmu on the same case "
          "(model exchange: at its default tolerance); each against the reference: pass/FAIL, max |deviation| "
          "(wall time)")
    head = ("model", "FMI", "if", "inputs", "reference", "master", "FMPy simulate_fmu")
    lines = [(c.model, c.version, c.interface, v, ref, m, f) for c, v, ref, m, f, _ in table]
    widths = [max(len(str(r[i])) for r in [head] + lines) for i in range(len(head))]
    print("| " + " | ".join(h.ljust(w) for h, w in zip(head, widths)) + " |")
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in lines:
        print("| " + " | ".join(str(x).ljust(w) for x, w in zip(r, widths)) + " |")
    notes = sorted({f"{c.model}: {n}" for c, _, _, _, _, n in table if n})
    for n in notes:
        print(f"  - {n}")
    return all(m.startswith(("pass", "refused")) for _, _, _, m, _, _ in table)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m diagrams.bench.reference_fmus", description=__doc__.split("\n")[0])
    parser.add_argument("models", nargs="*", help="only these models (default: all)")
    args = parser.parse_args(argv)
    from .reference_build import BuildError, Unavailable

    try:
        ok = print_table(args.models or None)
    except (Unavailable, BuildError) as exc:
        print(f"reference_fmus: {exc}")
        return 2
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
