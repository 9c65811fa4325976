"""Any FMI 2.0 or 3.0 FMU as a block: :class:`FmuBlock`.

Ports come from the model description, named as the FMU names its variables
(``inertia1.w``, ``x[2]``; the diagram splits ``"block.port"`` at the first dot
only). Real/Float64/Float32, Integer/Int*/UInt*/Enumeration and Boolean
variables are ports, carried as floats in the diagram (Booleans as 0.0/1.0; an
input is true above 0.5; integer inputs are rounded). FMI 3.0 arrays are vector
ports. Each output depends directly on the inputs its ``dependencies`` list; an
output that declares none depends on all of them (the standard's default).

* **Co-simulation** (``interface="cs"``): a co-simulation block whose sample time
  is the communication step; the master calls :meth:`do_step` at each
  communication point with the inputs held (or extrapolated, see
  :meth:`do_step`). Where the FMU can get and set its state,
  :meth:`get_state`/:meth:`set_state` let the master roll a step back.
* **Model exchange** (``interface="me"``): a continuous block whose states are
  the FMU's continuous states, integrated by the master's solver with the rest
  of the diagram; a *hybrid* block too: it reports time events, event
  indicators and step events, and :meth:`handle_event` runs the event iteration
  of the standard (FMI 2.0 ``fmi2NewDiscreteStates``, FMI 3.0
  ``fmi3UpdateDiscreteStates``).

The FMU is unpacked into a temporary folder and instantiated by :meth:`start`;
:meth:`stop` terminates and frees the instance and removes the folder, which
the master calls also when a run fails.
"""

from __future__ import annotations

import math
import re
from ctypes import byref, c_bool, c_double, c_float, c_int, c_int8, c_int16, c_int32, c_int64, \
    c_uint, c_uint8, c_uint16, c_uint32, c_uint64, c_void_p

from blocks.core import Block, BlockError, ParameterError, Port, TerminateSimulation
from blocks.units import port_unit
from .archive import FmuError, check_binary, read_archive, remove_unpacked, unpack
from .binding import STATUS, load, release

__all__ = ["FmuBlock", "FmuError"]

#: FMI 3.0 type -> (ctypes type, getter/setter suffix)
_TYPES3 = {"Float64": (c_double, "Float64"), "Float32": (c_float, "Float32"), "Int8": (c_int8, "Int8"),
           "UInt8": (c_uint8, "UInt8"), "Int16": (c_int16, "Int16"), "UInt16": (c_uint16, "UInt16"),
           "Int32": (c_int32, "Int32"), "UInt32": (c_uint32, "UInt32"), "Int64": (c_int64, "Int64"),
           "UInt64": (c_uint64, "UInt64"), "Enumeration": (c_int64, "Int64"), "Boolean": (c_bool, "Boolean")}
#: FMI 2.0 type -> (ctypes type, getter/setter suffix)
_TYPES2 = {"Real": (c_double, "Real"), "Integer": (c_int, "Integer"), "Enumeration": (c_int, "Integer"),
           "Boolean": (c_int, "Boolean")}
_FLOATS = {"Real", "Float64", "Float32"}
_INDEXED = re.compile(r"^(.*)\[(\d+)\]$")


#: Range of each integer type (values beyond 2**53 are not exact as the diagram's floats anyway)
_INT_RANGE = {"Integer": (-2**31, 2**31 - 1), "Enumeration": (-2**63, 2**63 - 1), "Int8": (-2**7, 2**7 - 1),
              "UInt8": (0, 2**8 - 1), "Int16": (-2**15, 2**15 - 1), "UInt16": (0, 2**16 - 1),
              "Int32": (-2**31, 2**31 - 1), "UInt32": (0, 2**32 - 1), "Int64": (-2**63, 2**63 - 1),
              "UInt64": (0, 2**64 - 1)}


