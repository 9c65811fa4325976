"""A co-simulation FMU as a block (:class:`CoSimulationFmu`, made by ``FmuBlock(..., interface="cs")``): a
co-simulation block whose sample time is the communication step; the master calls
:meth:`~CoSimulationFmu.do_step` at each communication point with the inputs held (or extrapolated); where
the FMU can get and set its state, ``get_state``/``set_state`` let the master roll a step back. FMI 3.0
co-simulation runs in its basic mode (no event mode, early return or intermediate update). What it shares
with model exchange is :class:`~.block.FmuBlock`'s, and the rules are said there.
"""

from __future__ import annotations

from ctypes import c_double, c_uint
from math import inf

from blocks.core import BlockError, TerminateSimulation

from .archive import FmuError
from .block import FmuBlock
from .variables import FLOATS

__all__ = ["CoSimulationFmu"]


class CoSimulationFmu(FmuBlock, interface="cs"):
    """``FmuBlock(path, interface="cs", ...)``: see :class:`~.block.FmuBlock` for the parameters."""

    accepts_input_slopes = True  # do_step takes slopes (blocks.core's co-simulation protocol)

    def _declare_interface(self, md, step_size) -> None:
        step = step_size if step_size is not None else (
            md.defaultExperiment.stepSize if md.defaultExperiment and md.defaultExperiment.stepSize else None)
        if step is not None and not float(step) > 0:
            raise BlockError(f"FmuBlock {self.path.name!r}: step_size = {step!r} must be > 0")
        self.sample_time = None if step is None else float(step)  # None: the master's dt
        self.cosim = True

    def compute_outputs(self, t, x, u):
        """The outputs at the FMU's time, the inputs set first where they are given (once they are, the
        initialization ends: see :mod:`.block`)."""
        if self._t_stop != inf:
            self._stopped_at(t)
        else:
            if u is not None and self._in:
                self.t = t
                self._set_inputs(u)
            if self._in_init:  # its outputs are read once initialized
                self._leave_init()
        return self._get_outputs()

    def do_step(self, t, h, u, slopes=None):
        """One communication step from ``t`` to ``t + h``.

        ``slopes`` (one per input port, or ``None``): first derivatives of the inputs
        over the step, given to the FMU with ``SetRealInputDerivatives`` if it can
        interpolate its inputs; otherwise the inputs are held at their mid-step value
        ``u + slope h / 2``, which integrates a linear input exactly.
        """
        if self._t_stop != inf:  # it ended the simulation: it goes no further
            raise TerminateSimulation(self._stop_message)
        self.t = t
        if self._in:
            if slopes is not None and not self.can_interpolate_inputs:
                u = tuple(ui if si is None else [a + 0.5 * h * b for a, b in zip(ui, si)]
                          for ui, si in zip(u, slopes))
            self._set_inputs(u)
            if self._in_init:
                self._leave_init()
            if slopes is not None and self.can_interpolate_inputs:
                self._set_input_derivatives(slopes)
        ended = self._fmi.do_step(t, h)
        if ended is not None:  # its outputs at `ended` are read yet; the next step or later time ends the run
            self._freeze(ended, self._terminate_message(f"in the step from t = {t:g} s, at t = {ended:g} s"))
            self.t = ended
            return
        self.t = t + h

    @property
    def can_interpolate_inputs(self) -> bool:
        return bool(getattr(self.kind, "canInterpolateInputs", False)) and self._fmi_class.input_derivatives

    @property
    def output_derivative_order(self) -> int:
        return int(getattr(self.kind, "maxOutputDerivativeOrder", 0) or 0)

    @property
    def can_vary_step(self) -> bool:
        """The FMU's ``canHandleVariableCommunicationStepSize`` (co-simulation; FMI 2.0 and 3.0)."""
        return bool(getattr(self.kind, "canHandleVariableCommunicationStepSize", False))

    def _set_input_derivatives(self, slopes):
        vrs, ders = [], []
        for (_, vs), s in zip(self.in_ports, slopes):
            if s is not None:
                for j, var in enumerate(vs):
                    if var.type in FLOATS and not var.dimensions:
                        vrs.append(var.valueReference)
                        ders.append(float(s[j]))
        if vrs:
            self._fmi.set_input_derivatives(vrs, ders)

    def output_derivatives(self, port: str) -> list:
        """First time derivatives of an output port of a co-simulation FMU (``maxOutputDerivativeOrder``
        >= 1); zero for its integer and Boolean elements, which are piecewise constant."""
        if self.output_derivative_order < 1:
            raise FmuError(f"FMU {self.path.name!r} does not provide output derivatives "
                           "(maxOutputDerivativeOrder = 0)")
        self._leave_init()
        out = []
        for var in dict(self.out_ports)[port]:
            n = self.size(var)
            if var.type not in FLOATS:
                out.extend([0.0] * n)
                continue
            values, vr = (c_double * n)(), (c_uint * 1)(var.valueReference)
            self._fmi.get_output_derivatives(vr, values, n)
            out.extend(values)
        return out
