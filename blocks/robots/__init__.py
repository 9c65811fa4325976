"""The robot domain: the one source of each robot's physics, and what moves a robot.

* :mod:`.models`        the thesis' robots written once as sympy equations (2.2)-(2.5), (3.1)-(3.5);
* :mod:`.unicycle`      a hand-written fast unicycle block, tied to :func:`.models.unicycle` by a test;
* :mod:`.trajectories`  reference poses and velocities (circle, sinusoid, figure eight);
* :mod:`.tracking`      kinematic tracking laws.
"""

from .models import PLANTS, differential_drive, dynamic_robot, unicycle
from .tracking import TrackingLaw
from .trajectories import Circle, FigureEight, ParametricPath, Sinusoid
from .unicycle import Unicycle

__all__ = ["PLANTS", "differential_drive", "dynamic_robot", "unicycle", "TrackingLaw",
           "Circle", "FigureEight", "ParametricPath", "Sinusoid", "Unicycle"]
