"""Chapter 3: distributed formation of N robots on a communication graph.

* :mod:`.topology`    the leader-follower communication graph (Lemma 3.2, Fig. 3.1);
* :mod:`.laws`        SOCA, DSMC, ADFOFTSMC as pure numpy functions (3.12)-(3.30);
* :mod:`.signals`     the robot-major layout of network signals;
* :mod:`.robots`      N dynamic robots (3.2)-(3.4), the input transformation (3.8), double integrators (3.9);
* :mod:`.leader`      the leader's motion (section 3.4);
* :mod:`.controller`  the distributed controller as one sampled block.
"""

from .controller import CONTROLLERS, FormationController
from .leader import Leader
from .robots import DoubleIntegrators, DynamicRobots, InputTransformation
from .topology import CommunicationGraph

__all__ = ["CONTROLLERS", "FormationController", "Leader", "DoubleIntegrators", "DynamicRobots",
           "InputTransformation", "CommunicationGraph"]
