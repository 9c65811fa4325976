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

The scenarios run side by side in ``jobs`` worker processes (``--jobs N``, :mod:`.workers`); the
report is assembled in name order, so its files are the same whatever ``jobs`` is, but for the
wall times.
"""

from __future__ import annotations

import json
import shutil
import time
from pathlib import Path

from . import readings as rd
from . import jsonfiles, registry
from .index import INDEX
from .workers import default_jobs, run_one, run_parallel

__all__ = ["reproduce", "table_markdown", "readings_section"]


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
        if (folder / "readings.json").exists() and _readings_info(folder).get("table") == name:
            return folder
    return None


def _readings_info(folder: Path) -> dict:
    """``folder/readings.json``, or ReadingsError naming it if it is damaged."""
    try:
        return jsonfiles.read_json(folder / "readings.json", 64 << 20)
    except jsonfiles.JsonFileError as exc:
        raise rd.ReadingsError(f"{exc}; run the readings command again to write it") from None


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
             "Rule (docs/thesis/readings.md, \"The rule\"): a reading must be consistent with the text and "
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
    info = _readings_info(folder)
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


def _section(name: str, run: dict, readings_dir, out: Path) -> list[str]:
    """REPORT.md's section of one scenario run (:func:`.workers.run_one`'s answer)."""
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
                runs[name] = run_one(name, out, backend)
                done()
        else:
            runs = run_parallel(todo, out, backend, jobs, done)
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
