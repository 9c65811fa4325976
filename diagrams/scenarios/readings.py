"""The open readings of the thesis' tables, swept and scored against the thesis' own figures.

Several values the thesis' simulations need are not in its text (the fuzzy sets' range and
peaks, the run length, the sample time, ...). For each table this module declares them: a
:class:`Reading` has its alternatives, the previous default, the reason for the range, and
which alternatives are *unsound* (inconsistent with the text or the physics) and why.
:data:`TABLES` maps the table's scenario name to its :class:`TableReadings`.

``readings(name, out_dir, grid_size="full")`` runs every combination of the alternatives
(``grid_size="small"``: the previous defaults and the chosen reading only) on the sweep engine
(:func:`~.sweep.sweep`, resumable: the same call again runs only the missing combinations),
each combination one run of the scenario, and scores each run (:func:`score`):

* per column of the table (``IAE.x_e``, ``ISE``, ...) how many of the thesis' ranking claims
  hold: every ordered pair of variants in that column (Table 2.2: 6 per column, 36 in all;
  Table 4.1: DPSM < DSM, 5 in all), and whether the thesis' best variant is ours;
* the distance to the thesis' numbers: the mean over the table's cells of |ln(ours / thesis)|
  (0 = the same figures; ln 2 = a factor 2 on average).

The rule (docs/thesis/readings.md, "The rule"): sound first (every value consistent with
the text and the physics), then the most ranking claims held, then the smallest distance,
within :data:`TIE` of the smallest the one changing the fewest previous defaults. :func:`choose`
applies it; ``readings.csv``, ``readings.md``, ``readings.png`` (ranking agreement and distance
over the swept values) and ``readings.json`` (the scored combinations and the choice, which
``python -m diagrams reproduce --readings DIR`` puts into REPORT.md) are written beside the
sweep's own files (``sweep.json``, ``runs/``, ``summary.*``).

The scenarios have no named parameter sets: the previous defaults are the overrides
:func:`previous_overrides` gives (``--set`` values), tested as such.
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from . import jsonfiles, registry

__all__ = ["Reading", "TableReadings", "TABLES", "ReadingsError", "table", "combinations", "score", "evaluate",
           "readings", "summarize_readings", "choose", "previous_overrides", "chosen_overrides", "GRID_SIZES",
           "unreproduced", "summary_markdown", "is_sound"]

GRID_SIZES = ("small", "full")


class ReadingsError(ValueError):
    """An unknown table, a bad grid size, or a folder without a readings sweep."""


@dataclass(frozen=True)
class Reading:
    """One value the text leaves open: its alternatives (``values``), the previous default
    (``previous``), why the range (``reason``), the alternatives inconsistent with the text or the
    physics with why (``unsound``), and ``overrides(value, params) -> scenario overrides``."""

    name: str
    values: tuple
    previous: Any
    reason: str
    overrides: Callable[[Any, dict], dict]
    unsound: dict = field(default_factory=dict)


@dataclass(frozen=True)
class TableReadings:
    """A table's scenario, its swept readings, the open values it does not sweep (with why), the
    chosen reading, the columns left out of the distance (with why)."""

    scenario: str
    title: str
    readings: tuple
    chosen: dict
    fixed: dict = field(default_factory=dict)
    distance_excludes: dict = field(default_factory=dict)

    def reading(self, name: str) -> Reading:
        return next(r for r in self.readings if r.name == name)

    @property
    def previous(self) -> dict:
        return {r.name: r.previous for r in self.readings}


def _label(values: dict) -> str:
    return ",".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in values.items())


# --------------------------------------------------------------------------- the declarations
_CH2 = TableReadings(
    scenario="thesis.ch2.comparison",
    title="Table 2.2 (ISM / ISMC / FISM / FFOISM, IAE and ITAE of x_e, y_e, theta_e)",
    readings=(
        Reading("fuzzy_peak", (1.0, 2.0, 3.0), 1.0,
                "the fuzzy output peak c_B as a multiple of the constant K (Table 2.1 names the sets, "
                "not their centres); 2.4.4 schedules the gain to lower it near S = 0 and raise it for "
                "large |S|, and 2.5.2 credits the fuzzy gain with better tracking than ISM's constant K",
                lambda v, p: {"fuzzy_peak": [v * k for k in p["K"]]},
                unsound={1.0: "c_B = K: the scheduled gain never exceeds the constant K, so it never "
                              "raises the gain (FISM/FFOISM cannot out-switch ISM by construction)"}),
        Reading("fuzzy_s_max", (0.1, 0.5, 1.0), 0.1,
                "the input sets' range (Figure 2.3 has no numbers in the text): from a tenth of to "
                "about |S(0)| = |e_c(0)| of this run (about 1)",
                lambda v, p: {"fuzzy_s_max": [v, v]}),
    ),
    chosen={"fuzzy_peak": 2.0, "fuzzy_s_max": 0.1},
    fixed={"follower_U0": "at rest (not given); a first pass with the follower moving at the leader's "
                          "v = w = 1 gave the same claims (22 of 36) at the previous defaults and distance "
                          "1.099 against 1.107: not swept, for the sweep's cost",
           "t_end": "20 s (not given): x_e and y_e settle within a few seconds, so the run length only "
                    "weighs theta_e's slow tail (lambda = 0.05); not swept, for the sweep's cost",
           "K": "diag(10, 2) = diag(k1, k2), 'for both control laws' as printed beside (2.15) and (2.31)",
           "boundary_layer": "1: ISMC is printed k tanh(S_j(t))",
           "disturbance": "tau_d through B_bar as the model (2.4) has it; (2.30) is its acceleration form",
           "lam, alpha, k1..k3, d": "printed (lambda = 0.05, alpha = 0.2)"},
)

_CH4 = TableReadings(
    scenario="thesis.ch4.comparison",
    title="Table 4.1 (DSM / DPSM, MSE, ISE, ITSE, IAE, ITAE of E_f)",
    readings=(
        Reading("Ts", (0.02, 0.05, 0.1), 0.05,
                "the sample time is not given; the reaching law needs 1 - q_s Ts > 0, Ts < 0.167 s",
                lambda v, p: {"Ts": v}),
        Reading("equivalent", ("hold", "deadbeat"), "hold",
                "(4.23) is garbled: S(k+1) = S(k) ('hold') or S(k+1) = 0 ('deadbeat')",
                lambda v, p: {"equivalent": v}),
        Reading("limits", ("dpsm", "both", "none"), "dpsm",
                "where the limits (4.27) apply: to the DPSM's commands (u_d + u_c), to both laws' "
                "(the DSM's clipped), or to neither",
                lambda v, p: {"dpsm_limits": v in ("dpsm", "both"), "dsm_limits": v == "both"},
                unsound={"both": "the text gives (4.27) 'for the PDSM control' and credits DPSM alone "
                                 "with commands that 'respect the physical input limits' (Figure 4.7)",
                         "none": "the text's DPSM respects (4.27)"}),
        Reading("t_end", (8.0, 50.0), 50.0,
                "the run length is not given: one lap of (4.29) (50 s), or the 7.7 s that Table 4.1's "
                "MSE/ISE ratio implies (MSE = ISE/T)",
                lambda v, p: {"t_end": v}),
    ),
    chosen={"Ts": 0.1, "equivalent": "hold", "limits": "dpsm", "t_end": 50.0},
    fixed={"circle speed": "(4.29)'s 2 pi/50 rad/s: the text's v = w = 1 needs 1.9 m/s of a follower "
                           "limited to 0.4 m/s (physics)",
           "discretisation": "Euler (4.13) as printed",
           "gains": "q_s, Q, R, eps, C, Np, Nc as printed"},
    distance_excludes={"MSE": "MSE = ISE/T carries nothing beyond ISE and the run length, which the "
                              "thesis does not give"},
)

TABLES: dict[str, TableReadings] = {t.scenario: t for t in (_CH2, _CH4)}


def table(name: str) -> TableReadings:
    """The declared readings of the table of scenario ``name`` (a :class:`ReadingsError` names the known ones)."""
    if name not in TABLES:
        raise ReadingsError(f"no declared readings for {name!r}; tables with readings: {', '.join(TABLES)}")
    return TABLES[name]


def combinations(name: str, grid_size: str = "full") -> list[dict]:
    """Every combination of the table's alternatives (``full``), or the previous defaults and the chosen reading (``small``)."""
    t = table(name)
    if grid_size not in GRID_SIZES:
        raise ReadingsError(f"grid size {grid_size!r} must be one of {', '.join(GRID_SIZES)}")
    if grid_size == "small":
        return [t.previous] + ([t.chosen] if t.chosen != t.previous else [])
    return [dict(zip([r.name for r in t.readings], vs)) for vs in itertools.product(*(r.values for r in t.readings))]


