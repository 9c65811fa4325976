"""The scenarios this project ships: name -> (module that registers it, one line).

Read without importing the scenarios (``python -m diagrams list`` stays fast); a scenario's
module is imported when the scenario is first asked for. ``tests/diagrams/scenarios/
test_index.py`` ties this table to what the modules register.
"""

from __future__ import annotations

__all__ = ["INDEX"]

INDEX: dict[str, tuple[str, str]] = {
    "examples.dc_motor": ("diagrams.scenarios.examples.dc_motor",
                          "DC-motor speed loop: discrete PID with voltage limits, anti-windup or not (step response)"),
    "examples.fmu_pid": ("diagrams.scenarios.examples.fmu_pid",
                         "An exported DC-motor FMU driven by a native discrete PID, beside the native plant"),
    "examples.pendulum_lqr": ("diagrams.scenarios.examples.pendulum_lqr",
                              "Inverted pendulum: linearised with diagrams.linearize, LQR from python-control, "
                              "nonlinear run"),
    "examples.pid_msd": ("diagrams.scenarios.examples",
                         "PID position control of a mass-spring-damper (unit step)"),
    "examples.thermostat": ("diagrams.scenarios.examples.thermostat",
                            "Relay thermostat: a relay with hysteresis (a hybrid block) heating a room, "
                            "switchings as events"),
    "thesis.ch2.comparison": ("diagrams.scenarios.thesis.ch2",
                              "Thesis 2.5.2: ISM / ISMC / FISM / FFOISM follower on a circle under (2.40)-(2.41); "
                              "Table 2.2"),
    "thesis.ch2.triangle": ("diagrams.scenarios.thesis.ch2",
                            "Thesis 2.5.1: triangular formation of two FFOISM followers on the sinusoid (2.42)"),
    "thesis.ch3.hexagon": ("diagrams.scenarios.thesis.ch3",
                           "Chapter 3, section 3.4: hexagon formation of 5 followers (Fig. 3.1), SOCA / DSMC / "
                           "ADFOFTSMC"),
    "thesis.ch3.scale": ("diagrams.scenarios.thesis.ch3",
                         "Chapter 3 laws on a ring or random spanning tree of n followers (--set n=200)"),
    "thesis.ch4.comparison": ("diagrams.scenarios.thesis.ch4",
                              "4.4.2: DSM vs DPSM formation on the circle (4.29), Table 4.1"),
    "thesis.ch4.figure_eight": ("diagrams.scenarios.thesis.ch4",
                                "4.4.1: DPSM leader-follower formation on the figure-eight (4.26), limits (4.27)"),
}
