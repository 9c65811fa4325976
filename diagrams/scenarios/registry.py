"""The scenario registry: a named, parametrised set of diagrams with its metrics and figures.

It imports nothing of the scenarios themselves: the shipped ones are listed in :mod:`.index`
(name, module, one line) and their module is imported when one is first asked for;
:func:`register` adds a user's own.

A scenario's parameters live in one dictionary (``Scenario.defaults``) that a
user reads and overrides from Python (``run_scenario(name, overrides)``) or
from the command line (``--set name=value``). Each variant is one diagram and
one :func:`~diagrams.simulate` call.
"""

from __future__ import annotations

import ast
import math
from dataclasses import dataclass, field
from importlib import import_module
from pathlib import Path
from typing import Callable

from .index import INDEX
from .jsonfiles import dumps, write_atomic
from .parameters import Param, ParameterValueError

__all__ = ["Scenario", "register", "get", "names", "describe", "show", "run_scenario", "parse_overrides", "ScenarioError", "jsonable",
           "MAX_STEPS", "MAX_VALUE_CHARS"]


class ScenarioError(ValueError):
    """Unknown scenario or parameter, or a malformed override."""


@dataclass
class Scenario:
    """``build(params) -> {variant: (Diagram, simulate keywords)}``; ``metrics(params, results) -> dict``;
    ``figures(params, results, out_dir) -> [paths]``. ``thesis`` holds the thesis' own numbers in the
    shape of ``metrics``' ``variants``, if any.

    ``defaults`` maps each parameter to its default or to a :class:`~.parameters.Param` (default,
    unit, range, one line); every value given for a parameter is checked against it (its kind is
    the default's). ``check(params) -> None or why`` refuses values that do not go together (a
    horizon longer than another, a sample time below the master step) before anything is built.
    :meth:`variants` builds and refuses a run of more than :data:`MAX_STEPS` master steps."""

    name: str
    description: str
    defaults: dict
    build: Callable
    metrics: Callable | None = None
    figures: Callable | None = None
    thesis: dict = field(default_factory=dict)
    readings: dict = field(default_factory=dict)
    check: Callable | None = None

    def __post_init__(self):
        self.specs = {k: v if isinstance(v, Param) else Param(v) for k, v in self.defaults.items()}
        self.defaults = {k: spec.default for k, spec in self.specs.items()}

    def params(self, overrides: dict | None = None) -> dict:
        p = dict(self.defaults)
        for k, v in (overrides or {}).items():
            if k not in p:
                raise ScenarioError(f"scenario {self.name!r} has no parameter {k!r}; "
                                    f"parameters: {', '.join(sorted(p))}")
            try:
                p[k] = self.specs[k].check(self.name, k, v)
            except ParameterValueError as e:
                raise ScenarioError(str(e)) from None
        why = self.check(p) if self.check else None
        if why:
            raise ScenarioError(f"scenario {self.name!r}: {why}")
        return p

    def variants(self, params: dict) -> dict:
        """``build(params)``, each variant's run checked: at most :data:`MAX_STEPS` master steps."""
        variants = self.build(params)
        for name, (_, sim) in variants.items():
            t0, t_end, dt = sim.get("t0", 0.0), sim.get("t_end"), sim.get("dt")
            if all(isinstance(v, (int, float)) and math.isfinite(v) for v in (t0, t_end, dt)) and dt > 0:
                steps = (t_end - t0) / dt
                if steps > MAX_STEPS:
                    raise ScenarioError(
                        f"scenario {self.name!r}, variant {name!r}: {steps:.4g} master steps (t_end - t0 = "
                        f"{t_end - t0:g} s at dt = {dt:g} s), more than the limit of {MAX_STEPS:.0e}: choose a "
                        "larger dt or a shorter run (or call diagrams.simulate yourself)")
        return variants


#: The most master steps a scenario's run may take (:meth:`Scenario.variants`): hours in C, days in
#: Python; a dt or t_end beyond it is a typing error, refused before anything runs.
MAX_STEPS = 10 ** 9


_REGISTRY: dict[str, Scenario] = {}


def register(scenario: Scenario) -> Scenario:
    if scenario.name in _REGISTRY:
        raise ScenarioError(f"scenario {scenario.name!r} is registered twice")
    _REGISTRY[scenario.name] = scenario
    return scenario


def names() -> list[str]:
    """Every scenario's name: the shipped ones (none imported) and those registered since."""
    return sorted(set(INDEX) | set(_REGISTRY))


