"""The names ``python -m fmus export`` knows from this application: the robot plants, the thesis'
controllers and one closed loop per chapter, each as ``module:function`` with one line. The framework
(:mod:`fmus.export.registry`) reads this table through the entry-point group ``fmus.exportables``
(``pyproject.toml``) and imports a function only when it is exported, so listing imports nothing here
but this module.
"""

__all__ = ["EXPORTABLES"]

#: name -> (module:function, one line)
EXPORTABLES = {
    "unicycle": ("blocks.robots.models:unicycle", "kinematic unicycle (2.1)-(2.2), (4.3)"),
    "differential_drive": ("blocks.robots.models:differential_drive",
                           "differential-drive robot, kinematics and dynamics (2.1)-(2.5)"),
    "dynamic_robot": ("blocks.robots.models:dynamic_robot", "chapter 3's dynamic robot (3.2)-(3.4)"),
    "thesis.ch2.ffoism_follower": ("diagrams.scenarios.thesis.exportables:ch2_ffoism_follower",
                                   "FFOISM follower controller: FormationError (2.6)-(2.15) and torque law (2.31), (2.39)"),
    "thesis.ch2.closed_loop": ("diagrams.scenarios.thesis.exportables:ch2_closed_loop",
                               "2.5.2's closed loop with FFOISM: leader, controller, robot, disturbances (2.40)-(2.41)"),
    "thesis.ch3.closed_loop": ("diagrams.scenarios.thesis.exportables:ch3_closed_loop",
                               "3.5's hexagon with ADFOFTSMC (3.18)-(3.25) at 1 ms, five dynamic robots, seeded uncertainty"),
    "thesis.ch4.dsm_controller": ("diagrams.scenarios.thesis.exportables:ch4_dsm_controller",
                                  "discrete sliding-mode formation controller DSM (4.17), T = 0.1 s"),
    "thesis.ch4.closed_loop": ("diagrams.scenarios.thesis.exportables:ch4_closed_loop",
                               "4.4.2's circle with DSM, disturbance (4.28) and the unicycle follower (4.3)"),
}