def _overrides(t: TableReadings, values: dict, fixed: dict) -> dict:
    p = registry.get(t.scenario).params(fixed)
    out = {}
    for r in t.readings:
        out.update(r.overrides(values[r.name], p))
    return {**out, **fixed}  # a fixed override (e.g. a short t_end in a test) wins over a reading


def previous_overrides(name: str) -> dict:
    """The scenario overrides that restore the previous defaults of the table's readings."""
    t = table(name)
    return _overrides(t, t.previous, {})


def chosen_overrides(name: str) -> dict:
    """The scenario values of the chosen reading (the scenario's defaults; a test ties them)."""
    t = table(name)
    return _overrides(t, t.chosen, {})


def is_sound(t: TableReadings, values: dict) -> list[str]:
    """Why ``values`` is unsound (empty if sound)."""
    return [f"{r.name} = {values[r.name]}: {r.unsound[values[r.name]]}" for r in t.readings
            if values[r.name] in r.unsound]


# --------------------------------------------------------------------------- scoring
def _columns(thesis: dict) -> list[tuple[str, str]]:
    first = next(iter(thesis.values()))
    return [(i, c) for i, comps in first.items() for c in comps]


def score(name: str, variants: dict) -> dict:
    """Score a run's ``metrics["variants"]`` against the thesis' table of scenario ``name``.

    Returns ``{"claims_held", "claims", "best_held", "columns", "log_distance", "column"}``:
    ``column[col] = {"held", "claims", "best"}`` per column ``"IAE.x_e"``; ``log_distance`` is the
    mean |ln(ours / thesis)| over the cells of the columns not excluded (infinite for a cell <= 0).
    """
    t, thesis = table(name), registry.get(name).thesis
    names = list(thesis)
    out = {"column": {}, "claims_held": 0, "claims": 0, "best_held": 0, "columns": 0}
    logs = []
    for i, c in _columns(thesis):
        ref = {v: thesis[v][i][c] for v in names}
        ours = {v: variants[v][i][c] for v in names}
        pairs = [(a, b) for a, b in itertools.permutations(names, 2) if ref[a] < ref[b]]
        held = sum(ours[a] < ours[b] for a, b in pairs)
        best = min(names, key=ref.get) == min(names, key=ours.get)
        col = f"{i}.{c}" if c != "E_f" else i
        out["column"][col] = {"held": held, "claims": len(pairs), "best": int(best)}
        out["claims_held"] += held
        out["claims"] += len(pairs)
        out["best_held"] += int(best)
        out["columns"] += 1
        if i not in t.distance_excludes:
            logs += [abs(math.log(ours[v] / ref[v])) if ours[v] > 0 else math.inf for v in names]
    out["log_distance"] = sum(logs) / len(logs)
    return out