def _to_c(vtype: str):
    """How a diagram float becomes the variable's C value (integers checked against their type's range)."""
    if vtype in _FLOATS:
        return float
    if vtype == "Boolean":
        return lambda v: 1 if v > 0.5 else 0
    lo, hi = _INT_RANGE[vtype]

    def integer(v):
        i = int(round(float(v)))
        if not lo <= i <= hi:
            raise ValueError(f"{v!r} is outside the range of {vtype}, [{lo}, {hi}]")
        return i
    return integer


def _size(var, structural=None) -> int:
    """Number of values of a variable: 1, or the product of its dimensions, each a fixed ``start``
    or the value of a structural parameter (``structural``: value reference -> value)."""
    n = 1
    for d in var.dimensions:
        if d.start is not None:
            n *= int(d.start)
        elif structural is not None and d.valueReference in structural:
            n *= int(structural[d.valueReference])
        else:
            raise FmuError(f"variable {var.name!r}: its dimension's structural parameter "
                           f"(value reference {d.valueReference}) has no value")
    return n


def _number(text, vtype):
    if text is None:
        return None
    if vtype == "Boolean":
        return 1.0 if str(text).strip().lower() in ("true", "1") else 0.0
    return float(text)


class _Group:
    """Variables of one type read or written in one FMI call (ctypes buffers made once).

    ``entries`` map the buffer onto the ports: ``(port index, offset in the port, size)`` per variable.
    """

    def __init__(self, fmu, version: str, vtype: str, variables, write: bool, sizes, entries=None):
        ctype, suffix = (_TYPES2 if version == "2" else _TYPES3)[vtype]
        self.vars = list(variables)
        self.n = sum(sizes)
        self.vr = (c_uint * len(self.vars))(*[v.valueReference for v in self.vars])
        self.values = (ctype * self.n)()
        self.name = f"fmi{version}{'Set' if write else 'Get'}{suffix}"
        self.fn = fmu._functions[self.name]
        self.convert = _to_c(vtype)
        self.version = version
        self.entries = entries or []
        self.continuous = all(v.variability == "continuous" for v in self.vars)

    def call(self, component):
        if self.version == "2":
            return self.fn(component, self.vr, len(self.vars), self.values)
        return self.fn(component, self.vr, len(self.vars), self.values, self.n)


def _vector_ports(variables):
    """Group scalarised arrays ``a[1]``..``a[n]`` (same type, all present) into one port ``a``.

    Returns ``[(port name, [variables])]`` in the order of first appearance.
    """
    groups: dict[str, list] = {}
    for var in variables:
        m = _INDEXED.match(var.name)
        key = m.group(1) if m and not var.dimensions else var.name
        groups.setdefault(key, []).append(var)
    out = []
    for key, vs in groups.items():
        indices = [int(_INDEXED.match(v.name).group(2)) if _INDEXED.match(v.name) else None for v in vs]
        if len(vs) > 1 and indices == list(range(1, len(vs) + 1)) and len({v.type for v in vs}) == 1:
            out.append((key, vs))
        else:
            out.extend((v.name, [v]) for v in vs)
    return out


