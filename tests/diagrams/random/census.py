"""A census of the random-diagram properties: ``python -m tests.diagrams.random.census [-n N] [--seed S]
[property ...]`` draws N diagrams per property (no shrinking), runs each property's check and tallies
the outcomes: passed, rejected (a draw whose dynamics diverged, or that a strategy filtered out) and
failures by kind (the exception and its first line, numbers and names blanked), with the first diagram
of each kind printed as the Python that builds it. Properties: ``backends``, ``solvers``, ``linearize``
(the cheap ones), ``exports``, ``ssp`` (a C build per FMU: slow).

Where ``pytest -m 'not slow'`` under ``HYPOTHESIS_PROFILE=deep`` stops each property at its first
failure and shrinks it, this goes on and counts."""

from __future__ import annotations

import argparse
import collections
import json
import os
import re
import sys
import tempfile
import time
import traceback
import warnings

from hypothesis import Phase, given, settings
from hypothesis.errors import UnsatisfiedAssumption

from tests.diagrams.random.known_defects import KnownDefect

__all__ = ["main", "kind_of"]


def _property(name: str):
    """``(strategies, check)`` of the property ``name``: the ``PROPERTY`` of its test module."""
    import importlib

    return importlib.import_module(f"tests.diagrams.random.test_random_{name}").PROPERTY


def kind_of(exc: BaseException) -> str:
    """The exception's type and the first line of its message, numbers and quoted names blanked."""
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    text = re.sub(r"'[^']*'", "'_'", text)
    text = re.sub(r"[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?", "#", text)
    return f"{type(exc).__name__}: {text[:160]}"


def census(name: str, prop, examples: int, seed: int | None, progress: int = 0) -> dict:
    """``{passed, rejected, failures: {kind: count}, first: {kind: (spec source, traceback tail)}}``."""
    strategies, check = prop
    tally = {"passed": 0, "rejected": 0, "dodged": collections.Counter(), "failures": collections.Counter(),
             "first": {}}

    @settings(max_examples=examples, database=None, deadline=None, phases=[Phase.generate],
              derandomize=seed is None, suppress_health_check=list(__import__("hypothesis").HealthCheck))
    @given(**strategies)
    def one(**drawn):
        try:
            check(**drawn)
        except KnownDefect as known:
            tally["dodged"][known.name] += 1
            raise
        except UnsatisfiedAssumption:
            tally["rejected"] += 1
            raise
        except Exception as exc:  # noqa: BLE001 - tallied
            kind = kind_of(exc)
            tally["failures"][kind] += 1
            if kind not in tally["first"]:
                tb = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__)[-3:])
                tally["first"][kind] = ("\n".join(f"{k} = {v!r}" for k, v in drawn.items()), tb)
                if progress:  # a long run shows each new kind as it comes
                    print(f"\n-- new: {kind}\n{tally['first'][kind][0]}\n{tb}", flush=True)
        else:
            tally["passed"] += 1
        finally:
            done = tally["passed"] + tally["rejected"] + sum(tally["dodged"].values()) + sum(tally["failures"].values())
            if progress and done % progress == 0:
                print(f"   {name}: {done} drawn, {tally['passed']} passed, {sum(tally['dodged'].values())} dodged, "
                      f"{sum(tally['failures'].values())} failed {dict(tally['failures'])}", flush=True)

    run = one if seed is None else __import__("hypothesis").seed(seed)(one)
    run()
    return tally


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("properties", nargs="*", default=["backends", "solvers", "linearize"])
    parser.add_argument("-n", "--examples", type=int, default=200)
    parser.add_argument("--seed", type=int, default=None, help="a random draw from this seed (default: derandomized)")
    parser.add_argument("--json", default=None, help="write the tallies to this file too")
    parser.add_argument("--progress", type=int, default=0, help="print the tallies every this many draws")
    parser.add_argument("--no-dodge", action="store_true", help="check the draws known_defects.py assumes away too")
    args = parser.parse_args(argv)
    if args.no_dodge:
        from tests.diagrams.random import known_defects
        known_defects.ACTIVE = False
    os.environ.setdefault("DIAGRAMS_CACHE", tempfile.mkdtemp(prefix="census-cache-"))
    warnings.simplefilter("ignore")
    out = {}
    for name in args.properties:
        start = time.perf_counter()
        tally = census(name, _property(name), args.examples, args.seed, args.progress)
        seconds = time.perf_counter() - start
        dodged = sum(tally["dodged"].values())
        drawn = tally["passed"] + tally["rejected"] + dodged + sum(tally["failures"].values())
        print(f"\n== {name}: {drawn} drawn in {seconds:.0f} s: {tally['passed']} passed, {tally['rejected']} rejected, "
              f"{dodged} known defects dodged, {sum(tally['failures'].values())} failed", flush=True)
        for kind, count in tally["dodged"].most_common():
            print(f"  {count:6d}  dodged: {kind}")
        for kind, count in tally["failures"].most_common():
            print(f"  {count:6d}  {kind}")
        for kind, (spec, tb) in tally["first"].items():
            print(f"\n-- first of: {kind}\n{spec}\n{tb}")
        out[name] = {"drawn": drawn, "seconds": round(seconds), "passed": tally["passed"],
                     "rejected": tally["rejected"], "dodged": dict(tally["dodged"]),
                     "failures": dict(tally["failures"]),
                     "first": {k: v[0] for k, v in tally["first"].items()}}
        sys.stdout.flush()
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
