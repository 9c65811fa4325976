"""Chapter 4: discrete sliding mode (DSM) and discrete predictive sliding mode (DPSM) formation.

* :mod:`.parameters`   section 4.4's gains and sample time, and their checks;
* :mod:`.error_model`  the follower's error model (4.4)-(4.13);
* :mod:`.discretisation` its closed-form Euler / ZOH discretisation (4.13), (Z1)-(Z2);
* :mod:`.dsm`          the reaching law (4.15) and DSM (4.17);
* :mod:`.dpsm`         DPSM (4.18)-(4.25) with input limits (4.27);
* :mod:`.controllers`  both as discrete blocks: ``DSMFormation``, ``DPSMFormation``;
* :mod:`.disturbance`  the kinematic input disturbance (4.28).
"""

from .controllers import DPSMFormation, DSMFormation
from .disturbance import KinematicDisturbance

__all__ = ["DPSMFormation", "DSMFormation", "KinematicDisturbance"]
