"""FMI 3.0 as :class:`~.instance.Instance`: the sized types, String and Binary, arrays, Configuration Mode for
structural parameters, ``fmi3UpdateDiscreteStates``, ``fmi3DoStep`` with its flags, output derivatives."""

from __future__ import annotations

from ctypes import byref, c_bool, c_char_p, c_double, c_float, c_int8, c_int16, c_int32, c_int64, c_uint8, c_uint16, \
    c_uint32, c_uint64

from .archive import FmuError
from .instance import Instance

__all__ = ["Fmi3"]


class Fmi3(Instance):
    version = "3"
    types = {"Float64": (c_double, "Float64"), "Float32": (c_float, "Float32"), "Int8": (c_int8, "Int8"),
             "UInt8": (c_uint8, "UInt8"), "Int16": (c_int16, "Int16"), "UInt16": (c_uint16, "UInt16"),
             "Int32": (c_int32, "Int32"), "UInt32": (c_uint32, "UInt32"), "Int64": (c_int64, "Int64"),
             "UInt64": (c_uint64, "UInt64"), "Enumeration": (c_int64, "Int64"), "Boolean": (c_bool, "Boolean"),
             "String": (c_char_p, "String"), "Binary": (None, "Binary")}  # Binary: pointers and sizes (variables)
    boolean = c_bool
    fmu_state = "FMUState"
    _derivatives_function = "fmi3GetContinuousStateDerivatives"

    def __init__(self, fmu, check):
        super().__init__(fmu, check)
        self._event_flags = [c_bool() for _ in range(5)] + [c_double()]
        self._step_flags = [c_bool(), c_bool(), c_bool(), c_double()]

    @staticmethod
    def counts(md, size):
        return sum(size(d.variable) for d in md.derivatives), sum(size(e.variable) for e in md.eventIndicators)

    def array_arguments(self, vr, n_vars, values, n_values):
        return vr, n_vars, values, n_values

    def configure(self, set_values):
        self.call("EnterConfigurationMode")
        set_values()
        self.call("ExitConfigurationMode")

    def enter_initialization_mode(self, tolerance, t0):
        self.call("EnterInitializationMode", tolerance is not None, tolerance or 0.0, t0, False, 0.0)

    def update_discrete_states(self):
        f = self._event_flags
        self.call("UpdateDiscreteStates", *[byref(b) for b in f])
        again, term, _, changed, defined, nxt = (b.value for b in f)
        return again, term, bool(changed), defined, nxt

    def do_step(self, t, h):
        """``fmi3DoStep`` in the basic mode FmuBlock instantiates it in (no event mode, no early return): an
        early return is refused (unless the FMU ends the simulation there)."""
        f = self._step_flags
        f[3].value = t + h
        self.call("DoStep", t, h, True, byref(f[0]), byref(f[1]), byref(f[2]), byref(f[3]))
        reached = f[3].value if f[3].value == f[3].value else t + h
        if f[1].value:  # terminateSimulation
            return min(max(reached, t), t + h)
        if f[2].value and reached < t + h - 1e-12 * max(1.0, abs(t + h)):
            raise FmuError(f"FMU {self.fmu.instanceName!r}: fmi3DoStep from t = {t:g} s returned early, at t = "
                           f"{reached:g} s, although early return was not allowed (earlyReturnAllowed = false)")
        return None

    def get_output_derivatives(self, vr, values, n):
        self.call("GetOutputDerivatives", vr, 1, (c_int32 * 1)(1), values, n)

    def directional_derivative(self, *args):
        """(unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity)"""
        self.call("GetDirectionalDerivative", *args)

    def adjoint_derivative(self, *args):
        self.call("GetAdjointDerivative", *args)
