"""The application: registered scenarios (:mod:`.registry`), the examples and the thesis' simulations
that register themselves (:mod:`.examples`, :mod:`.thesis`; listed in :mod:`.index` and imported when
first asked for), the report that sets them beside the thesis (:mod:`.report`), and sweeps over
their parameters (:mod:`.sweep`).
"""

from .registry import (Scenario, ScenarioError, describe, get, names, parse_overrides, register, run_scenario,
                       show)

__all__ = ["Scenario", "ScenarioError", "describe", "get", "names", "parse_overrides", "register", "run_scenario", "show"]
