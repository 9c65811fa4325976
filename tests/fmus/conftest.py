"""Session fixtures of the FMU tests: ``zoo``, the hand-written zoo FMUs (:mod:`tests.fmus.fmu_zoo`),
{(name, version): path}, built once per session (``exported_fmus`` is in ``tests/conftest.py``).
"""

from __future__ import annotations

import pytest

from tests.fmus import fmu_zoo


@pytest.fixture(scope="session")
def zoo(tmp_path_factory):
    """Every zoo FMU, built once per session: {(name, version): path}."""
    return fmu_zoo.build_all(tmp_path_factory.mktemp("fmu_zoo"))
