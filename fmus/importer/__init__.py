"""Import any FMI 2.0 or 3.0 FMU as a block: :class:`FmuBlock`.

Modules: :mod:`.block` (the block: what both interfaces share), :mod:`.model_exchange` and
:mod:`.co_simulation` (each interface's part, the class ``FmuBlock(...)`` makes), :mod:`.jacobians` and
:mod:`.checks` (its Jacobians, its checks in ``check_block``), :mod:`.instance` with :mod:`.fmi2` and :mod:`.fmi3` (one interface to
the FMI calls of either version), :mod:`.variables` (values, sizes, ports), :mod:`.binding` (FMPy's classes,
optional functions bound lazily, the FMU's log), :mod:`.archive` (reading and unpacking the file).
"""

from .archive import FmuError
from .block import FmuBlock
from .co_simulation import CoSimulationFmu
from .model_exchange import ModelExchangeFmu

__all__ = ["FmuBlock", "FmuError", "ModelExchangeFmu", "CoSimulationFmu"]