def evaluate(params: dict) -> dict:
    """The sweep engine's target: one combination (``params["reading"]``, a label) of table
    ``params["table"]``, the other entries fixed scenario overrides. Returns the run's table
    (``variants``), its score, and ``sound`` (1 or 0)."""
    params = dict(params)
    t = table(params.pop("table"))
    values = _parse(t, params.pop("reading"))
    run = registry.run_scenario(t.scenario, _overrides(t, values, params), figures=False)
    thesis = registry.get(t.scenario).thesis
    variants = {v: {i: {c: run["metrics"]["variants"][v][i][c] for c in comps} for i, comps in idx.items()}
                for v, idx in thesis.items()}
    return {"variants": variants, "score": score(t.scenario, variants), "sound": int(not is_sound(t, values))}


def _parse(t: TableReadings, label: str) -> dict:
    """The reading values of a combination's label (``fuzzy_peak=2,t_end=20``)."""
    values = {}
    for part in label.split(","):
        key, _, text = part.partition("=")
        r = t.reading(key)
        values[key] = next(v for v in r.values if _label({key: v}) == part)
    return values


# --------------------------------------------------------------------------- the sweep
def readings(name: str, out_dir, grid_size: str = "full", overrides: dict | None = None, *,
             workers: int | None = None, scheduler: str | None = None, client=None, progress: bool = False) -> dict:
    """Sweep the table's readings into ``out_dir`` on the sweep engine (resumable), then write the
    readings summary; returns the sweep's answer with ``"files"`` the readings summary's paths,
    ``"choice"`` the chosen combination and ``"seconds"`` the wall time of this call."""
    from .sweep import sweep

    t = table(name)
    combos = combinations(name, grid_size)
    overrides = dict(overrides or {})
    registry.get(t.scenario).params(overrides)  # a bad fixed override is refused before anything runs
    swept = {r.name for r in t.readings} & set(overrides)
    if swept and grid_size == "full":
        raise ReadingsError(f"{', '.join(sorted(swept))} is swept by the readings of {name!r}; "
                            f"it cannot also be set")
    t0 = time.perf_counter()
    out = sweep(evaluate, out_dir, grid={"reading": [_label(c) for c in combos]},
                overrides={"table": name, **overrides}, workers=workers, scheduler=scheduler, client=client,
                progress=progress)
    seconds = time.perf_counter() - t0
    files, choice = summarize_readings(out_dir, seconds=seconds if out["executed"] else None)
    return {**out, "files": files, "choice": choice, "seconds": seconds}


