"""The cases of the Reference FMUs: a model, an FMI version and an interface, run in this master and in FMPy's
``simulate_fmu``, each compared with what others wrote.

* **Co-simulation** at the model's default step (its ``DefaultExperiment``'s ``stepSize``; where it gives
  none, the spacing of the reference CSV) from its start to its stop time, against ``<Model>_out.csv`` (the
  Reference FMUs' own result), at the CSV's times, the values after an event where it lists a time twice.
  Where the CSV is not the model's (its columns name none of the model's variables: ``Roberts_out.csv``
  holds BouncingBall's ``h, v``) the reference is FMPy's co-simulation of the same case.
* **Model exchange** against FMPy's ``simulate_fmu`` of the same case with CVODE at relative tolerance
  1e-10 (:data:`FMPY_RTOL`), at FMPy's logged points (after the event where it logs a time twice); this
  master integrates with SciPy's DOP853 (Radau for the stiff Roberts) at the same tolerance.
* **Inputs**: ``<Model>_in.csv`` where the model has one, driven by a native table source
  (:class:`blocks.FromArray`, of the input's type), held between rows for discrete variables (integers,
  Booleans, strings, discrete reals) and linear for continuous reals, as FMPy's ``Input`` and the
  Reference FMUs' ``fmusim`` apply them; every other input at its start value. Feedthrough's CSVs
  disagree: its ``_out.csv`` lists every output at its start value, the run *without* ``_in.csv``
  (its model copies each input to its output, ``Feedthrough/model.c``), so its co-simulation and model
  exchange are each checked both ways: without inputs against ``_out.csv``, and with ``_in.csv``
  against the inputs themselves (:func:`feedthrough_expected`).
* **Scheduled execution** (Clocks, FMI 3.0): refused by :class:`fmus.FmuBlock`, a case of its own.

A case's horizon is the default experiment's, but where it is out of reach (:data:`HORIZON`: Roberts runs
to 1e8 s; its co-simulation steps 1e-6 s internally) it is shortened, and said. Values of integer,
Boolean, enumeration, string and binary variables are compared exactly; reals with ``rtol``/``atol``
(:data:`TOLERANCE`).
"""

from __future__ import annotations

import contextlib
import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["Case", "Table", "Comparison", "cases", "experiment", "reference_csv", "input_table", "run_master",
           "run_fmpy", "compare", "feedthrough_expected", "start_value", "result_table", "fmpy_table", "tolerance",
           "TOLERANCE", "TOLERANCE_CASE", "FMPY_RTOL", "HORIZON"]

FMPY_RTOL = 1e-10  # FMPy's CVODE in the model exchange references
#: (rtol, atol) of the comparison of real values, by interface: co-simulation runs the FMU's own solver as the
#: CSV's maker did; model exchange compares two integrations at a tolerance of 1e-10
TOLERANCE = {"cs": (1e-12, 1e-12), "me": (1e-6, 1e-6)}
#: Cases compared otherwise: (model, interface) -> (rtol, atol, why)
TOLERANCE_CASE = {("Roberts", "cs"): (0.0, 1e-7, "its doStep takes internal Euler steps of 1e-6 s up to the "
                                      "communication point within 1e-5 s (src/cosimulation.c, isClose): a step "
                                      "given as dt (this master) or as a difference of times (FMPy) may take an "
                                      "internal step more, which moves y by less than 1e-7 here")}
#: Horizons shortened from the default experiment: model -> (t_end - t0, step, why)
HORIZON = {"Roberts": (1.0, 0.01, "1 s of its 1e8 s (the co-simulation steps 1e-6 s internally)")}
_FLOATS = {"Real", "Float64", "Float32"}
_KIND = {"cs": "CoSimulation", "me": "ModelExchange"}


@dataclass(frozen=True)
class Case:
    """One model of one FMI version through one interface (``"cs"``, ``"me"``, or ``"se"``: scheduled
    execution); ``path`` the built FMU, ``sources`` the Reference FMUs' source folder."""

    model: str
    version: str
    interface: str
    path: Path
    sources: Path

    @property
    def name(self) -> str:
        return f"{self.model} {self.version} {self.interface}"

    @property
    def md(self):
        from fmpy import read_model_description

        return read_model_description(str(self.path))

    @property
    def folder(self) -> Path:
        return self.sources / self.model


