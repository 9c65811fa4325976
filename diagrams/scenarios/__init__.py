"""The application: registered scenarios (:mod:`.registry`), the examples and the thesis' simulations
that register themselves (:mod:`.examples`, :mod:`.thesis`), the report that sets them beside the
thesis (:mod:`.report`), and sweeps over their parameters (:mod:`.sweep`).
"""

from .registry import Scenario, ScenarioError, get, names, parse_overrides, register, run_scenario
from . import examples, thesis  # noqa: E402,F401 - importing registers their scenarios

__all__ = ["Scenario", "ScenarioError", "get", "names", "parse_overrides", "register", "run_scenario"]
