"""FMI 2.0 as :class:`~.instance.Instance`: Real/Integer/Boolean/String, ``fmi2SetupExperiment``,
``fmi2NewDiscreteStates``, ``fmi2DoStep`` with ``fmi2Discard`` and ``fmi2Terminated``, real input and
output derivatives."""

from __future__ import annotations

from ctypes import byref, c_char_p, c_double, c_int, c_uint

from fmpy.fmi2 import fmi2EventInfo

from .archive import FmuError
from .instance import Instance

__all__ = ["Fmi2"]

_DISCARD, _TERMINATED, _LAST_SUCCESSFUL_TIME = 2, 3, 2  # fmi2Discard; fmi2StatusKind fmi2Terminated, ...Time


class Fmi2(Instance):
    version = "2"
    types = {"Real": (c_double, "Real"), "Integer": (c_int, "Integer"), "Enumeration": (c_int, "Integer"),
             "Boolean": (c_int, "Boolean"), "String": (c_char_p, "String")}
    boolean = c_int
    fmu_state = "FMUstate"
    input_derivatives = True
    _derivatives_function = "fmi2GetDerivatives"

    def __init__(self, fmu, check):
        super().__init__(fmu, check)
        self._info = fmi2EventInfo()

    @staticmethod
    def counts(md, size):
        return md.numberOfContinuousStates, md.numberOfEventIndicators

    def array_arguments(self, vr, n_vars, values, n_values):
        return vr, n_vars, values

    def setup_experiment(self, tolerance, t0):
        self.call("SetupExperiment", tolerance is not None, tolerance or 0.0, t0, False, 0.0)

    def enter_initialization_mode(self, tolerance, t0):
        self.call("EnterInitializationMode")

    def update_discrete_states(self):
        info = self._info
        self.call("NewDiscreteStates", byref(info))
        return (info.newDiscreteStatesNeeded, info.terminateSimulation, bool(info.valuesOfContinuousStatesChanged),
                info.nextEventTimeDefined, info.nextEventTime)

    def do_step(self, t, h):
        status = self.functions["fmi2DoStep"](self.c, t, h, True)
        if status == _DISCARD and self._terminated():  # the FMU may have ended the simulation
            return self._last_successful_time(t, h)
        self.check(status, "fmi2DoStep")
        return None

    def _terminated(self) -> bool:
        """After a discarded step: ``fmi2GetBooleanStatus(fmi2Terminated)``, if the FMU answers."""
        flag = c_int()
        try:
            status = self.functions["fmi2GetBooleanStatus"](self.c, _TERMINATED, byref(flag))
        except FmuError:  # not exported: an optional query
            return False
        return status in (0, 1) and bool(flag.value)

    def _last_successful_time(self, t, h) -> float:
        """``fmi2GetRealStatus(fmi2LastSuccessfulTime)`` in ``[t, t + h]``; ``t + h`` if the FMU does not answer."""
        value = c_double()
        try:
            status = self.functions["fmi2GetRealStatus"](self.c, _LAST_SUCCESSFUL_TIME, byref(value))
        except FmuError:
            return t + h
        return min(max(value.value, t), t + h) if status in (0, 1) and value.value == value.value else t + h

    def set_input_derivatives(self, vrs, derivatives):
        n = len(vrs)
        self.call("SetRealInputDerivatives", (c_uint * n)(*vrs), n, (c_int * n)(*[1] * n),
                  (c_double * n)(*derivatives))

    def get_output_derivatives(self, vr, values, n):
        self.call("GetRealOutputDerivatives", vr, 1, (c_int * 1)(1), values)

    def directional_derivative(self, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity):
        self.call("GetDirectionalDerivative", unknowns, n_unknowns, knowns, n_knowns, seed, sensitivity)
