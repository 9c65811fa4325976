"""Export a `SymbolicSystem` (a plant, a block with equations, a diagram composed into one: see
:func:`.fmu.resolve_model`) as a real FMU (FMI 2.0 or 3.0, Co-Simulation and/or Model Exchange).

The FMU is a source FMU that also carries the binary for this platform:

* ``modelDescription.xml``: UnitDefinitions (SI base units), variables with
  causality/variability/initial/start, parameters as tunable with min/max,
  DefaultExperiment, ModelStructure (outputs, derivatives, initial unknowns with
  their dependencies), and capability flags that say what the C code does;
* ``sources/``: ``model.c``/``model.h`` generated from the system's sympy
  expressions (``sympy.ccode`` after ``cse``: f, g, the exact Jacobian, the
  hit H and F of the discrete part and the parameter checks), the FMI runtime
  ``fmi2.c`` or ``fmi3.c`` (ME: states, derivatives, outputs, the clock's hits as
  time events; CS: fixed-step RK4 whose internal step ``rk4_step`` is a
  parameter, landing exactly on each communication point and each hit; get/set/serialize
  FMU state; directional (and in 3.0 adjoint) derivatives from the exact
  Jacobian; range checks that return an error status and log why), the
  standard FMI headers and, for FMI 3.0, ``buildDescription.xml``;
* ``binaries/<platform>/``: built with FMPy's CMake project
  (``fmpy/c-code/CMakeLists.txt`` configured by ``fmpy.build``).

No Python is involved at run time.  The archive is deterministic: the same
plant and options give the same bytes except ``generationDateAndTime``; the
GUID / instantiationToken is a hash of the content.

Modules: :mod:`.fmu` (the options, the files, the archive), :mod:`.layout` (variables and value
references), :mod:`.names` (FMI's structured variable names), :mod:`.xml_text` (what XML 1.0 can hold),
:mod:`.units`, :mod:`.model_description` (the XML), :mod:`.c_source` (the C, rendered from ``templates/``;
every text in it through :mod:`blocks.symbolic.c_text`), :mod:`.build` (binary and zip), :mod:`.identity`
(token and time stamp).
"""

from .build import FMUBuildError
from .fmu import SUPPORTED_INTERFACES, SUPPORTED_VERSIONS, export_fmu, fmu_files, resolve_model
from .layout import INTERNAL_STEP_NAME
from .units import base_units, derivative_unit

__all__ = ["export_fmu", "fmu_files", "resolve_model", "FMUBuildError", "base_units", "derivative_unit", "SUPPORTED_VERSIONS",
           "SUPPORTED_INTERFACES", "INTERNAL_STEP_NAME"]
