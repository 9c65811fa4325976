"""The block contract, in the style of an FMU's model description.

A block declares, before any simulation:

* its input and output :class:`Port` s (name, size, unit, description); each
  output says which inputs it depends on directly (FMI ``dependencies``), which
  drives evaluation order and algebraic-loop detection;
* its parameters, validated when set (:class:`Parameter`);
* its kind of time: continuous states (``n_states`` > 0, :meth:`Block.derivatives`),
  discrete states with a sample time (``sample_time``, :meth:`Block.update`), or a
  co-simulation step (``sample_time`` and :meth:`Block.do_step`);
* as a co-simulation block (``cosim``), what the coupling may ask of it
  (diagrams.engine.cosim), each declared as a class attribute (or a property) that
  the master reads as is, never guessed from the methods:

  - ``accepts_input_slopes``: :meth:`Block.do_step` takes ``slopes``, the inputs'
    first derivatives over the step (FMI ``SetRealInputDerivatives``); the
    coupling gives them with ``extrapolation="linear"``, and only to such a block;
  - ``can_roll_back``: :meth:`Block.get_state`, :meth:`Block.set_state` and
    :meth:`Block.free_state` save and restore its state (FMI
    ``canGetAndSetFMUstate``), which ``cosim_iterations`` > 1 needs;
  - ``output_derivative_order``: up to which order :meth:`Block.output_derivatives`
    gives its outputs' time derivatives (FMI ``maxOutputDerivativeOrder``); from
    1 on, the linear extrapolation of its outputs uses the first.
  - ``can_vary_step``: :meth:`Block.do_step` takes a step ``h`` other than its
    ``sample_time`` (FMI ``canHandleVariableCommunicationStepSize``); a run whose
    end is off the master's grid shortens the last step to end there, and refuses
    a block without it.

Calling convention (what the master relies on; keep it for speed):

* ``u`` is a tuple with one value per input port, in declaration order; each value
  is a sequence of floats of the port's size (list, tuple or 1-D numpy array);
* ``x`` is the block's own state (continuous or discrete) as such a sequence,
  or ``None`` for a stateless block;
* :meth:`Block.compute_outputs` returns a tuple with one value per output port;
  :meth:`Block.derivatives` and :meth:`Block.update` return one sequence of
  ``n_states`` (resp. ``n_dstates``) floats.
* A block without direct feedthrough (no output depends on an input) gets
  ``u = None`` in :meth:`Block.compute_outputs`: its inputs are not known yet.
* Per-output dependencies are a promise the master keeps: a block is evaluated once
  the inputs its outputs depend on are known, and, where one evaluation of it would
  make a false algebraic loop, once per group of outputs that depend on the same
  inputs. An input that none of the outputs evaluated then depends on may not be
  computed yet: it is given as :meth:`Block.input_placeholder` (NaN by default), and
  only the outputs that do not depend on it are taken from that call.
* A block never mutates a value it has returned, nor the ``x``/``u`` it is given.

A block can be exercised alone, with no diagram: :meth:`Block.evaluate`,
:meth:`Block.eval_derivatives` and :meth:`Block.eval_update` take inputs by port
name and return numpy arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Iterable, Sequence

import numpy as np

from .checks import format_value
from .contract import checked_outputs, checked_vector
from .dtypes import is_float, port_type, result_dtype
from .errors import BlockError, ParameterError, TerminateSimulation

__all__ = ["Port", "Parameter", "check_parameter", "Block", "BlockError", "ParameterError", "TerminateSimulation"]


@dataclass(frozen=True)
class Port:
    """One input or output of a block.

    ``unit`` is an SI unit string ("m", "rad/s", "N.m"); ``None`` means the port
    carries whatever it is given (a gain, a sum) and is not unit-checked.
    For outputs, ``depends_on`` names the inputs the output depends on directly
    (direct feedthrough); ``None`` means all of the block's inputs.
    ``dtype`` is what each of its values is (:mod:`blocks.dtypes`): ``"float64"`` (a float, the
    default), a sized integer (an int, exact), ``"bool"``, ``"str"`` or ``"bytes"``.
    """

    name: str
    size: int = 1
    unit: str | None = None
    description: str = ""
    depends_on: tuple[str, ...] | None = None
    dtype: str = "float64"

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name or "/" in self.name:
            raise BlockError(f"port name {self.name!r} must be a non-empty string without '/'")
        if not isinstance(self.size, (int, np.integer)) or self.size < 1:
            raise BlockError(f"port {self.name!r}: size {self.size!r} must be a positive integer")
        if self.dtype != "float64":
            try:
                object.__setattr__(self, "dtype", port_type(self.dtype))
            except ValueError as exc:
                raise BlockError(f"port {self.name!r}: dtype {exc}") from None


class Parameter:
    """A validated block parameter (a descriptor).

    ``Parameter(default, unit="kg", low=0, low_open=True)`` refuses ``m = -1`` with
    a message naming the block, the parameter, the value and the bound. With or
    without bounds a value must be a finite real number (no string, bool, NaN or
    inf) of the declared shape: a scalar by default, ``size=n`` a vector of n,
    ``shape=(p, m)`` an array (``None`` for a free length), ``shape=None`` any
    shape; ``integer=True`` asks for integral values.

    Non-data on purpose: once set, the value lives in the instance's ``__dict__``
    and is read at plain attribute speed (:meth:`Block.__setattr__` checks it).
    """

    def __init__(self, default: Any = None, unit: str | None = None, low: float | None = None,
                 high: float | None = None, low_open: bool = False, high_open: bool = False,
                 doc: str = "", *, size: int | None = None, shape: tuple | None = (),
                 integer: bool = False):
        self.default, self.unit, self.doc = default, unit, doc
        self.low, self.high, self.low_open, self.high_open = low, high, low_open, high_open
        if size is not None:
            if isinstance(size, bool) or not isinstance(size, (int, np.integer)) or size < 1:
                raise BlockError(f"Parameter: size {size!r} must be a positive integer")
            shape = (int(size),)
        self.shape, self.integer = (None if shape is None else tuple(shape)), integer
        self.name = "?"

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, obj, objtype=None):
        # A non-data descriptor: once set, the value lives in the instance's
        # __dict__ and is read at plain attribute speed (hot paths read parameters).
        return self if obj is None else self.default

    def check(self, obj, value):
        """Raise :class:`ParameterError` unless ``value`` is finite, of the declared shape and in range;
        else return it as a float array."""
        return _check_value(obj, self.name, value, self.shape, self.integer, self.unit,
                            self.low, self.high, self.low_open, self.high_open)


def _shape_text(shape) -> str:
    if shape == ():
        return "a scalar"
    return "shape (" + ", ".join("n" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"


def _check_value(obj, name, value, shape, integer, unit, low, high, low_open, high_open) -> np.ndarray:
    """``value`` as a float array after the checks of :meth:`Parameter.check` (the one implementation)."""
    if shape == () and (type(value) is float or (type(value) is int and abs(value) < 2 ** 62)) and _scalar_passes(
            float(value), integer, low, high, low_open, high_open):
        return np.array(float(value))  # the common case (a plain number in range), without numpy checks
    where = f"{obj.describe()}: parameter {name} = {format_value(value)}"
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):  # ragged nested sequences
        raise ParameterError(f"{where} must be {'an integer' if integer else 'a real number'} "
                             f"or an array of them") from None
    if arr.dtype.kind not in "iuf":  # bool, str, object, complex
        kind = "an integer" if integer else "a real number"
        got = type(value).__name__ if arr.ndim == 0 else f"elements of type {arr.dtype}"
        raise ParameterError(f"{where} must be {kind}{' (or an array of them)' if shape != () else ''}, "
                             f"got {got}")
    if shape is not None and (arr.ndim != len(shape)
                              or any(s is not None and s != n for s, n in zip(shape, arr.shape))):
        raise ParameterError(f"{where} must be {_shape_text(shape)}, got shape {arr.shape}")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{where} must be finite")
    if integer and np.any(arr != np.round(arr)):
        raise ParameterError(f"{where} must be an integer")
    unit = f" {unit}" if unit else ""
    if low is not None:
        bad = arr <= low if low_open else arr < low
        if np.any(bad):
            raise ParameterError(f"{where} must be {'>' if low_open else '>='} {low}{unit}")
    if high is not None:
        bad = arr >= high if high_open else arr > high
        if np.any(bad):
            raise ParameterError(f"{where} must be {'<' if high_open else '<='} {high}{unit}")
    return arr


def _scalar_passes(v: float, integer, low, high, low_open, high_open) -> bool:
    """Does the plain number ``v`` pass every check of :func:`_check_value`? (If not, that function
    finds which and says so.)"""
    return (math.isfinite(v) and (not integer or v == math.floor(v))
            and (low is None or (v > low if low_open else v >= low))
            and (high is None or (v < high if high_open else v <= high)))


def check_parameter(block, name: str, value, **spec):
    """``value`` checked as parameter ``name`` of ``block``, before ``__init__`` converts it: against the
    :class:`Parameter` the class declares under ``name``, else against ``Parameter(**spec)`` (a scalar
    by default). Returns a float for a scalar (an int with ``integer=True``), else a float array."""
    declared = getattr(type(block), name, None)
    if isinstance(declared, Parameter):
        if spec:
            raise TypeError(f"check_parameter: {type(block).__name__}.{name} is a declared Parameter; "
                            f"its spec is not given again (got {sorted(spec)})")
        param = declared
    else:
        param = Parameter(**spec)
        param.name = name
    arr = param.check(block, value)
    if arr.ndim == 0:
        return int(arr) if param.integer else float(value)
    return arr


def _ports(spec: Iterable[Port | str]) -> tuple[Port, ...]:
    ports = tuple(p if isinstance(p, Port) else Port(p) for p in spec)
    names = [p.name for p in ports]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise BlockError(f"ports named more than once: {sorted(dup)}")
    return ports


class Block:
    """Base class of every block.

    Subclasses set ``inputs``/``outputs`` (class attributes or, when they depend
    on parameters, in ``__init__`` through :meth:`set_ports`), and override the
    methods of their kind of time.

    Attributes
    ----------
    n_states : int
        Number of continuous states (0 for none).
    n_dstates : int
        Number of discrete states, updated at sample hits.
    sample_time : float or None
        ``None`` for a continuous (or stateless, evaluated at every solver stage)
        block; a positive period for a discrete or co-simulation block, whose
        outputs are computed at its hits and held in between (zero-order hold).
    offset : float
        Time of the first hit is ``t0 + offset``.
    cosim : bool
        True for a block that advances itself with :meth:`do_step`.
    outputs_are_states : bool
        True when the outputs are the continuous states themselves, in order
        (lets the master skip calling :meth:`compute_outputs`).
    hybrid : bool
        True for a continuous block with events (a model-exchange FMU): it has
        ``n_events`` event indicators (:meth:`event_indicators`), may announce a
        time event (:meth:`next_event_time`), may ask for an event after a
        completed step (``needs_completed_step``, :meth:`completed_step`), and
        :meth:`handle_event` returns its states after an event (diagrams.engine.events).
    needs_initial_event : bool
        Hybrid: True once started when the block's initial event waits for its
        inputs at t0 (a model-exchange FMU with inputs): the master calls
        :meth:`handle_event` once at t0, after the sampled blocks' hits there,
        before t0 is logged.
    needs_start : bool
        True when the block computes nothing before :meth:`start` (an FMU, whose
        instance exists from start to stop): analyses at a point (linearize, trim,
        check_block) start it there, and stop it after.
    accepts_input_slopes : bool
        Co-simulation: True when :meth:`do_step` takes ``slopes`` (input derivatives).
    can_roll_back : bool
        Co-simulation: True when :meth:`get_state`/:meth:`set_state`/:meth:`free_state` work.
    output_derivative_order : int
        Co-simulation: the highest order :meth:`output_derivatives` gives (0 for none).
    can_vary_step : bool
        Co-simulation: True when :meth:`do_step` takes a shorter step than ``sample_time``.
    """

    inputs: tuple[Port, ...] = ()
    outputs: tuple[Port, ...] = ()
    n_states: int = 0
    n_dstates: int = 0
    sample_time: float | None = None
    offset: float = 0.0
    cosim: bool = False
    outputs_are_states: bool = False
    hybrid: bool = False
    discrete_inputs: bool = False
    n_events: int = 0
    needs_completed_step: bool = False
    needs_initial_event: bool = False
    needs_start: bool = False
    accepts_input_slopes: bool = False
    can_roll_back: bool = False
    output_derivative_order: int = 0
    can_vary_step: bool = False
    name: str | None = None

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        # Ports declared on the class are checked when the class is defined.
        for attr in ("inputs", "outputs"):
            if attr in cls.__dict__:
                setattr(cls, attr, _ports(cls.__dict__[attr]))
        if "outputs" in cls.__dict__ or "inputs" in cls.__dict__:
            _check_dependencies(cls.__name__, cls.inputs, cls.outputs)

    def __setattr__(self, name, value):
        param = getattr(type(self), name, None)
        if isinstance(param, Parameter):
            param.check(self, value)
        object.__setattr__(self, name, value)

    @classmethod
    def parameters(cls) -> dict[str, Parameter]:
        """The declared parameters of the block class, by name."""
        return {k: v for c in reversed(cls.__mro__) for k, v in vars(c).items() if isinstance(v, Parameter)}

    # -- declaration helpers -------------------------------------------------
    def set_ports(self, inputs: Sequence[Port] | None = None, outputs: Sequence[Port] | None = None):
        """Declare ports that depend on parameters (call from ``__init__``)."""
        if inputs is not None:
            self.inputs = _ports(inputs)
        if outputs is not None:
            self.outputs = _ports(outputs)
        _check_dependencies(self.describe(), self.inputs, self.outputs)

    def describe(self) -> str:
        """``"Gain 'ctrl'"``: the class and, once added to a diagram, the name."""
        return f"{type(self).__name__} {self.name!r}" if self.name else type(self).__name__

    def input_port(self, name: str) -> Port:
        for p in self.inputs:
            if p.name == name:
                return p
        raise BlockError(f"{self.describe()} has no input {name!r}; inputs: {[p.name for p in self.inputs]}")

    def output_port(self, name: str) -> Port:
        for p in self.outputs:
            if p.name == name:
                return p
        raise BlockError(f"{self.describe()} has no output {name!r}; outputs: {[p.name for p in self.outputs]}")

    @property
    def feedthrough(self) -> bool:
        """True if any output depends directly on any input."""
        return any(self.output_dependencies(p.name) for p in self.outputs)

    def output_dependencies(self, output: str) -> tuple[str, ...]:
        """The inputs that ``output`` depends on directly."""
        port = self.output_port(output)
        if port.depends_on is None:
            return tuple(p.name for p in self.inputs)
        return port.depends_on

    # -- the kinds of time (override what applies) ---------------------------
    def initial_state(self) -> Sequence[float]:
        """Continuous (or discrete) state at t0."""
        return np.zeros(self.n_states or self.n_dstates)

    def start(self, t0: float) -> None:
        """Called once by the master before a run (reset internal memory here)."""

    def compute_outputs(self, t: float, x, u: tuple) -> tuple:
        """Values of the output ports at time ``t``."""
        raise NotImplementedError(f"{type(self).__name__} does not define compute_outputs()")

    def input_placeholder(self, port: Port):
        """What :meth:`compute_outputs` is given for input ``port`` while it is not computed yet (the
        outputs taken from that call do not depend on it, see the calling convention): NaN of the
        port's size by default, so that an output that reads it against its declaration shows as NaN.
        A block may give a value it can compute with (its start value), or None if it skips it."""
        return [math.nan] * port.size

    def derivatives(self, t: float, x, u: tuple) -> Sequence[float]:
        """dx/dt of the continuous states."""
        raise NotImplementedError(f"{type(self).__name__} has no continuous states")

    def update(self, t: float, xd, u: tuple) -> Sequence[float]:
        """Discrete state after the sample hit at ``t``."""
        raise NotImplementedError(f"{type(self).__name__} has no discrete states")

    def as_symbolic(self):
        """This block's law as a :class:`~blocks.symbolic.SymbolicBlock` with the same ports and
        values, if it has one (None otherwise): the master's C backend fuses such blocks into
        generated C. A symbolic block returns itself."""
        return None

    def do_step(self, t: float, h: float, u: tuple, slopes=None) -> None:
        """Advance a co-simulation block from ``t`` to ``t + h`` with inputs ``u`` held.

        Only a block that declares ``accepts_input_slopes`` is called with ``slopes``: one
        sequence per input port, the inputs' first time derivatives over the step (the
        inputs are then ``u + slopes (t' - t)``); a block without it is called with ``u`` only.
        """
        raise NotImplementedError(f"{type(self).__name__} is not a co-simulation block")

    def stop(self) -> None:
        """Called once after a run, also when it fails (free resources here)."""

    # -- co-simulation protocol (what the coupling calls, as declared) ------------------
    def get_state(self):
        """With ``can_roll_back``: a snapshot of the block's whole state (and time), for :meth:`set_state`."""
        raise NotImplementedError(f"{type(self).__name__} cannot save its state (can_roll_back is False)")

    def set_state(self, snapshot) -> None:
        """With ``can_roll_back``: roll the block back to a snapshot of :meth:`get_state`."""
        raise NotImplementedError(f"{type(self).__name__} cannot restore its state (can_roll_back is False)")

    def free_state(self, snapshot) -> None:
        """With ``can_roll_back``: release a snapshot of :meth:`get_state` (once it is no longer needed)."""

    def output_derivatives(self, port: str) -> Sequence[float]:
        """With ``output_derivative_order`` >= 1: the first time derivatives of output ``port`` now,
        one per element (after :meth:`do_step`, at the step's end)."""
        raise NotImplementedError(f"{type(self).__name__} gives no output derivatives "
                                  "(output_derivative_order is 0)")

    def time_breaks(self, t0: float, t1: float) -> Sequence[float]:
        """The times in ``(t0, t1)`` where the outputs jump with time alone (a step's time, a pulse's edges):
        an adaptive solver ends a piece of integration at each, so that it never steps over one (its dense
        output across a jump is off by a fraction of the jump). None by default."""
        return ()

    # -- events (hybrid blocks) ----------------------------------------------
    @property
    def has_events(self) -> bool:
        """Once started: can this block have events (indicators, step or time events)?"""
        return bool(self.hybrid and (self.n_events or self.needs_completed_step or self.needs_initial_event
                                     or self.next_event_time() is not None))

    def event_indicators(self, t: float, x, u: tuple) -> Sequence[float]:
        """``n_events`` indicators; an event occurs where one changes domain (> 0 to <= 0 or back)."""
        return ()

    def next_event_time(self) -> float | None:
        """The next time event, if one is announced."""
        return None

    def completed_step(self, t: float, x, u: tuple) -> bool:
        """Called after each accepted integrator step; True asks for an event at ``t``."""
        return False

    def input_event(self, u: tuple) -> bool:
        """With ``discrete_inputs``: True if inputs ``u`` (sampled at a communication point) need an
        event to be taken in (a model-exchange FMU's discrete inputs)."""
        return False

    def handle_event(self, t: float, x, u: tuple) -> Sequence[float]:
        """An event at ``t``: update the discrete state, return the continuous states after it."""
        return x

    # -- exercising a block alone --------------------------------------------
    def _inputs_tuple(self, u: dict) -> tuple:
        unknown = set(u) - {p.name for p in self.inputs}
        if unknown:
            raise BlockError(f"{self.describe()} has no input {sorted(unknown)[0]!r}; "
                             f"inputs: {[p.name for p in self.inputs]}")
        values = []
        for p in self.inputs:
            if p.name not in u:
                raise BlockError(f"{self.describe()}: input {p.name!r} not given")
            # integers, Booleans, text: each value as it was given (an int stays exact)
            v = np.atleast_1d(np.asarray(u[p.name], dtype=float if is_float(p.dtype) else object))
            if v.shape != (p.size,):
                raise BlockError(f"{self.describe()}: input {p.name!r} has size {p.size}, "
                                 f"got shape {v.shape}")
            values.append(v if v.dtype != object else v.tolist())
        return tuple(values)

    def _state(self, x, n):
        if n == 0:
            return None
        x = np.asarray(self.initial_state() if x is None else x, dtype=float)
        if x.shape != (n,):
            raise BlockError(f"{self.describe()}: state has size {n}, got shape {x.shape}")
        return x

    def evaluate(self, t: float = 0.0, x=None, **u) -> dict[str, np.ndarray]:
        """Outputs by port name (numpy arrays of each port's :func:`~blocks.dtypes.result_dtype`), for inputs
        given by port name (no diagram needed)."""
        xs = self._state(x, self.n_states or self.n_dstates)
        ys = checked_outputs(self, self.compute_outputs(t, xs, self._inputs_tuple(u) if self.feedthrough else None))
        return {p.name: np.asarray(y, dtype=result_dtype(p.dtype)).reshape(p.size) for p, y in zip(self.outputs, ys)}

    def eval_derivatives(self, t: float = 0.0, x=None, **u) -> np.ndarray:
        """dx/dt for inputs given by port name."""
        dx = self.derivatives(t, self._state(x, self.n_states), self._inputs_tuple(u))
        return checked_vector(self, "derivatives", dx, self.n_states, "continuous states")

    def eval_update(self, t: float = 0.0, xd=None, **u) -> np.ndarray:
        """Next discrete state for inputs given by port name."""
        xn = self.update(t, self._state(xd, self.n_dstates), self._inputs_tuple(u))
        return checked_vector(self, "update", xn, self.n_dstates, "discrete states")

    def __repr__(self):
        ins = ", ".join(f"{p.name}[{p.size}]" for p in self.inputs)
        outs = ", ".join(f"{p.name}[{p.size}]" for p in self.outputs)
        return f"<{self.describe()}: ({ins}) -> ({outs})>"


def _check_dependencies(owner: str, inputs, outputs):
    names = {p.name for p in inputs}
    for p in outputs:
        for dep in p.depends_on or ():
            if dep not in names:
                raise BlockError(f"{owner}: output {p.name!r} depends on unknown input {dep!r}")


def as_vector(value, size: int, what: str) -> np.ndarray:
    """``value`` as a float vector of ``size``, with an error naming ``what``."""
    v = np.atleast_1d(np.asarray(value, dtype=float)).ravel()
    if v.size == 1 and size > 1:
        v = np.full(size, v[0])
    if v.size != size:
        raise BlockError(f"{what}: expected {size} values, got {v.size}")
    return v
