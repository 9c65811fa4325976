"""Sweep targets for the sweep tests, at a module's top level so that the workers import them."""

import math
import time


def quick(p):
    """A run of no time: ``value`` = k + seed, and the three non-finite numbers JSON has no word for."""
    return {"value": p.get("k", 1) + (p.get("seed") or 0), "ratio": math.nan, "top": math.inf, "low": -math.inf}


def sleepy(p):
    """Sleeps ``p["sleep"]`` seconds where the seed is in ``p["hang"]``, else returns at once."""
    if p.get("seed") in p.get("hang", ()):
        time.sleep(p["sleep"])
    return {"value": float(p.get("seed") or 0)}