def cases(built) -> list[Case]:
    """Every (model, version, interface) the built FMUs offer (``built``: a reference_build.Built)."""
    from fmpy import read_model_description

    out = []
    for (model, version), path in sorted(built.fmus.items()):
        md = read_model_description(str(path))
        for interface, kind in (("cs", md.coSimulation), ("me", md.modelExchange),
                                ("se", getattr(md, "scheduledExecution", None))):
            if kind is not None:
                out.append(Case(model, version, interface, path, built.sources))
    return out


@dataclass
class Table:
    """A result at some times: ``time`` (n,) and ``columns[name]``: n rows, each a list of the variable's values."""

    time: np.ndarray
    columns: dict = field(default_factory=dict)

    def last_per_time(self) -> "Table":
        """Where a time is listed more than once (an event), its last row only."""
        t = self.time
        keep = np.r_[t[1:] != t[:-1], True] if len(t) else np.zeros(0, bool)
        idx = np.flatnonzero(keep)
        return Table(t[idx], {k: [v[i] for i in idx] for k, v in self.columns.items()})


def _cell(text: str, vtype: str):
    """One CSV cell as the values of a variable of FMI type ``vtype`` (reals may be a space-separated array)."""
    if vtype in _FLOATS:
        return [float(x) for x in text.split()] if text.strip() else []
    if vtype == "Boolean":
        return [x.strip().lower() in ("true", "1") for x in text.split()]
    if vtype == "String":
        return [text]
    if vtype == "Binary":
        return [bytes.fromhex(text.strip())]
    return [int(x) for x in text.split()]  # integers and enumerations: exactly


def _types(md) -> dict:
    return {v.name: v.type for v in md.modelVariables}


def _read_csv(path: Path, types: dict) -> tuple[Table, list[str]]:
    """The CSV's columns that are variables of the model (by ``types``), and the names of the others."""
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], [r for r in rows[1:] if r]
    cols = {name: j for j, name in enumerate(header) if j and name in types}
    table = Table(np.array([float(r[0]) for r in body]),
                  {name: [_cell(r[j], types[name]) for r in body] for name, j in cols.items()})
    return table, [n for n in header[1:] if n not in types]


def reference_csv(case: Case) -> tuple[Table | None, str]:
    """``(<Model>_out.csv as a Table, what it is)``; ``None`` where there is none or it is not the model's."""
    path = case.folder / f"{case.model}_out.csv"
    if not path.is_file():
        return None, f"no {path.name}"
    table, others = _read_csv(path, _types(case.md))
    if not table.columns:
        return None, f"{path.name} is not this model's (its columns {', '.join(others)} name none of its variables)"
    extra = (f" ({len(table.columns)} of its {len(table.columns) + len(others)} columns: the others are not "
             f"FMI {case.version} variables)") if others else ""
    return table.last_per_time(), f"{path.name}{extra}"


def input_table(case: Case) -> Table | None:
    """``<Model>_in.csv``'s columns that are inputs of the model, or None."""
    path = case.folder / f"{case.model}_in.csv"
    if not path.is_file():
        return None
    inputs = {v.name: v.type for v in case.md.modelVariables if v.causality == "input"}
    table, _ = _read_csv(path, inputs)
    return table if table.columns else None


def experiment(case: Case) -> tuple[float, float, float, str]:
    """``(t0, t_end, dt, note)`` of the case (see the module docstring)."""
    de = case.md.defaultExperiment
    t0 = float(de.startTime) if de is not None and de.startTime is not None else 0.0
    if case.model in HORIZON:
        span, dt, why = HORIZON[case.model]
        return t0, t0 + span, dt, f"horizon shortened: {why}"
    t_end = float(de.stopTime) if de is not None and de.stopTime is not None else t0 + 1.0
    if de is not None and de.stepSize is not None:
        return t0, t_end, float(de.stepSize), ""
    ref, _ = reference_csv(case)
    if ref is not None and len(ref.time) > 1:  # its times as written (0.30000000000000004): their mean spacing
        return t0, t_end, float((ref.time[-1] - ref.time[0]) / (len(ref.time) - 1)), "step: the reference CSV's spacing"
    return t0, t_end, (t_end - t0) / 500, "step: (stop - start) / 500"