def _records(folder: Path) -> tuple[TableReadings, dict, list[dict]]:
    from .sweep import plan, read_manifest, read_run, run_name

    if not (folder / "sweep.json").exists():
        raise ReadingsError(f"{folder} is not a readings folder (no sweep.json)")
    man = read_manifest(folder)
    if man.get("target") != f"{__name__}:evaluate":
        raise ReadingsError(f"{folder} holds a sweep of {man.get('target')!r}, not a readings sweep")
    if not isinstance(man["overrides"].get("table"), str) or man["overrides"]["table"] not in TABLES:
        raise ReadingsError(f"{folder / 'sweep.json'}: no table of declared readings in its overrides")
    t = table(man["overrides"]["table"])
    recs = []
    for rname, p in plan(man["grid"], man["seeds"]):
        path = folder / "runs" / f"{run_name(p)}.json"
        try:
            rec = read_run(path, rname, p) if path.exists() else None
            values = _parse(t, p.get("reading"))
        except (ValueError, StopIteration, KeyError, AttributeError) as exc:  # JsonFileError names the file
            where = exc if isinstance(exc, jsonfiles.JsonFileError) else \
                f"{folder / 'sweep.json'}: {p.get('reading')!r} is not a combination of {t.scenario}'s readings"
            raise ReadingsError(f"{where}; run the same readings command again to redo it") from None
        recs.append({"label": p["reading"], "values": values, "record": rec})
    return t, man, recs


#: Distances within this of the smallest count as a tie (5 % on the figures on average): a change
#: of default must buy a visible step towards the thesis' figures.
TIE = 0.05


def choose(rows: list[dict]) -> dict | None:
    """The rule: among the sound rows, most claims held, then the smallest distance; among those
    within :data:`TIE` of it, the one changing the fewest previous defaults (``changed``), then the closest."""
    ok = [r for r in rows if r["sound"] and r.get("claims_held") is not None]
    if not ok:
        return None
    most = max(r["claims_held"] for r in ok)
    ok = [r for r in ok if r["claims_held"] == most]
    near = min(r["log_distance"] for r in ok) + TIE
    return min((r for r in ok if r["log_distance"] <= near),
               key=lambda r: (r.get("changed", 0 if r["previous"] else 1), r["log_distance"]))


