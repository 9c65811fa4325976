"""A running FMU instance as :class:`~fmus.importer.block.FmuBlock` uses it, one interface for FMI 2.0
and 3.0 (subclasses :class:`~.fmi2.Fmi2` and :class:`~.fmi3.Fmi3`, in the manner of FMPy's
``fmi2.py``/``fmi3.py``).

This class holds the calls both versions spell alike, ``fmi<N>`` + the same name and arguments; a
subclass holds what differs: the variable types, the setup and initialisation calls, the event
iteration, ``doStep``, output and input derivatives. Every call's status goes to the block's
``check(status, function)``, which raises with the FMU's log.
"""

from __future__ import annotations

from ctypes import byref, c_bool, c_void_p
from typing import Callable

__all__ = ["Instance"]


class Instance:
    """FMI calls on one instance (``fmu``: the object of :func:`~.binding.load`)."""

    version: str  # "2" or "3"
    #: variable type -> (ctypes type, getter/setter suffix)
    types: dict[str, tuple[type, str]]
    boolean: type = c_bool  # the C type of fmi<N>Boolean
    fmu_state: str  # spelling of "FMU state" in the function names
    #: whether FmuBlock may give it input derivatives (``canInterpolateInputs``)
    input_derivatives = False

    def __init__(self, fmu, check: Callable[[int, str], None]):
        self.fmu, self.c, self.check = fmu, fmu.component, check
        self.functions = fmu._functions

    @staticmethod
    def counts(md, size: Callable) -> tuple[int, int]:
        """(continuous states, event indicators) of a model-exchange FMU; ``size(var)``: values of a variable."""
        raise NotImplementedError

    def call(self, name: str, *args):
        """``fmi<N><name>(instance, *args)``, its status checked."""
        function = f"fmi{self.version}{name}"
        status = self.functions[function](self.c, *args)
        self.check(status, function)
        return status

    def array_arguments(self, vr, n_vars: int, values, n_values: int) -> tuple:
        """The arguments after the instance of a ``Get<Type>``/``Set<Type>`` call."""
        raise NotImplementedError

    # -- life cycle ------------------------------------------------------------------
    def setup_experiment(self, tolerance: float | None, t0: float) -> None:
        """Before the start values are set (FMI 2.0 ``fmi2SetupExperiment``)."""

    def configure(self, set_values: Callable[[], None]) -> None:
        """Run ``set_values`` (structural parameters) in Configuration Mode, where the version has one."""
        set_values()

    def enter_initialization_mode(self, tolerance: float | None, t0: float) -> None:
        raise NotImplementedError

    def exit_initialization_mode(self) -> None:
        self.call("ExitInitializationMode")

    def terminate(self) -> None:
        """FMPy's ``Terminate`` (raises on an error status)."""
        getattr(self.fmu, f"fmi{self.version}Terminate")(self.c)

    def free_instance(self) -> None:
        getattr(self.fmu, f"fmi{self.version}FreeInstance")(self.c)

    # -- model exchange --------------------------------------------------------------
    def continuous_time_functions(self) -> tuple:
        """The raw functions of the integration's inner loop, bound once: (SetTime, SetContinuousStates,
        GetDerivatives, GetEventIndicators)."""
        v, f = self.version, self.functions
        return (f[f"fmi{v}SetTime"], f[f"fmi{v}SetContinuousStates"], f[self._derivatives_function],
                f[f"fmi{v}GetEventIndicators"])

    _derivatives_function: str

    def get_continuous_states(self, x, n: int) -> None:
        self.call("GetContinuousStates", x, n)

    def enter_event_mode(self) -> None:
        self.call("EnterEventMode")

    def enter_continuous_time_mode(self) -> None:
        self.call("EnterContinuousTimeMode")

    def update_discrete_states(self) -> tuple[bool, bool, bool, bool, float]:
        """One step of the event iteration: (again, terminate, continuous states changed,
        next event time defined, next event time)."""
        raise NotImplementedError

    def completed_integrator_step(self) -> tuple[bool, bool]:
        """``CompletedIntegratorStep`` (no state set before): (enter event mode, terminate simulation)."""
        enter, term = self.boolean(), self.boolean()
        self.call("CompletedIntegratorStep", True, byref(enter), byref(term))
        return bool(enter.value), bool(term.value)

    def directional_derivative(self, unknowns, n_unknowns: int, knowns, n_knowns: int, seed, n_seed: int,
                               sensitivity, n_sensitivity: int) -> None:
        """``sensitivity = J seed`` (J: d unknowns / d knowns, value references ``unknowns`` and ``knowns``)."""
        raise NotImplementedError

    # -- co-simulation ---------------------------------------------------------------
    def do_step(self, t: float, h: float) -> float | None:
        """One communication step from ``t`` to ``t + h``; None, or, if the FMU ended the simulation
        (terminateSimulation), the time its values are valid at (its last successful time, in
        ``[t, t + h]``)."""
        raise NotImplementedError

    def set_input_derivatives(self, vrs: list[int], derivatives: list[float]) -> None:
        """First derivatives of real inputs over the next step."""
        raise NotImplementedError(f"FMI {self.version}.0 input derivatives are not supported")

    def get_output_derivatives(self, vr, values, n: int) -> None:
        """First derivatives of the output ``vr`` (a one-element array) into ``values`` (n values)."""
        raise NotImplementedError

    # -- FMU state -------------------------------------------------------------------
    def get_fmu_state(self) -> c_void_p:
        state = c_void_p()
        self.call(f"Get{self.fmu_state}", byref(state))
        return state

    def set_fmu_state(self, state: c_void_p) -> None:
        self.call(f"Set{self.fmu_state}", state)

    def free_fmu_state(self, state: c_void_p) -> None:
        self.call(f"Free{self.fmu_state}", byref(state))