def tolerance(case: Case) -> tuple[float, float, str]:
    """``(rtol, atol, why)`` of the case's real values (:data:`TOLERANCE`, :data:`TOLERANCE_CASE`)."""
    if (case.model, case.interface) in TOLERANCE_CASE:
        return TOLERANCE_CASE[(case.model, case.interface)]
    return (*TOLERANCE[case.interface], "")


def start_value(var) -> list:
    """A variable's start value as the values its port carries."""
    if var.type == "Binary":
        return [bytes.fromhex(var.start)] if var.start else [b""]
    if var.type == "String":
        return [var.start or ""]
    return _cell(var.start if var.start is not None else "0", var.type)


def run_master(case: Case, inputs: bool = True, solver: str | None = None, rtol: float = FMPY_RTOL,
               **block_options):
    """This master's :class:`~diagrams.results.Result` of the case (``inputs=False``: every input at its
    start value). ``solver`` (model exchange) defaults to DOP853 (Radau for Roberts)."""
    from blocks import FromArray
    from fmus import FmuBlock

    from ..engine.master import simulate
    from ..graph import Diagram

    t0, t_end, dt, _ = experiment(case)
    d = Diagram(case.model)
    blk = d.add("fmu", FmuBlock(case.path, interface=case.interface, **block_options))
    table = input_table(case) if inputs else None
    by_name = {v.name: v for v in case.md.modelVariables}
    for i, port in enumerate(blk.inputs):
        var = by_name[port.name]
        if table is not None and port.name in table.columns:
            rows = table.columns[port.name]
            linear = var.type in _FLOATS and var.variability == "continuous"
            src = FromArray(table.time, rows, interpolation="linear" if linear else "hold", dtype=port.dtype)
        else:
            src = FromArray([t0], [start_value(var)], interpolation="hold", dtype=port.dtype)
        d.add(f"in{i}", src)
        d.connect(f"in{i}.y", f"fmu.{port.name}", check_units=False)
    solver = solver or ("rk4" if case.interface == "cs" else "Radau" if case.model == "Roberts" else "DOP853")
    return simulate(d, t_end, dt, t0=t0, solver=solver, rtol=rtol, atol=rtol * 1e-2)


def run_fmpy(case: Case, inputs: bool = True, rtol: float | None = FMPY_RTOL):
    """FMPy's ``simulate_fmu`` of the case (its structured array); inputs from ``<Model>_in.csv`` (read by
    FMPy's ``read_csv``: as floats). FMPy's notes on inputs it is not given (printed) are not shown."""
    from fmpy import simulate_fmu
    from fmpy.util import read_csv

    t0, t_end, dt, _ = experiment(case)
    path = case.folder / f"{case.model}_in.csv"
    signals = read_csv(str(path)) if inputs and path.is_file() else None
    outputs = [v.name for v in case.md.modelVariables if v.causality == "output"]
    with contextlib.redirect_stdout(io.StringIO()):
        return simulate_fmu(str(case.path), fmi_type=_KIND.get(case.interface), start_time=t0, stop_time=t_end,
                            output_interval=dt, relative_tolerance=rtol, input=signals, output=outputs)


def result_table(result, names) -> Table:
    """The ``fmu.<name>`` signals of a master's result as a Table."""
    return Table(np.asarray(result.time), {n: [list(row) for row in result[f"fmu.{n}"].tolist()] for n in names})


def fmpy_table(rec, t0: float | None = None, dt: float | None = None, t_end: float | None = None) -> Table:
    """FMPy's structured array as a Table: its last row at a time logged twice (after the event); with
    ``t0``/``dt``, its rows on the grid ``t0 + k dt`` only (not those it records at events between); with
    ``t_end``, where FMPy's run ended before ``t_end`` (the FMU ended the simulation at an event), its last row
    left out: FMPy records the values *before* the terminating event there and breaks off."""
    t = np.asarray(rec["time"], dtype=float)
    keep = np.ones(len(t), bool)
    if t0 is not None and dt is not None:
        k = np.round((t - t0) / dt)
        keep &= np.abs(t0 + k * dt - t) <= 1e-9 * np.maximum(1.0, np.abs(t))
    cols = {n: [list(np.atleast_1d(v).ravel().tolist()) for v in rec[n][keep]] for n in rec.dtype.names if n != "time"}
    table = Table(t[keep], cols).last_per_time()
    if t_end is not None and len(table.time) and table.time[-1] < t_end - 1e-9 * max(1.0, abs(t_end)):
        table = Table(table.time[:-1], {n: v[:-1] for n, v in table.columns.items()})
    return table