def summarize_readings(out_dir, seconds: float | None = None) -> tuple[list[Path], dict | None]:
    """Write ``readings.csv``, ``readings.md``, ``readings.png`` and ``readings.json`` from the run
    files alone; return their paths and the chosen row."""
    folder = Path(out_dir)
    t, man, recs = _records(folder)
    rows = []
    for rc in recs:
        rec = rc["record"] or {}
        m = rec.get("metrics", {})
        why = is_sound(t, rc["values"])
        row = {"label": rc["label"], **rc["values"], "sound": not why, "unsound_because": "; ".join(why),
               "previous": rc["values"] == t.previous, "declared_choice": rc["values"] == t.chosen,
               "changed": sum(rc["values"][k] != v for k, v in t.previous.items()),
               "seconds": rec.get("seconds"), "error": rec.get("error"),
               "claims_held": m.get("score.claims_held"), "claims": m.get("score.claims"),
               "best_held": m.get("score.best_held"), "columns": m.get("score.columns"),
               "log_distance": m.get("score.log_distance"),
               "column": {k[len("score.column."):-len(".held")]: v for k, v in m.items()
                          if k.startswith("score.column.") and k.endswith(".held")},
               "figures": {k: v for k, v in m.items() if not k.startswith(("score.", "sound"))}}
        rows.append(row)
    choice = choose(rows)
    try:
        old = jsonfiles.read_json(folder / "readings.json", 64 << 20)
    except jsonfiles.JsonFileError:  # absent or damaged: it is written again below
        old = {}
    info = {"table": t.scenario, "title": t.title, "overrides": {k: v for k, v in man["overrides"].items()
                                                                  if k != "table"},
            "readings": [r.name for r in t.readings], "previous": t.previous, "declared_choice": t.chosen,
            "choice": None if choice is None else choice["label"], "rows": rows,
            "wall_seconds": seconds if seconds is not None else old.get("wall_seconds"),
            "run_seconds": sum(r["seconds"] or 0.0 for r in rows)}
    paths = [folder / "readings.csv", folder / "readings.md", folder / "readings.png", folder / "readings.json"]
    jsonfiles.write_atomic(paths[0], _csv(t, rows))
    jsonfiles.write_atomic(paths[1], summary_markdown(info))
    _figure(t, rows, choice, paths[2])
    jsonfiles.write_atomic(paths[3], jsonfiles.dumps(registry.jsonable(info)))
    return paths, choice


