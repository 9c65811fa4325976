"""A model-exchange FMU as a block (:class:`ModelExchangeFmu`, made by ``FmuBlock(..., interface="me")``):
a continuous block whose states are the FMU's continuous states, integrated by the master's solver with the
rest of the diagram, and a *hybrid* block: it reports time events, event indicators and step events, and
:meth:`~ModelExchangeFmu.handle_event` runs the standard's event iteration (FMI 2.0 ``fmi2NewDiscreteStates``,
FMI 3.0 ``fmi3UpdateDiscreteStates``). What it shares with co-simulation (the variables, ports, values, the
instance's life, the end of the simulation) is :class:`~.block.FmuBlock`'s, and the rules are said there.
"""

from __future__ import annotations

from ctypes import c_double
from math import inf

from blocks.core import BlockError, TerminateSimulation

from .archive import FmuError
from .block import FmuBlock
from .jacobians import fmu_jacobians

__all__ = ["ModelExchangeFmu"]


class ModelExchangeFmu(FmuBlock, interface="me"):
    """``FmuBlock(path, interface="me", ...)``: see :class:`~.block.FmuBlock` for the parameters."""

    def _declare_interface(self, md, step_size) -> None:
        self.hybrid = True
        self.needs_completed_step = bool(md.modelExchange.needsCompletedIntegratorStep)
        self.n_states, self.n_events = self._fmi_class.counts(md, self.size)

    def _instantiate(self, t0: float):
        super()._instantiate(t0)
        fmi = self._fmi
        self._me_buffers()
        self._forget_point()
        self._d_set = None
        self.next_time = None
        if self._in:  # in initialization mode until the master sets the inputs at t0 (handle_event)
            self._x0 = self._get_states()
            self._t_set, self._x_set, self.needs_initial_event = t0, list(self._x0), True
            return
        self._event_iteration()
        if self._t_stop != inf:  # at the start: the run cannot begin
            raise TerminateSimulation(self._stop_message)
        fmi.enter_continuous_time_mode()
        self._x0 = self._get_states()

    def _me_buffers(self):
        n, m = self.n_states, self.n_events
        self._x = (c_double * max(n, 1))()
        self._dx = (c_double * max(n, 1))()
        self._z = (c_double * max(m, 1))()
        self._f_time, self._f_setx, self._f_dx, self._f_z = self._fmi.continuous_time_functions()

    def initial_state(self):
        if self.fmu is None:
            raise BlockError(f"{self.describe()}: the FMU's initial state is known once it starts")
        return list(self._x0)

    def _get_states(self):
        if not self.n_states:
            return []
        self._fmi.get_continuous_states(self._x, self.n_states)
        return list(self._x)

    def _set_point(self, t, x, u):
        """Time, continuous states and inputs of a model-exchange FMU (each set only if changed; the
        derivatives computed at the point before are then stale). Once the FMU ended the simulation,
        :meth:`_frozen_point` stands in for this method."""
        if self.needs_initial_event and (t != self._t_set or (self.n_states and list(x) != self._x_set)):
            self._initial_event(None)  # leaving t0 (a user's call): with the inputs last set
            if self._t_stop != inf:
                return self._stopped_at(t)
        if t != self._t_set:
            self.t = self._t_set = t
            self._dx_fresh = False
            self._check(self._f_time(self.c, t), "SetTime")
        if self.n_states:
            x = list(x)
            if x != self._x_set:
                self._x_set = x
                self._dx_fresh = False
                self._x[:self.n_states] = x
                self._check(self._f_setx(self.c, self._x, self.n_states), "SetContinuousStates")
        if u is not None and self._in_continuous:
            u = [None if ui is None else list(ui) for ui in u]
            if u != self._u_set:
                self._u_set = None if None in u else u
                self._dx_fresh = False
                self._set_inputs(u, self._in_continuous)

    def _forget_point(self):
        """After an event or a state read the FMU's own values may differ from the last ones set."""
        self._t_set, self._x_set, self._u_set, self._dx_fresh = None, None, None, False

    @property
    def has_events(self) -> bool:
        """Once started: indicators, step or time events, or discrete inputs (set at events)."""
        return bool(super().has_events or self._in_discrete)

    def derivatives(self, t, x, u):
        """dx/dt at ``(t, x, u)`` (zero where the FMU ended the simulation: it goes no further). Still in
        initialization mode, it ends there with the inputs ``u`` (FMI 2.0 has no ``GetDerivatives`` in it); the
        initial event iteration still waits for :meth:`handle_event`."""
        if self._in_init:
            self._set_all_inputs(u)
            self._leave_init()
        self._set_point(t, x, u)
        if not self._dx_fresh:  # GetDerivatives at the point set, unless called there already
            if self._t_stop != inf:
                return [0.0] * self.n_states
            self._check(self._f_dx(self.c, self._dx, self.n_states), "GetDerivatives")
            self._dx_fresh = True
        return list(self._dx[: self.n_states])

    def jacobians(self, t, x, u):
        """``(dfdx, dfdu, dgdx, dgdu, how)`` at ``(t, x, u)`` from the FMU's directional (or adjoint)
        derivatives; None where it offers none (the analyses then take differences): :mod:`.jacobians`."""
        return fmu_jacobians(self, t, x, u)

    def next_event_time(self) -> float | None:
        """The FMU's next time event, if it announced one."""
        return self.next_time

    def event_indicators(self, t, x, u):
        """The FMU's event indicators at ``(t, x, u)`` (their last values where it ended the simulation)."""
        self._set_point(t, x, u)
        if not self.n_events:
            return []
        if self._t_stop == inf:
            self._check(self._f_z(self.c, self._z, self.n_events), "GetEventIndicators")
        return list(self._z[: self.n_events])

    def completed_step(self, t, x, u) -> bool:
        """``CompletedIntegratorStep`` at an accepted step's end; True if the FMU asks for an event. Where it
        ends the simulation instead, its values at ``t`` are those of the step's end."""
        self._set_point(t, x, u)
        if self._t_stop != inf:
            return False
        enter, term = self._fmi.completed_integrator_step()
        if term:
            self._freeze(t, self._terminate_message(f"at t = {t:g} s"))
            return False
        return enter

    def input_event(self, u) -> bool:
        """True if a discrete input differs from the value the FMU has: it is set at an event."""
        return bool(self._in_discrete) and self._discrete_values(u) != self._d_set

    def _discrete_values(self, u):
        return [[u[p][j] for j in range(o, o + n)] for g in self._in_discrete for p, o, n in g.entries]

    def handle_event(self, t, x, u):
        """Event mode at ``t``: discrete inputs set, the event iteration; returns the continuous states after it.
        Where the event iteration ends the simulation, the FMU stays in event mode, read there."""
        self._set_point(t, x, u)
        if self._t_stop != inf:
            return list(x)
        if self.needs_initial_event:
            return self._initial_event(u)
        self._fmi.enter_event_mode()
        if self._in_discrete and u is not None:
            self._d_set = self._discrete_values(u)
            self._set_inputs(u, self._in_discrete)
        changed = self._event_iteration()
        if self._t_stop != inf:
            return list(x)
        self._fmi.enter_continuous_time_mode()
        self._forget_point()
        return self._get_states() if changed or x is None else list(x)

    def _initial_event(self, u):
        """The end of the initialization and the initial event iteration: the inputs ``u`` set in
        initialization mode (all of them; None: those set already), ``ExitInitializationMode``, the event
        iteration; the states after it."""
        self.needs_initial_event = False
        self._set_all_inputs(u)
        self._leave_init()
        self._event_iteration()
        if self._t_stop != inf:
            return list(self._x0)
        self._fmi.enter_continuous_time_mode()
        self._forget_point()
        self._x0 = self._get_states()  # the initial state, once initialized
        return list(self._x0)

    def _set_all_inputs(self, u) -> None:
        """Every input of ``u``, discrete ones too (initialization and event mode take them); None: nothing."""
        if u is not None:
            self._d_set = self._discrete_values(u) if self._in_discrete else None
            self._set_inputs(u)

    def _event_iteration(self) -> bool:
        """New discrete states until the FMU needs no more; records the next time event. Where the FMU ends
        the simulation, it is frozen at the event's time (:meth:`_freeze`)."""
        changed, fmu = False, self.fmu
        for _ in range(1000):
            again, term, states_changed, defined, nxt = self._fmi.update_discrete_states()
            changed |= states_changed
            if term:
                self._freeze(self.t, self._terminate_message(f"at t = {self.t:g} s"))
                return changed
            if not again:
                break
        else:
            raise FmuError(f"FMU {fmu.instanceName!r}: the event iteration at t = {self.t:g} s did not "
                           "converge in 1000 iterations")
        self.next_time = float(nxt) if defined else None
        return changed

    def compute_outputs(self, t, x, u):
        """The outputs at ``t`` after the time, states and inputs are set and the derivatives computed there
        (see :mod:`.block`: an FMU may compute its algebraic variables there only)."""
        self._set_point(t, x, u)
        if not self._dx_fresh and self.n_states and self._t_stop == inf and not self._in_init:
            self._check(self._f_dx(self.c, self._dx, self.n_states), "GetDerivatives")
            self._dx_fresh = True
        return self._get_outputs()