@dataclass
class Comparison:
    """``deviation``: the largest ``|ours - reference|`` of the reals; ``worst``: where; ``mismatches``: the
    exactly compared values that differ (``name at t: ours != reference``, the first few); ``missing``:
    reference times or columns ``ours`` does not have; ``passed`` within ``rtol``/``atol``."""

    deviation: float
    worst: str
    mismatches: list
    missing: list
    passed: bool
    compared: int

    def __str__(self) -> str:
        bad = "; ".join(self.mismatches[:3] + self.missing[:3])
        return (f"{'passed' if self.passed else 'FAILED'}: max |dev| {self.deviation:.3g}"
                f"{' (' + self.worst + ')' if self.worst else ''}{'; ' + bad if bad else ''}")


def compare(ours: Table, ref: Table, rtol: float, atol: float, names=None) -> Comparison:
    """``ours`` against ``ref`` at ``ref``'s times (each must be one of ``ours``' within 1e-9 s), on the
    columns ``names`` (default: those both have)."""
    names = [n for n in (names or ref.columns) if n in ref.columns]
    missing = [f"no column {n}" for n in names if n not in ours.columns]
    idx = []
    for t in ref.time:
        j = int(np.searchsorted(ours.time, t - 1e-9))
        # the last of ours' rows at that time (the values after an event)
        while j + 1 < len(ours.time) and abs(ours.time[j + 1] - t) <= 1e-9 * max(1.0, abs(t)):
            j += 1
        ok = j < len(ours.time) and abs(ours.time[j] - t) <= 1e-9 * max(1.0, abs(t))
        idx.append(j if ok else None)
        if not ok:
            missing.append(f"no row at t = {t:g}")
    worst, dev, bad, passed, n = "", 0.0, [], not missing, 0
    for name in names:
        if name not in ours.columns:
            continue
        for t, j, rv in zip(ref.time, idx, ref.columns[name]):
            if j is None:
                continue
            ov = ours.columns[name][j]
            if len(ov) != len(rv):
                bad.append(f"{name} at t = {t:g}: {len(ov)} values, reference {len(rv)}")
                continue
            for a, b in zip(ov, rv):
                n += 1
                if isinstance(b, float) and not isinstance(a, (str, bytes)):
                    d = abs(float(a) - b)
                    if not d <= dev:  # larger, or nan
                        dev, worst = (math.inf if math.isnan(d) else d), f"{name} at t = {t:g}"
                    if not d <= atol + rtol * abs(b):
                        passed = False
                elif type(a) is not type(b) and not (isinstance(a, (int, bool)) and isinstance(b, (int, bool))) \
                        or a != b:
                    bad.append(f"{name} at t = {t:g}: {a!r} != {b!r}")
    return Comparison(dev, worst, bad, missing, passed and not bad, n)


def feedthrough_expected(case: Case, t: np.ndarray) -> Table:
    """What Feedthrough's outputs are at ``t`` with ``Feedthrough_in.csv`` applied (held between rows, the
    values of the last row at or before t) and every other input at its start value: each output equals its
    input (``Feedthrough/model.c``: ``calculateValues``)."""
    table = input_table(case)
    md = case.md
    outs = [v for v in md.modelVariables if v.causality == "output"]
    by_name = {v.name: v for v in md.modelVariables}
    cols = {}
    for out in outs:
        src = by_name[out.name.replace("_output", "_input")]
        if table is not None and src.name in table.columns:
            rows = table.columns[src.name]
            at = [int(np.searchsorted(table.time, tk + 1e-9 * max(1.0, abs(tk)), side="right")) - 1 for tk in t]
            cols[out.name] = [rows[max(0, i)] for i in at]
        else:
            cols[out.name] = [start_value(src) for _ in t]
    return Table(np.asarray(t, dtype=float), cols)