def _csv(t: TableReadings, rows: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    cols = list(rows[0]["column"]) if rows and rows[0]["column"] else []
    figs = sorted({k for r in rows for k in r["figures"]})
    w.writerow([r.name for r in t.readings] + ["sound", "claims_held", "claims", "best_held", "log_distance"]
               + [f"held.{c}" for c in cols] + figs + ["seconds", "error"])
    for r in rows:
        w.writerow([r[x.name] for x in t.readings] + [int(r["sound"]), r["claims_held"], r["claims"], r["best_held"],
                                                       r["log_distance"]]
                   + [r["column"].get(c) for c in cols] + [r["figures"].get(k) for k in figs]
                   + [r["seconds"], r["error"] or ""])
    return buf.getvalue()


def _n(v, fmt="{:.3g}"):
    return "" if v is None else fmt.format(v)


def summary_markdown(info: dict, heading: str = "#") -> str:
    """The readings summary of ``readings.json``'s ``info`` as markdown (REPORT.md uses it too)."""
    t = table(info["table"])
    rows = info["rows"]
    names = info["readings"]
    cols = next((list(r["column"]) for r in rows if r["column"]), [])
    out = [f"{heading} Readings of {info['title']}", ""]
    done = [r for r in rows if r["claims_held"] is not None]
    wall = info.get("wall_seconds")
    out += [f"{len(rows)} combinations, {len(done)} scored"
            + (f"; wall time {wall:.0f} s" if wall else "") + f" (sum of the runs' times {info['run_seconds']:.0f} s)"
            + (f"; fixed overrides {json.dumps(info['overrides'])}" if info["overrides"] else "") + ".", ""]
    out += ["| " + " | ".join(names + ["sound", "claims held", "best", "distance"] + cols) + " |",
            "|" + "---|" * (len(names) + 4 + len(cols))]
    claims = next((r["claims"] for r in done), None)
    per_col = int(claims // len(cols)) if claims and cols else None
    for r in sorted(rows, key=lambda r: (not r["sound"], -(r["claims_held"] or -1), r["log_distance"] or math.inf)):
        mark = (" **(chosen)**" if r["label"] == info["choice"] else "") + (" (previous)" if r["previous"] else "")
        vals = [f"{r[n]:g}" if isinstance(r[n], float) else str(r[n]) for n in names]
        vals[0] += mark
        out.append("| " + " | ".join(vals + ["yes" if r["sound"] else "no",
                                              f"{_n(r['claims_held'], '{:.0f}')}/{_n(r['claims'], '{:.0f}')}"
                                              if r["claims_held"] is not None else (r["error"] or "not run"),
                                              f"{_n(r['best_held'], '{:.0f}')}/{_n(r['columns'], '{:.0f}')}",
                                              _n(r["log_distance"])]
                                       + [f"{_n(r['column'].get(c), '{:.0f}')}/{per_col}" for c in cols]) + " |")
    out += ["", "Claims: per column every ordered pair of variants in the thesis' table (best: whether the "
            "thesis' best variant is ours). Distance: mean |ln(ours / thesis)| over the cells"
            + (" (" + "; ".join(f"{k} left out: {v}" for k, v in t.distance_excludes.items()) + ")"
               if t.distance_excludes else "") + ".", ""]
    unsound = {f"{r.name} = {v}": why for r in t.readings for v, why in r.unsound.items()}
    if unsound:
        out += ["Unsound alternatives (swept to show what they give, never chosen):", ""]
        out += [f"- {k}: {v}" for k, v in unsound.items()] + [""]
    return "\n".join(out) + "\n"


def _figure(t: TableReadings, rows: list[dict], choice, path: Path) -> None:
    """Per swept reading (columns): claims held (top) and distance (bottom) of every combination
    against the reading's value; filled = sound, hollow = unsound; the chosen one starred."""
    import numpy as np

    from ..plots import figure, save

    n = len(t.readings)
    fig, axes = figure(2, n, size=(3.0 * n, 5.0))
    rng = np.random.default_rng(0)
    for j, r in enumerate(t.readings):
        for row in rows:
            if row["claims_held"] is None:
                continue
            x = r.values.index(row[r.name]) + rng.uniform(-0.15, 0.15)
            style = dict(color="C0" if row["sound"] else "C3", mfc="C0" if row["sound"] else "none", ms=5)
            axes[0, j].plot(x, row["claims_held"], "o", **style)
            axes[1, j].plot(x, min(row["log_distance"], 10.0), "o", **style)
            if choice is not None and row["label"] == choice["label"]:
                axes[0, j].plot(x, row["claims_held"], "k*", ms=12, mfc="none")
                axes[1, j].plot(x, min(row["log_distance"], 10.0), "k*", ms=12, mfc="none")
        for i in (0, 1):
            axes[i, j].set_xticks(range(len(r.values)), [f"{v:g}" if isinstance(v, float) else str(v)
                                                         for v in r.values])
            axes[i, j].set_xlim(-0.5, len(r.values) - 0.5)
            axes[i, j].grid(alpha=0.3)
            axes[i, j].tick_params(labelsize=7)
        axes[1, j].set_xlabel(r.name, fontsize=8)
    claims = next((row["claims"] for row in rows if row["claims"]), None)
    axes[0, 0].set_ylabel(f"ranking claims held (of {claims:.0f})" if claims else "ranking claims held", fontsize=8)
    axes[1, 0].set_ylabel("mean |ln(ours/thesis)|", fontsize=8)
    fig.suptitle(f"{t.title}: blue = sound, red hollow = unsound, star = chosen", fontsize=9)
    save(fig, path)


def _ratio(x: float, y: float) -> float:
    """``x / y`` of two figures >= 0, a zero ``y`` included (1 where both are 0: they are equal)."""
    return x / y if y else 1.0 if x == y else math.inf


def unreproduced(info: dict) -> list[dict]:
    """The thesis' ranking claims (``a < b`` in a column) that no sound scored combination gives,
    each with the sound combination that comes closest (the smallest ours[a] / ours[b])."""
    thesis = registry.get(info["table"]).thesis
    sound = [r for r in info["rows"] if r["sound"] and r["claims_held"] is not None]
    out = []
    for i, c in _columns(thesis):
        col = f"{i}.{c}" if c != "E_f" else i
        for a, b in itertools.permutations(thesis, 2):
            if not thesis[a][i][c] < thesis[b][i][c] or not sound:
                continue
            key = lambda r, v: r["figures"][f"{v}.{i}.{c}"]  # noqa: E731
            if any(key(r, a) < key(r, b) for r in sound):
                continue
            best = min(sound, key=lambda r: _ratio(key(r, a), key(r, b)))
            out.append({"column": col, "claim": f"{a} < {b}", "closest": best["label"],
                        "ours": [key(best, a), key(best, b)], "thesis": [thesis[a][i][c], thesis[b][i][c]]})
    return out
