"""Session fixtures of the Reference FMU tests: ``reference_fmus``, the Modelica Association's Reference FMUs
built from their sources once per machine (:mod:`diagrams.bench.reference_build`: a cache outside the checkout,
a half-finished or concurrent build never taken as done), skipped with the reason where there are no sources
or no CMake; ``external_fmus``, the folder of FMUs written by other tools (``$EXTERNAL_FMUS``, else
``shared/external-fmus`` beside the checkout or one of its ancestors), skipped where absent.
"""

from __future__ import annotations

import pytest

from diagrams.bench.reference_build import BuildError, Unavailable, build, find_shared


@pytest.fixture(scope="session")
def reference_fmus():
    """The built Reference FMUs: a :class:`~diagrams.bench.reference_build.Built` (``.path(model, version)``)."""
    try:
        return build()
    except Unavailable as exc:
        pytest.skip(str(exc))
    except BuildError as exc:
        pytest.fail(str(exc), pytrace=False)


@pytest.fixture(scope="session")
def external_fmus():
    """The folder of the FMUs other tools exported (test data)."""
    try:
        return find_shared("external-fmus", "EXTERNAL_FMUS", "README.md")
    except Unavailable as exc:
        pytest.skip(str(exc))