class FmuBlock(Block):
    """An FMU as a block. See the module docstring.

    Parameters
    ----------
    path : the ``.fmu`` file (FMI 2.0 or 3.0).
    interface : ``"auto"`` (co-simulation if the FMU has it, else model exchange), ``"cs"`` or ``"me"``.
    parameters : ``{name: value}`` for variables of causality parameter, set before initialisation,
        checked against the variable's min/max.
    start : ``{name: value}`` start values of other variables (states, inputs) with an exact or
        approximate initial value.
    step_size : the communication step of a co-simulation FMU (default: the model description's
        default experiment step size).
    tolerance : passed to the FMU's setup (``fmi2SetupExperiment`` / ``fmi3EnterInitializationMode``).
    instance_name : the FMU instance's name (default: the model name); the diagram's block name
        is used if set when the block starts.
    logging : ask the FMU to log (``loggingOn``); its messages are kept in :attr:`log` either way.
    vectors : group scalarised arrays (``q[1]``, ``q[2]``, ``q[3]``, as FMI 2.0 writes them) into one
        vector port ``q``; by default every variable is its own port, named verbatim.
    """

    splits_outputs = True  # outputs that depend on no input are evaluated ahead (diagrams.compile)
    accepts_input_slopes = True  # do_step takes slopes (blocks.core's co-simulation protocol)

    def __init__(self, path, interface: str = "auto", parameters: dict | None = None,
                 start: dict | None = None, step_size: float | None = None, tolerance: float | None = None,
                 instance_name: str | None = None, logging: bool = False, vectors: bool = False):
        self.path, md = read_archive(path)
        self.md = md
        self.version = md.fmiVersion[0]
        have = [k for k, v in (("cs", md.coSimulation), ("me", md.modelExchange),
                               ("se", getattr(md, "scheduledExecution", None))) if v is not None]
        if interface == "auto":
            interface = next((h for h in have if h != "se"), "cs")
        if interface not in ("cs", "me"):
            raise BlockError(f"FmuBlock {self.path.name!r}: interface {interface!r} must be 'auto', 'cs' or 'me'")
        if interface not in have:
            names = {"cs": "co-simulation", "me": "model exchange", "se": "scheduled execution (not supported)"}
            raise FmuError(f"{self.path.name!r} has no {names[interface]} interface; it has: "
                           f"{', '.join(names[h] for h in have) or 'none'}")
        self.interface = interface
        self.kind = md.coSimulation if interface == "cs" else md.modelExchange
        check_binary(self.path, md, self.kind.modelIdentifier)
        self.instance_name = instance_name
        self.tolerance, self.logging = tolerance, logging
        self.by_name = {v.name: v for v in md.modelVariables}
        self.parameter_values: dict[str, float] = {}
        self.start_values: dict[str, float] = {}
        for name, value in (parameters or {}).items():
            self.set_parameter(name, value)
        self.structural = {v.valueReference: _number(self.parameter_values.get(v.name, v.start), v.type)
                           for v in md.modelVariables if v.causality == "structuralParameter"}
        self._ports(vectors)
        for name, value in (start or {}).items():
            self.set_start(name, value)
        self.fmu, self.folder, self.log = None, None, []
        if interface == "cs":
            step = step_size if step_size is not None else (
                md.defaultExperiment.stepSize if md.defaultExperiment and md.defaultExperiment.stepSize else None)
            if step is None:
                raise BlockError(f"FmuBlock {self.path.name!r}: give step_size (the model description has no "
                                 "default experiment step size)")
            if not float(step) > 0:
                raise BlockError(f"FmuBlock {self.path.name!r}: step_size = {step!r} must be > 0")
            self.sample_time, self.cosim = float(step), True
        else:
            self.hybrid = True
            self.needs_completed_step = bool(md.modelExchange.needsCompletedIntegratorStep)
            if self.version == "2":
                self.n_states, self.n_events = md.numberOfContinuousStates, md.numberOfEventIndicators
            else:
                self.n_states = sum(self.size(d.variable) for d in md.derivatives)
                self.n_events = sum(self.size(e.variable) for e in md.eventIndicators)

    # -- declaration -----------------------------------------------------------------
    def _ports(self, vectors: bool):
        md = self.md
        usable = set(_TYPES2 if self.version == "2" else _TYPES3) | _FLOATS
        ins = [v for v in md.modelVariables if v.causality == "input" and v.type in usable]
        outs = [v for v in md.modelVariables if v.causality == "output" and v.type in usable]
        group = _vector_ports if vectors else (lambda vs: [(v.name, [v]) for v in vs])
        self.in_ports, self.out_ports = group(ins), group(outs)
        port_of = {v.name: name for name, vs in self.in_ports for v in vs}
        deps = {u.variable.name: u.dependencies for u in md.outputs}

        def port(name, vs, depends=False):
            units = [v.unit or _declared_unit(v) for v in vs]
            unit = None if None in units else port_unit(units)
            size = sum(self.size(v) for v in vs)
            on = None
            if depends:
                lists = [deps.get(v.name) for v in vs]
                if all(d is not None for d in lists):  # declared: only the inputs it lists
                    on = tuple(dict.fromkeys(port_of[x.name] for d in lists for x in d if x.name in port_of))
            return Port(name, size, unit, vs[0].description or "", on)

        self.set_ports([port(n, vs) for n, vs in self.in_ports],
                       [port(n, vs, True) for n, vs in self.out_ports])

    def size(self, var) -> int:
        """How many values the variable ``var`` holds (FMI 3.0 arrays, structural parameters included)."""
        return _size(var, self.structural)

    def set_parameter(self, name: str, value) -> None:
        """Set a parameter before the FMU starts; min/max checked. Structural parameters (array
        sizes) only in the constructor's ``parameters``, since they shape the ports."""
        var = self.by_name.get(name)
        if var is None or var.causality not in ("parameter", "structuralParameter"):
            params = sorted(v.name for v in self.md.modelVariables if v.causality == "parameter")
            raise ParameterError(f"FMU {self.path.name!r} has no parameter {name!r}; parameters: "
                                 f"{', '.join(params) or 'none'}")
        if var.causality == "structuralParameter" and hasattr(self, "structural"):
            raise ParameterError(f"FMU {self.path.name!r}: structural parameter {name!r} shapes the ports; "
                                 "give it in FmuBlock(..., parameters={...})")
        self._check_range(var, value)
        self.parameter_values[name] = value

    def set_start(self, name: str, value) -> None:
        """Set the start value of a variable with an exact or approximate initial value."""
        var = self.by_name.get(name)
        if var is None:
            raise BlockError(f"FMU {self.path.name!r} has no variable {name!r}")
        if var.causality == "parameter":
            return self.set_parameter(name, value)
        if var.variability == "constant" or var.initial == "calculated" or (
                var.causality in ("output", "local") and var.initial is None and var.start is None):
            raise BlockError(f"FMU {self.path.name!r}: variable {name!r} ({var.causality}, initial "
                             f"{var.initial or 'not given'}) has no start value that can be set")
        self._check_range(var, value)
        self.start_values[name] = value

    def _check_range(self, var, value):
        if var.type == "String":
            if not isinstance(value, str):
                raise ParameterError(f"FMU {self.path.name!r}: {var.name} = {value!r} must be a string")
            return
        vals = value if isinstance(value, (list, tuple)) else [value]
        lo, hi = _number(var.min, var.type), _number(var.max, var.type)
        for v in vals:
            if isinstance(v, str) or not math.isfinite(float(v)):
                raise ParameterError(f"FMU {self.path.name!r}: {var.name} = {value!r} must be a finite number")
            if lo is not None and float(v) < lo or hi is not None and float(v) > hi:
                raise ParameterError(f"FMU {self.path.name!r}: {var.name} = {value!r} is outside "
                                     f"[{var.min if var.min is not None else '-inf'}, "
                                     f"{var.max if var.max is not None else 'inf'}] (the FMU's min/max)"
                                     f"{' ' + var.unit if var.unit else ''}")

    def describe(self) -> str:
        return f"FmuBlock {self.name!r} ({self.path.name})" if self.name else f"FmuBlock ({self.path.name})"

    # -- life cycle ------------------------------------------------------------------
    def start(self, t0: float) -> None:
        self.stop()
        self.folder = unpack(self.path)
        try:
            self._instantiate(float(t0))
        except Exception:
            self.stop()
            raise

    def _instantiate(self, t0: float):
        name = self.instance_name or self.name or self.md.modelName
        self.fmu = fmu = load(self.md, self.folder, self.interface, name, self.logging)
        self.log = fmu.log
        self.c = fmu.component
        self.t = t0
        v = self.version
        self._in = self._groups(self.in_ports, True)
        self._out = self._groups(self.out_ports, False)
        # model exchange: discrete inputs may only be set in event mode (diagrams.events makes one)
        self._in_continuous = [g for g in self._in if self.interface == "cs" or g.continuous]
        self._in_discrete = [g for g in self._in if g not in self._in_continuous]
        self.discrete_inputs = bool(self._in_discrete)
        if v == "2":
            self._call("fmi2SetupExperiment", self.c, self.tolerance is not None, self.tolerance or 0.0,
                       t0, False, 0.0)
        self._apply_values()
        if v == "2":
            self._call("fmi2EnterInitializationMode", self.c)
        else:
            self._call("fmi3EnterInitializationMode", self.c, self.tolerance is not None,
                       self.tolerance or 0.0, t0, False, 0.0)
        self._call(f"fmi{v}ExitInitializationMode", self.c)
        if self.interface == "me":
            self._me_buffers()
            self._forget_point()
            self._d_set = None
            self.next_time = None
            self._event_iteration()
            self._call(f"fmi{v}EnterContinuousTimeMode", self.c)
            self._x0 = self._get_states()
        elif v == "3":
            self._step_flags = [c_bool(), c_bool(), c_bool(), c_double()]

    def _groups(self, ports, write):
        by_type: dict[tuple, list] = {}
        for p, (_, vs) in enumerate(ports):
            offset = 0
            for var in vs:
                key = (var.type, var.variability == "continuous")
                by_type.setdefault(key, []).append((var, (p, offset, self.size(var))))
                offset += self.size(var)
        return [_Group(self.fmu, self.version, t, [v for v, _ in items], write, [e[2] for _, e in items],
                       [e for _, e in items]) for (t, _), items in by_type.items()]

    def _apply_values(self):
        """Start values and parameters, before initialisation mode (FMI 3.0 structural parameters
        in configuration mode)."""
        values = {**self.start_values, **self.parameter_values}
        structural = {n: v for n, v in values.items() if self.by_name[n].causality == "structuralParameter"}
        if structural and self.version == "3":
            self._call("fmi3EnterConfigurationMode", self.c)
            self._set_values(structural)
            self._call("fmi3ExitConfigurationMode", self.c)
            values = {n: v for n, v in values.items() if n not in structural}
        self._set_values(values)

    def _set_values(self, values):
        by_type: dict[str, list] = {}
        for name in values:
            var = self.by_name[name]
            by_type.setdefault(var.type, []).append(var)
        for vtype, vs in by_type.items():
            if vtype == "String":
                self.fmu.setString([v.valueReference for v in vs], [values[v.name] for v in vs])
                continue
            if vtype not in (_TYPES2 if self.version == "2" else _TYPES3) and vtype not in _FLOATS:
                raise BlockError(f"FMU {self.path.name!r}: cannot set {vs[0].name!r} of type {vtype}")
            g = _Group(self.fmu, self.version, vtype, vs, True, [self.size(v) for v in vs])
            flat = []
            for var in vs:
                val = values[var.name]
                flat.extend(val if isinstance(val, (list, tuple)) else [val])
            for i, val in enumerate(flat):
                g.values[i] = g.convert(float(val))
            self._check(g.call(self.c), g.name)

    def _me_buffers(self):
        n, m = self.n_states, self.n_events
        self._x = (c_double * max(n, 1))()
        self._dx = (c_double * max(n, 1))()
        self._z = (c_double * max(m, 1))()
        fmu, v = self.fmu, self.version
        if v == "2":
            from fmpy.fmi2 import fmi2EventInfo
            self._info = fmi2EventInfo()
            self._f_dx = fmu._functions["fmi2GetDerivatives"]
        else:
            self._flags = [c_bool() for _ in range(5)] + [c_double()]
            self._f_dx = fmu._functions["fmi3GetContinuousStateDerivatives"]
        self._f_time = fmu._functions[f"fmi{v}SetTime"]
        self._f_setx = fmu._functions[f"fmi{v}SetContinuousStates"]
        self._f_z = fmu._functions[f"fmi{v}GetEventIndicators"]

    def stop(self) -> None:
        fmu, self.fmu = self.fmu, None
        try:
            if fmu is not None:
                try:
                    getattr(fmu, f"fmi{self.version}Terminate")(fmu.component)
                except Exception:  # noqa: BLE001 - an FMU in error may refuse; free it anyway
                    pass
                try:
                    getattr(fmu, f"fmi{self.version}FreeInstance")(fmu.component)
                finally:
                    release(fmu)
                    fmu.freeLibrary()
        finally:
            remove_unpacked(self.folder)
            self.folder = None

    def __del__(self):
        try:
            self.stop()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass

    # -- errors ----------------------------------------------------------------------
    def _call(self, function, *args):
        """Call an FMI function (bound on first use) and check its status."""
        status = self.fmu._functions[function](*args)
        self._check(status, function)
        return status

    def _check(self, status, function):
        if status is not None and status > 1:
            self._fail(function, status)

    def _fail(self, function, status):
        log = "; ".join(list(self.log)[-10:]) or "no log message"
        label = STATUS[status] if 0 <= status < len(STATUS) else f"illegal status {status}"
        raise FmuError(f"FMU {self.fmu.instanceName if self.fmu else self.path.name!r}: {function} returned "
                       f"{label} at t = {self.t:g} s; FMU log: {log}")

    # -- values ----------------------------------------------------------------------
    def _set_inputs(self, u, groups=None):
        for g in self._in if groups is None else groups:
            vals, i, conv = g.values, 0, g.convert
            for p, offset, size in g.entries:
                up = u[p]
                try:
                    for j in range(offset, offset + size):
                        vals[i] = conv(up[j])
                        i += 1
                except ValueError as exc:
                    raise FmuError(f"FMU {self.fmu.instanceName!r}: input {self.in_ports[p][0]!r} at t = "
                                   f"{self.t:g} s: {exc}") from None
            self._check(g.call(self.c), g.name)

    def _get_outputs(self):
        out = [[] for _ in self.out_ports]
        for g in self._out:
            self._check(g.call(self.c), g.name)
            vals, i = g.values, 0
            for p, _, size in g.entries:
                out[p].extend(float(vals[k]) for k in range(i, i + size))
                i += size
        return tuple(out)

    def initial_state(self):
        if self.interface != "me":
            return []
        if self.fmu is None:
            raise BlockError(f"{self.describe()}: the FMU's initial state is known once it starts")
        return list(self._x0)

    def _get_states(self):
        if not self.n_states:
            return []
        self._call(f"fmi{self.version}GetContinuousStates", self.c, self._x, self.n_states)
        return list(self._x)

    def _set_point(self, t, x, u):
        """Time, continuous states and inputs of a model-exchange FMU (each set only if changed)."""
        if t != self._t_set:
            self.t = self._t_set = t
            self._check(self._f_time(self.c, t), "SetTime")
        if self.n_states:
            x = list(x)
            if x != self._x_set:
                self._x_set = x
                self._x[:self.n_states] = x
                self._check(self._f_setx(self.c, self._x, self.n_states), "SetContinuousStates")
        if u is not None and self._in_continuous:
            u = [list(ui) for ui in u]
            if u != self._u_set:
                self._u_set = u
                self._set_inputs(u, self._in_continuous)

    def _forget_point(self):
        """After an event or a state read the FMU's own values may differ from the last ones set."""
        self._t_set, self._x_set, self._u_set = None, None, None

    @property
    def has_events(self) -> bool:
        """Once started: indicators, step or time events, or discrete inputs (set at events)."""
        return bool(super().has_events or self._in_discrete)

    # -- the block contract -----------------------------------------------------------
    def compute_outputs(self, t, x, u):
        if self.interface == "me":
            self._set_point(t, x, u)
        elif u is not None and self._in:
            self.t = t
            self._set_inputs(u)
        return self._get_outputs()

    def derivatives(self, t, x, u):
        self._set_point(t, x, u)
        self._check(self._f_dx(self.c, self._dx, self.n_states), "GetDerivatives")
        return list(self._dx[: self.n_states])

    def do_step(self, t, h, u, slopes=None):
        """One communication step from ``t`` to ``t + h``.

        ``slopes`` (one per input port, or ``None``): first derivatives of the inputs
        over the step, given to the FMU with ``SetRealInputDerivatives`` if it can
        interpolate its inputs; otherwise the inputs are held at their mid-step value
        ``u + slope h / 2``, which integrates a linear input exactly.
        """
        self.t = t
        if self._in:
            if slopes is not None and not self.can_interpolate_inputs:
                u = tuple(ui if si is None else [a + 0.5 * h * b for a, b in zip(ui, si)]
                          for ui, si in zip(u, slopes))
            self._set_inputs(u)
            if slopes is not None and self.can_interpolate_inputs:
                self._set_input_derivatives(slopes)
        if self.version == "2":
            status = self.fmu._functions["fmi2DoStep"](self.c, t, h, True)
            if status == 2 and self._terminated2():  # Discard: the FMU may have ended the simulation
                raise TerminateSimulation(self._terminate_message(f"in the step from t = {t:g} s"))
            self._check(status, "fmi2DoStep")
        else:
            f = self._step_flags
            self._call("fmi3DoStep", self.c, t, h, True, byref(f[0]), byref(f[1]), byref(f[2]), byref(f[3]))
            if f[1].value:
                raise TerminateSimulation(self._terminate_message(f"in the step from t = {t:g} s"))
        self.t = t + h

    def _terminated2(self) -> bool:
        """FMI 2.0 after a discarded step: ``fmi2GetBooleanStatus(fmi2Terminated)``, if the FMU answers."""
        flag = c_int()
        try:
            status = self.fmu._functions["fmi2GetBooleanStatus"](self.c, 3, byref(flag))
        except FmuError:  # not exported: an optional query
            return False
        return status in (0, 1) and bool(flag.value)

    def _terminate_message(self, where: str) -> str:
        return (f"FMU {self.fmu.instanceName!r} ended the simulation {where} (terminateSimulation); "
                f"FMU log: {'; '.join(list(self.log)[-10:]) or 'none'}")

    # -- input/output derivatives (co-simulation) ------------------------------------
    @property
    def can_interpolate_inputs(self) -> bool:
        return self.interface == "cs" and bool(getattr(self.kind, "canInterpolateInputs", False)) \
            and self.version == "2"

    @property
    def output_derivative_order(self) -> int:
        return int(getattr(self.kind, "maxOutputDerivativeOrder", 0) or 0) if self.interface == "cs" else 0

    def _set_input_derivatives(self, slopes):
        vrs, ders = [], []
        for (_, vs), s in zip(self.in_ports, slopes):
            if s is not None:
                for j, var in enumerate(vs):
                    if var.type in _FLOATS and not var.dimensions:
                        vrs.append(var.valueReference)
                        ders.append(float(s[j]))
        if vrs:
            n = len(vrs)
            self._call("fmi2SetRealInputDerivatives", self.c, (c_uint * n)(*vrs), n, (c_int * n)(*[1] * n),
                       (c_double * n)(*ders))

    def output_derivatives(self, port: str) -> list:
        """First time derivatives of an output port of a co-simulation FMU (``maxOutputDerivativeOrder``
        >= 1); zero for its integer and Boolean elements, which are piecewise constant."""
        if self.output_derivative_order < 1:
            raise FmuError(f"FMU {self.path.name!r} does not provide output derivatives "
                           "(maxOutputDerivativeOrder = 0)")
        out = []
        for var in dict(self.out_ports)[port]:
            n = self.size(var)
            if var.type not in _FLOATS:
                out.extend([0.0] * n)
                continue
            values, vr = (c_double * n)(), (c_uint * 1)(var.valueReference)
            if self.version == "2":
                self._call("fmi2GetRealOutputDerivatives", self.c, vr, 1, (c_int * 1)(1), values)
            else:
                self._call("fmi3GetOutputDerivatives", self.c, vr, 1, (c_int32 * 1)(1), values, n)
            out.extend(values)
        return out

    # -- rolling back (FMU state) -----------------------------------------------------
    @property
    def can_roll_back(self) -> bool:
        return bool(self.kind.canGetAndSetFMUstate)

    def get_state(self):
        """A snapshot of the FMU (``GetFMUstate``), with the block's time; free it with :meth:`free_state`."""
        if not self.can_roll_back:
            raise FmuError(f"FMU {self.path.name!r} cannot get and set its state (canGetAndSetFMUstate is false)")
        state = c_void_p()
        v = self.version
        self._call(f"fmi{v}Get{'FMUstate' if v == '2' else 'FMUState'}", self.c, byref(state))
        return (state, self.t)

    def set_state(self, snapshot) -> None:
        """Roll the FMU back to a snapshot of :meth:`get_state`."""
        v = self.version
        self._call(f"fmi{v}Set{'FMUstate' if v == '2' else 'FMUState'}", self.c, snapshot[0])
        self.t = snapshot[1]

    def free_state(self, snapshot) -> None:
        v = self.version
        if self.fmu is not None:
            self._call(f"fmi{v}Free{'FMUstate' if v == '2' else 'FMUState'}", self.c, byref(snapshot[0]))

    # -- events (model exchange) -------------------------------------------------------
    def next_event_time(self) -> float | None:
        """The FMU's next time event, if it announced one."""
        return self.next_time

    def event_indicators(self, t, x, u):
        """The FMU's event indicators at ``(t, x, u)``."""
        self._set_point(t, x, u)
        if not self.n_events:
            return []
        self._check(self._f_z(self.c, self._z, self.n_events), "GetEventIndicators")
        return list(self._z[: self.n_events])

    def completed_step(self, t, x, u) -> bool:
        """``CompletedIntegratorStep`` at an accepted step's end; True if the FMU asks for an event."""
        self._set_point(t, x, u)
        if self.version == "2":
            enter, term = c_int(), c_int()
            self._call("fmi2CompletedIntegratorStep", self.c, True, byref(enter), byref(term))
        else:
            enter, term = c_bool(), c_bool()
            self._call("fmi3CompletedIntegratorStep", self.c, True, byref(enter), byref(term))
        if term.value:
            raise TerminateSimulation(self._terminate_message(f"at t = {t:g} s"))
        return bool(enter.value)

    def input_event(self, u) -> bool:
        """True if a discrete input differs from the value the FMU has: it is set at an event."""
        return bool(self._in_discrete) and self._discrete_values(u) != self._d_set

    def _discrete_values(self, u):
        return [[u[p][j] for j in range(o, o + n)] for g in self._in_discrete for p, o, n in g.entries]

    def handle_event(self, t, x, u):
        """Event mode at ``t``: discrete inputs set, the event iteration; returns the continuous states after it."""
        self._set_point(t, x, u)
        v = self.version
        self._call(f"fmi{v}EnterEventMode", self.c)
        if self._in_discrete and u is not None:
            self._d_set = self._discrete_values(u)
            self._set_inputs(u, self._in_discrete)
        changed = self._event_iteration()
        self._call(f"fmi{v}EnterContinuousTimeMode", self.c)
        self._forget_point()
        return self._get_states() if changed else list(x)

    def _event_iteration(self) -> bool:
        """New discrete states until the FMU needs no more; records the next time event."""
        changed, fmu = False, self.fmu
        for _ in range(1000):
            if self.version == "2":
                info = self._info
                self._call("fmi2NewDiscreteStates", self.c, byref(info))
                again, term = info.newDiscreteStatesNeeded, info.terminateSimulation
                changed |= bool(info.valuesOfContinuousStatesChanged)
                defined, nxt = info.nextEventTimeDefined, info.nextEventTime
            else:
                f = self._flags
                self._call("fmi3UpdateDiscreteStates", self.c, *[byref(b) for b in f])
                again, term, _, vchanged, defined, nxt = (b.value for b in f)
                changed |= bool(vchanged)
            if term:
                raise TerminateSimulation(self._terminate_message(f"at t = {self.t:g} s"))
            if not again:
                break
        else:
            raise FmuError(f"FMU {fmu.instanceName!r}: the event iteration at t = {self.t:g} s did not "
                           "converge in 1000 iterations")
        self.next_time = float(nxt) if defined else None
        return changed


def _declared_unit(var):
    return var.declaredType.unit if var.declaredType is not None else None


