"""Chapter 2: leader-follower formation with fractional/fuzzy integral sliding-mode torque laws.

* :mod:`.formation`     desired posture, tracking error and backstepping (2.6)-(2.15): ``FormationError``;
* :mod:`.sliding`       ISM / ISMC / FISM / FFOISM torque laws (2.20)-(2.31): ``IntegralSlidingTorque``;
* :mod:`.disturbances`  the disturbance torque (2.40) and parametric uncertainty (2.41).
"""

from .disturbances import ParametricUncertainty, SinusoidalTorque
from .formation import FormationError, lyapunov_v1
from .sliding import VARIANTS, IntegralSlidingTorque, nominal_H, torque_law

__all__ = ["ParametricUncertainty", "SinusoidalTorque", "FormationError", "lyapunov_v1", "VARIANTS",
           "IntegralSlidingTorque", "nominal_H", "torque_law"]