def describe(name: str) -> str:
    """A scenario's one line, without importing it where it is a shipped one."""
    return INDEX[name][1] if name in INDEX and name not in _REGISTRY else get(name).description


def get(name: str) -> Scenario:
    if name not in _REGISTRY and name in INDEX:
        import_module(INDEX[name][0])
    if name not in _REGISTRY:
        raise ScenarioError(f"unknown scenario {name!r}; registered: {', '.join(names())}")
    return _REGISTRY[name]


_NON_FINITE = ("nan", "inf", "+inf", "-inf", "infinity", "-infinity")


def show(name: str) -> str:
    """A scenario in words: its line, each parameter (default, unit, what it accepts, one line), its variants."""
    sc = get(name)
    rows = [(k, repr(spec.default), spec.accepts(), spec.doc) for k, spec in sc.specs.items()]
    w = [max(len(r[i]) for r in rows) for i in range(3)]
    lines = [f"{sc.name}: {sc.description}", "", "parameters (--set NAME=VALUE):"]
    lines += [f"  {k:{w[0]}s}  {d:{w[1]}s}  {a:{w[2]}s}  {doc}".rstrip() for k, d, a, doc in rows]
    lines += ["", "variants: " + ", ".join(sc.variants(sc.params()))]
    return "\n".join(lines)


#: The longest ``--set`` value read (a parameter is a number, a word or a short list).
MAX_VALUE_CHARS = 10_000


def parse_overrides(items) -> dict:
    """``["k=2", "mode='fast'", "gains=[1, 2]"]`` -> dict (Python literals; bare words are strings).
    A value longer than :data:`MAX_VALUE_CHARS` or nested too deep to read is refused (ScenarioError)."""
    out = {}
    for item in items or ():
        key, eq, text = item.partition("=")
        if not eq or not key.strip():
            raise ScenarioError(f"--set {item[:80]!r} must be written name=value")
        if len(text) > MAX_VALUE_CHARS:
            raise ScenarioError(f"--set {key.strip()[:80]!r}: the value has {len(text)} characters, more than "
                                f"{MAX_VALUE_CHARS}")
        try:
            value = ast.literal_eval(text.strip())
        except (ValueError, SyntaxError, TypeError):
            value = text.strip()
            if value.lower() in _NON_FINITE:  # typed as numbers, refused as such by the parameter's check
                value = float(value)
        except (RecursionError, MemoryError):
            raise ScenarioError(f"--set {key.strip()[:80]!r}: the value is nested too deep to read") from None
        out[key.strip()] = value
    return out


def run_scenario(name: str, overrides: dict | None = None, out_dir=None, figures: bool = True,
                 progress=None, on_time=None, backend: str = "auto") -> dict:
    """Run every variant; return ``{"params", "results", "metrics"}`` and write files to ``out_dir``.

    ``progress(variant)`` is called when a variant is done, ``on_time(variant, t, t_end)`` as it runs;
    ``backend`` is :func:`~diagrams.engine.simulate`'s.

    Files: ``result.csv`` (or ``result_<variant>.csv`` for several variants),
    ``metrics.json`` (strict JSON, a non-finite number ``null`` and named in ``"non_finite"``:
    :mod:`.jsonfiles`), and the scenario's PNG figures.
    """
    from ..engine import simulate

    sc = get(name)
    params = sc.params(overrides)
    variants = sc.variants(params)
    results = {}
    for vname, (diagram, sim) in variants.items():
        tell = None if on_time is None else (lambda t, t_end, v=vname: on_time(v, t, t_end))
        results[vname] = simulate(diagram, **sim, progress=tell, backend=backend)
        if progress:
            progress(vname)
    metrics = {"scenario": name, "parameters": jsonable(params)}
    if sc.metrics:
        metrics.update(sc.metrics(params, results))
    if sc.thesis:
        metrics["thesis"] = sc.thesis
    if sc.readings:
        metrics["readings"] = sc.readings
    paths = []
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        for vname, res in results.items():
            fname = "result.csv" if len(results) == 1 else f"result_{vname}.csv"
            paths.append(res.to_csv(out / fname))
        write_atomic(out / "metrics.json", dumps(jsonable(metrics), indent=2))  # strict JSON (jsonfiles)
        paths.append(out / "metrics.json")
        if figures and sc.figures:
            paths += sc.figures(params, results, out)
    return {"params": params, "results": results, "metrics": metrics, "files": paths}


def jsonable(obj):
    """``obj`` with numpy arrays and scalars turned into lists and plain numbers (for JSON)."""
    import numpy as np

    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return obj
