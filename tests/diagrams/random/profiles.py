"""The hypothesis profiles of the random-diagram properties: ``suite`` (the default: a fixed, derandomized
draw, the same diagrams at every run) and ``deep`` (10,000 fresh diagrams per property), chosen by
``$HYPOTHESIS_PROFILE``. No example database: nothing is written into the repository.

A property takes its settings from :func:`drawn`, which keeps the suite's count per property and gives
the deep profile its own (a test's ``@settings(max_examples=...)`` would override a loaded profile).

The deep run of the cheap properties (each stops at its first failure and shrinks it; hypothesis writes
the failing examples' patches under ``$HYPOTHESIS_STORAGE_DIRECTORY``, out of the repository)::

    HYPOTHESIS_PROFILE=deep HYPOTHESIS_STORAGE_DIRECTORY=/tmp/hypothesis \
        python -m pytest tests/diagrams/random -m "not slow" -p no:cacheprovider

and its census (no shrinking: every failure counted by kind, the first of each printed)::

    python -m tests.diagrams.random.census backends solvers linearize -n 10000 --seed 1 --progress 500
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

__all__ = ["PROFILE", "drawn"]

_COMMON = dict(database=None, deadline=None, print_blob=True,
               suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much])
settings.register_profile("suite", derandomize=True, max_examples=100, **_COMMON)
settings.register_profile("deep", derandomize=False, max_examples=10_000, **_COMMON)

#: The profile in use: ``$HYPOTHESIS_PROFILE`` if it names one of the two, else ``suite``.
PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "suite")
if PROFILE not in ("suite", "deep"):
    PROFILE = "suite"


def drawn(count: int) -> settings:
    """The settings of a property over ``count`` diagrams in the suite (the deep profile's count in ``deep``)."""
    profile = settings.get_profile(PROFILE)
    return settings(profile, max_examples=count if PROFILE == "suite" else profile.max_examples)
