"""Any FMI 2.0 or 3.0 FMU as a block: :class:`FmuBlock` (the FMI calls of each version in :mod:`.fmi2`, :mod:`.fmi3`).

Ports come from the model description, named as the FMU names its variables
(``inertia1.w``, ``x[2]``; the diagram splits ``"block.port"`` at the first dot
only). Every variable type is a port of its own type (``Port.dtype``,
:mod:`blocks.dtypes`), carried exactly: Real/Float64/Float32 as floats,
Integer/Int*/UInt*/Enumeration as ints (an Int64 of 2**63 - 1 stays that int;
a real given to an integer input is rounded, a value beyond the type's range
refused), Boolean as bools (an input is true above 0.5), String as str, Binary
as bytes. FMI 3.0 arrays are vector ports. Each output depends directly on the
inputs its ``dependencies`` list; an output that declares none depends on all
of them (the standard's default).

What is refused, at ``FmuBlock(...)``, with one line naming it: FMI 3.0 Scheduled
Execution and clocks (Clock variables: clocked co-simulation or model exchange).
FMI 3.0 co-simulation runs in its basic mode, as the standard lets an importer
choose: no event mode (``eventModeUsed = false``: the FMU handles its events
inside ``fmi3DoStep``), no early return (``earlyReturnAllowed = false``) and no
intermediate update (no callback); an FMU that returns early all the same is
refused with a one-line :class:`FmuError`.

``FmuBlock(...)`` makes the part of the interface it runs: :class:`~.co_simulation.CoSimulationFmu`
(``interface="cs"``: a co-simulation block stepped by ``do_step``, rolled back where the FMU can get and
set its state) or :class:`~.model_exchange.ModelExchangeFmu` (``interface="me"``: a continuous, hybrid
block whose states the master integrates, with the standard's events), both subclasses of this class,
which holds what they share: the variables and ports, values and their types, the instance's life, its
errors, the end of the simulation, FMU states, the checks.

An FMU with inputs stays in initialization mode after :meth:`start` until the
inputs at t0 are known, so that what it calculates from them (a state whose start
is ``initial="calculated"`` from an input, an output there) sees their values,
not their start values. Model exchange (``needs_initial_event``): the master sets
them at t0, from the diagram's first evaluation, after the sampled blocks' hits
there, and the initialization ends with the initial event iteration (a clock of
the FMU that ticks at t0 then reads the wired inputs); a call at another time or
state, or for the derivatives (FMI 2.0 has no ``GetDerivatives`` in
initialization mode), first ends it with the inputs set so far. Co-simulation: the
initialization ends where its outputs are first read (its inputs set before, where
it has direct feedthrough: the master evaluates them first) or at the first
``doStep``: an FMU's outputs in initialization mode need not be those at t0 yet (a
sampled part whose first hit comes with the end of the initialization: this
project's exports). A co-simulation FMU without direct feedthrough therefore
starts from its inputs' start values, as before the inputs are known.

An FMU that ends the simulation (``terminateSimulation``: at an event, after a
completed integrator step, or in ``doStep``) is frozen where it ended, at the
time its values are valid (the end of the terminating step, or the event): its
outputs there are still read (only its getters are called), and the first
evaluation or step at a later time raises :class:`~blocks.TerminateSimulation`,
so that the master's result holds the outputs at the end (FMPy records them,
and the Reference FMUs' ``Stair_out.csv``). A model-exchange FMU's outputs and
observed variables are read after its derivatives at the same point (an FMU
may compute its algebraic variables there only: OpenModelica 1.11's do), so
every value read belongs to the point set, whichever solver asked.

The FMU file is read once, at ``FmuBlock(...)``: checked and unpacked into a
private temporary folder (:func:`~.archive.open_fmu`: bounded by ``limits``,
confined, duplicates and contradictions refused) that the block keeps for its
whole life. :meth:`start` instantiates it from there (every start, no unpacking);
:meth:`stop` terminates and frees the instance, which the master calls also when
a run fails; the folder goes with :meth:`close`, when the block is no longer
used, at interpreter exit, or on SIGTERM (:mod:`blocks.untrusted.scratch`).
"""

from __future__ import annotations

import difflib
import math
from math import inf

from blocks.core import Block, BlockError, ParameterError, Port, TerminateSimulation
from blocks.units import port_unit
from blocks.untrusted.limits import Budget, limits as limits_of
from blocks.untrusted.shown import one_line

from .archive import FmuError, Unpacked, check_binary, open_fmu
from .binding import STATUS, load, release
from .fmi2 import Fmi2
from .fmi3 import Fmi3
from .checks import fmu_checks, input_ranges
from .variables import Group, declared_unit, number, port_type, size as variable_size, vector_ports

__all__ = ["FmuBlock", "FmuError"]

#: the instance class of each FMI major version
_VERSIONS = {"2": Fmi2, "3": Fmi3}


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
        default experiment step size; with neither, ``sample_time`` stays None and the master's ``dt``
        is the step).
    tolerance : passed to the FMU's setup (``fmi2SetupExperiment`` / ``fmi3EnterInitializationMode``).
    instance_name : the FMU instance's name (default: the model name); the diagram's block name
        is used if set when the block starts.
    logging : ask the FMU to log (``loggingOn``); its messages are kept in :attr:`log` either way.
    observe : names of further variables (locals, parameters, calculated parameters, ...) recorded as
        output ports named like them, of their own type, without direct feedthrough, read after each step
        (CS) or at each evaluation (ME).
    vectors : group scalarised arrays (``q[1]``, ``q[2]``, ``q[3]``, as FMI 2.0 writes them) into one
        vector port ``q``; by default every variable is its own port, named verbatim.
    validate : check the FMU against the standard's rules first (``fmpy.validation.validate_fmu``, as
        ``fmpy.simulate_fmu(validate=True)`` does) and refuse one that breaks a rule, naming it;
        ``False`` runs an FMU whose model description breaks a rule that does not stop it running.
    limits : what reading the file may cost (:mod:`blocks.untrusted.limits`: unpacked bytes, entries,
        compression ratio, XML size, variables), e.g. ``{"unpacked": 4 << 30}``; default: the module's
        defaults and the ``DIAGRAMS_MAX_*`` environment variables.

    ``path`` may also be an FMU already read by :func:`~.archive.open_fmu` (the block then owns it).
    """

    needs_start = True  # an instance exists from start() to stop() only
    #: the part of each interface, by its name: {"me": ModelExchangeFmu, "cs": CoSimulationFmu}
    _kinds: dict[str, type] = {}

    def __init_subclass__(cls, interface: str | None = None, **kw):
        super().__init_subclass__(**kw)
        if interface is not None:
            FmuBlock._kinds[interface] = cls

    def __init__(self, path, interface: str = "auto", parameters: dict | None = None,
                 start: dict | None = None, step_size: float | None = None, tolerance: float | None = None,
                 instance_name: str | None = None, logging: bool = False, vectors: bool = False,
                 observe=(), validate: bool = True, limits=None):
        self.unpacked = path if isinstance(path, Unpacked) else open_fmu(path, validate, limits)
        try:
            self._declare(interface, parameters, start, step_size, tolerance, instance_name, logging, vectors,
                          observe, validate, limits_of(limits))
        except (FmuError, BlockError):
            self.unpacked.close()
            raise
        except (ValueError, TypeError, KeyError, IndexError, AttributeError, OverflowError, ZeroDivisionError) as exc:
            self.unpacked.close()  # a value of the model description no check foresaw: still one line
            raise FmuError(f"{self.unpacked.path.name!r}: malformed modelDescription.xml ({type(exc).__name__}: "
                           f"{one_line(exc)})") from None
        except BaseException:
            self.unpacked.close()
            raise

    def _declare(self, interface, parameters, start, step_size, tolerance, instance_name, logging, vectors, observe,
                 validate, limits):
        self.path, md = self.unpacked.path, self.unpacked.md
        self.validate = validate
        self.md = md
        self.version = md.fmiVersion[0]
        self._fmi_class = _VERSIONS[self.version]
        self._fmi = None  # the running Instance, from start to stop
        have = [k for k, v in (("cs", md.coSimulation), ("me", md.modelExchange),
                               ("se", getattr(md, "scheduledExecution", None))) if v is not None]
        clocks = [v.name for v in md.modelVariables if v.type == "Clock"]
        if interface == "se" or interface == "auto" and have == ["se"]:
            raise FmuError(f"{self.path.name!r}: FMI 3.0 scheduled execution (its model partitions activated by "
                           f"clocks{' ' + ', '.join(clocks) if clocks else ''}) is not supported; FmuBlock runs "
                           "co-simulation and model exchange")
        if interface == "auto":
            interface = next((h for h in have if h != "se"), "cs")
        if interface not in ("cs", "me"):
            raise BlockError(f"FmuBlock {self.path.name!r}: interface {interface!r} must be 'auto', 'cs' or 'me'")
        if interface not in have:
            names = {"cs": "co-simulation", "me": "model exchange", "se": "scheduled execution (not supported)"}
            raise FmuError(f"{self.path.name!r} has no {names[interface]} interface; it has: "
                           f"{', '.join(names[h] for h in have) or 'none'}")
        if clocks:
            raise FmuError(f"{self.path.name!r} has FMI 3.0 clocks ({', '.join(clocks)}): clocked "
                           f"{'co-simulation' if interface == 'cs' else 'model exchange'} (event mode, clock "
                           "activation) is not supported")
        self.interface = interface
        self.__class__ = FmuBlock._kinds[interface]  # its part: model_exchange.py or co_simulation.py
        self.kind = md.coSimulation if interface == "cs" else md.modelExchange
        check_binary(self.path, md, self.kind.modelIdentifier)
        self.instance_name = instance_name
        self.tolerance, self.logging = tolerance, logging
        self.by_name = {v.name: v for v in md.modelVariables}
        self.parameter_values: dict[str, float] = {}
        self.start_values: dict[str, float] = {}
        for name, value in (parameters or {}).items():
            self.set_parameter(name, value)
        self.structural = {v.valueReference: number(self.parameter_values.get(v.name, v.start), v.type)
                           for v in md.modelVariables if v.causality == "structuralParameter"}
        for name, value in self.parameter_values.items():  # their sizes, now that the structure is known
            self._values_of(self.by_name[name], value)
        values = sum(self.size(v) for v in md.modelVariables)
        if values > limits.variables:
            raise FmuError(f"{self.path.name!r}: its variables hold {values} values (their arrays' sizes), more than "
                           f"the limit of {limits.variables} ({Budget.how_to_raise('variables')})")
        self._ports(vectors, observe)
        for name, value in (start or {}).items():
            self.set_start(name, value)
        self.fmu, self.log, self._in_init, self._failed = None, [], False, False
        self._t_stop, self._stop_message = inf, None  # where the FMU ended the simulation (see the module)
        self._declare_interface(md, step_size)

    def _declare_interface(self, md, step_size) -> None:
        """What the interface's part declares (sample time, or states and events)."""
        raise NotImplementedError

    # -- declaration -----------------------------------------------------------------
    def _ports(self, vectors: bool, observe):
        md = self.md
        types = self._fmi_class.types
        usable = set(types)
        # an array sized 0 by its structural parameters carries nothing: no port
        ins = [v for v in md.modelVariables if v.causality == "input" and v.type in usable and self.size(v)]
        outs = [v for v in md.modelVariables if v.causality == "output" and v.type in usable and self.size(v)]
        group = vector_ports if vectors else (lambda vs: [(v.name, [v]) for v in vs])
        self.in_ports, self.out_ports = group(ins), group(outs)
        observed = self._observed(observe, usable)
        self.observed_names = [v.name for v in observed]
        self.out_ports += [(v.name, [v]) for v in observed]
        port_of = {v.name: name for name, vs in self.in_ports for v in vs}
        deps = {u.variable.name: u.dependencies for u in md.outputs}

        def port(name, vs, depends=False):
            units = [v.unit or declared_unit(v) for v in vs]
            unit = None if None in units else port_unit(units)
            size = sum(self.size(v) for v in vs)
            on = None
            if vs[0] in observed:
                on = ()
            elif depends:
                lists = [deps.get(v.name) for v in vs]
                if all(d is not None for d in lists):  # declared: only the inputs it lists
                    on = tuple(dict.fromkeys(port_of[x.name] for d in lists for x in d if x.name in port_of))
            text = vs[0].description or ""
            if not depends:  # an input: its start value, for the master's unconnected-input error
                starts = [v.start for v in vs]
                if None not in starts:
                    shown = starts[0] if len(starts) == 1 else f"[{', '.join(map(str, starts))}]"
                    text = f"{text} (start {shown})".strip()
            return Port(name, size, unit, text, on, port_type(vs[0].type, types[vs[0].type][0]))

        self.set_ports([port(n, vs) for n, vs in self.in_ports],
                       [port(n, vs, True) for n, vs in self.out_ports])

    def _observed(self, names, usable) -> list:
        """The variables of ``observe``, checked: known, not a port already, of a numeric type."""
        if isinstance(names, str):
            names = [names]
        ports = {n for n, _ in self.in_ports + self.out_ports}
        out = []
        for name in names:
            var = self.by_name.get(name)
            if var is None:
                near = difflib.get_close_matches(str(name), list(self.by_name), n=5)
                raise BlockError(f"FMU {self.path.name!r} has no variable {name!r} to observe; near names: "
                                 f"{', '.join(near) or 'none'}")
            if name in ports:
                raise BlockError(f"FMU {self.path.name!r}: {name!r} is a port already; observe names "
                                 "variables that are not inputs or outputs")
            if var.type not in usable:
                raise BlockError(f"FMU {self.path.name!r}: cannot observe {name!r} of type {var.type} "
                                 f"(FMI {self.md.fmiVersion} has no getter for it)")
            if not self.size(var):
                raise BlockError(f"FMU {self.path.name!r}: {name!r} holds no values (an array of size 0) to observe")
            if var not in out:
                out.append(var)
        return out

    def size(self, var) -> int:
        """How many values the variable ``var`` holds (FMI 3.0 arrays, structural parameters included)."""
        return variable_size(var, self.structural)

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
        if hasattr(self, "structural"):
            self._values_of(var, value)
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
        self._values_of(var, value)
        self.start_values[name] = value

    def _check_range(self, var, value):
        if var.type in ("String", "Binary"):
            want = str if var.type == "String" else bytes
            if not isinstance(value, want):
                raise ParameterError(f"FMU {self.path.name!r}: {var.name} = {value!r} must be "
                                     f"{'a string' if want is str else 'bytes'}")
            return
        vals = value if isinstance(value, (list, tuple)) else [value]
        lo, hi = number(var.min, var.type), number(var.max, var.type)
        for v in vals:
            try:
                finite = not isinstance(v, (str, bytes)) and math.isfinite(v)
            except (TypeError, OverflowError):
                finite = False
            if not finite:
                raise ParameterError(f"FMU {self.path.name!r}: {var.name} = {value!r} must be a finite number")
            if lo is not None and v < lo or hi is not None and v > hi:
                raise ParameterError(f"FMU {self.path.name!r}: {var.name} = {value!r} is outside "
                                     f"[{var.min if var.min is not None else '-inf'}, "
                                     f"{var.max if var.max is not None else 'inf'}] (the FMU's min/max)"
                                     f"{' ' + var.unit if var.unit else ''}")

    def describe(self) -> str:
        return f"FmuBlock {self.name!r} ({self.path.name})" if self.name else f"FmuBlock ({self.path.name})"

    # -- life cycle ------------------------------------------------------------------
    @property
    def folder(self):
        """Where the FMU is unpacked (from construction to :meth:`close`)."""
        return self.unpacked.folder

    def start(self, t0: float) -> None:
        self.stop()
        if self.unpacked.closed:
            raise FmuError(f"{self.describe()}: its unpacked files are gone (close() was called, or the folder "
                           f"{str(self.folder)!r} was removed); make the block again")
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
        self._fmi = fmi = self._fmi_class(fmu, self._check)
        self.t = t0
        self.needs_initial_event = False
        self._thaw()
        self._in = self._groups(self.in_ports, True)
        self._out = self._groups(self.out_ports, False)
        # model exchange: discrete inputs may only be set in event mode (diagrams.engine.events makes one)
        self._in_continuous = [g for g in self._in if self.interface == "cs" or g.continuous]
        self._in_discrete = [g for g in self._in if g not in self._in_continuous]
        self.discrete_inputs = bool(self._in_discrete)
        fmi.setup_experiment(self.tolerance, t0)
        self._apply_values()
        fmi.enter_initialization_mode(self.tolerance, t0)
        self._in_init = bool(self._in)  # until the inputs at t0 are set (_leave_init)
        if not self._in_init:
            fmi.exit_initialization_mode()

    def _leave_init(self) -> None:
        """``ExitInitializationMode``, once the inputs at t0 are set (an FMU with inputs waits in
        initialization mode for them, so that what it calculates from them at t0 sees their values)."""
        if self._in_init:
            self._in_init = False
            try:
                self._fmi.exit_initialization_mode()
            except Exception:
                self.stop()  # as a failed start: the instance freed at once
                raise

    def _groups(self, ports, write):
        by_type: dict[tuple, list] = {}
        for p, (_, vs) in enumerate(ports):
            offset = 0
            for var in vs:
                key = (var.type, var.variability == "continuous")
                by_type.setdefault(key, []).append((var, (p, offset, self.size(var))))
                offset += self.size(var)
        return [Group(self._fmi, t, [v for v, _ in items], write, [e[2] for _, e in items],
                       [e for _, e in items]) for (t, _), items in by_type.items()]

    def _apply_values(self):
        """Start values and parameters, before initialisation mode (FMI 3.0 structural parameters
        in configuration mode)."""
        values = {**self.start_values, **self.parameter_values}
        structural = {n: v for n, v in values.items() if self.by_name[n].causality == "structuralParameter"}
        if structural:
            self._fmi.configure(lambda: self._set_values(structural))
            values = {n: v for n, v in values.items() if n not in structural}
        self._set_values(values)

    def _set_values(self, values):
        """Set ``values`` ({name: value or list of its values}), one call per type."""
        by_type: dict[str, list] = {}
        for name in values:
            var = self.by_name[name]
            by_type.setdefault(var.type, []).append(var)
        for vtype, vs in by_type.items():
            if vtype not in self._fmi.types:
                raise BlockError(f"FMU {self.path.name!r}: cannot set {vs[0].name!r} of type {vtype}")
            g = Group(self._fmi, vtype, vs, True, [self.size(v) for v in vs])
            flat = [x for var in vs for x in self._values_of(var, values[var.name])]
            for i, val in enumerate(flat):
                g.values[i] = g.convert(val)
            self._check(g.call(self.c), g.name)

    def _values_of(self, var, value) -> list:
        """``value`` as the list of the variable's values, as many as it holds (ParameterError otherwise)."""
        flat = list(value) if isinstance(value, (list, tuple)) else [value]
        n = self.size(var)
        if len(flat) != n:
            raise ParameterError(f"FMU {self.path.name!r}: {var.name} holds {n} value{'s' * (n != 1)} "
                                 f"(its dimensions), got {len(flat)}")
        return flat

    def stop(self) -> None:
        """Terminate and free the instance (the unpacked files stay, for the next start)."""
        fmu, fmi, self.fmu, self._fmi = getattr(self, "fmu", None), getattr(self, "_fmi", None), None, None
        if fmu is not None:
            fmi = fmi or self._fmi_class(fmu, self._check)
            try:  # not in initialization mode, nor after an error (the standard allows FreeInstance only)
                if not self._in_init and not self._failed:
                    fmi.terminate()
            except Exception:  # noqa: BLE001 - an FMU in error may refuse; free it anyway
                pass
            self._in_init = self._failed = False
            try:
                fmi.free_instance()
            finally:
                release(fmu)
                fmu.freeLibrary()

    def close(self) -> None:
        """Stop, and remove the unpacked files (the block cannot start again)."""
        self.stop()
        self.unpacked.close()

    def __del__(self):
        try:
            self.stop()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass

    # -- errors ----------------------------------------------------------------------
    def _check(self, status, function):
        if status is not None and status > 1:
            self._fail(function, status)

    def _fail(self, function, status):
        self._failed = status >= 3  # fmi<N>Error or Fatal: only FreeInstance may follow
        log = "; ".join(list(self.log)[-10:]) or "no log message"
        label = STATUS[status] if 0 <= status < len(STATUS) else f"illegal status {status}"
        raise FmuError(f"FMU {self.fmu.instanceName if self.fmu else self.path.name!r}: {function} returned "
                       f"{label} at t = {self.t:g} s; FMU log: {log}")

    # -- values ----------------------------------------------------------------------
    def input_placeholder(self, port):
        """None: an input not computed yet is not set (the FMU keeps the value it has; the outputs
        asked for then do not depend on it)."""
        return None

    def _set_inputs(self, u, groups=None):
        for up in u:
            if up is None:  # an input not computed yet (input_placeholder): only the others are set
                return self._set_known_inputs(u, groups)
        for g in self._in if groups is None else groups:
            vals, i, conv = g.values, 0, g.convert
            for p, offset, size in g.entries:
                up = u[p]
                try:
                    for j in range(offset, offset + size):
                        vals[i] = conv(up[j])
                        i += 1
                except (ValueError, TypeError) as exc:
                    raise FmuError(f"FMU {self.fmu.instanceName!r}: input {self.in_ports[p][0]!r} at t = "
                                   f"{self.t:g} s: {exc}") from None
            self._check(g.call(self.c), g.name)

    def _set_known_inputs(self, u, groups):
        """The inputs of ``u`` that are not None, one FMI call per variable's type."""
        for g in self._in if groups is None else groups:
            for var, (p, offset, size) in zip(g.vars, g.entries):
                if u[p] is not None:
                    one = Group(self._fmi, var.type, [var], True, [size], [(0, offset, size)])
                    self._set_inputs((u[p],), [one])

    def _get_outputs(self):
        out = [[] for _ in self.out_ports]
        for g in self._out:
            self._check(g.call(self.c), g.name)
            vals, i, fix = g.values, 0, g.from_c
            for p, _, size in g.entries:  # a ctypes slice: Python floats, ints or bools, of the C values exactly
                out[p].extend(vals[i:i + size] if fix is None else map(fix, vals[i:i + size]))
                i += size
        return tuple(out)

    # -- the end of the simulation (terminateSimulation) -----------------------------------
    def _freeze(self, t: float, message: str) -> None:
        """The FMU ended the simulation; its values are valid at ``t``: from now on nothing is set
        (:meth:`_frozen_point` stands in for :meth:`_set_point`)."""
        self._t_stop, self._stop_message, self._dx_fresh = t, message, False
        self._set_point = self._frozen_point

    def _thaw(self) -> None:
        """Running again (a new start, or a snapshot from before the end restored)."""
        self._t_stop, self._stop_message = inf, None
        self.__dict__.pop("_set_point", None)

    def _frozen_point(self, t, x, u) -> None:
        """:meth:`_set_point` once the FMU ended the simulation: nothing is set; a time other than the end's
        ends the run."""
        self._stopped_at(t)

    def _stopped_at(self, t) -> None:
        """After the FMU ended the simulation at ``_t_stop``: nothing at ``t`` = that time; any other time
        ends the run (:class:`~blocks.TerminateSimulation`)."""
        if abs(t - self._t_stop) > 1e-9 * max(1.0, abs(t)):
            raise TerminateSimulation(self._stop_message)

    def _terminate_message(self, where: str) -> str:
        return (f"FMU {self.fmu.instanceName!r} ended the simulation {where} (terminateSimulation); "
                f"FMU log: {'; '.join(list(self.log)[-10:]) or 'none'}")

    # -- checks (blocks.testing.check_block) ---------------------------------------------
    def own_checks(self) -> list:
        """What :func:`blocks.testing.check_block` checks of an FMU beyond every block's contract
        (:mod:`.checks`: hidden dependencies, derivative links, directional derivatives, FMU state, a run
        alone)."""
        return fmu_checks(self)

    def input_ranges(self) -> dict:
        """Where :func:`~blocks.testing.check_block` draws the inputs: [-1, 1] within each variable's
        min/max and its type's range, an Enumeration among its items, fresh texts and bytes."""
        return input_ranges(self)

    # -- rolling back (FMU state) -----------------------------------------------------
    @property
    def can_roll_back(self) -> bool:
        return bool(self.kind.canGetAndSetFMUstate)

    def get_state(self):
        """A snapshot of the FMU (``GetFMUstate``), with the block's time (and whether it had ended the
        simulation); free it with :meth:`free_state`."""
        if not self.can_roll_back:
            raise FmuError(f"FMU {self.path.name!r} cannot get and set its state (canGetAndSetFMUstate is false)")
        self._leave_init()  # a snapshot of a started FMU, with the inputs set so far
        return (self._fmi.get_fmu_state(), self.t, self._t_stop, self._stop_message)

    def set_state(self, snapshot) -> None:
        """Roll the FMU back to a snapshot of :meth:`get_state`."""
        self._fmi.set_fmu_state(snapshot[0])
        self.t = snapshot[1]
        if snapshot[2] == inf:
            self._thaw()
        else:
            self._freeze(snapshot[2], snapshot[3])

    def free_state(self, snapshot) -> None:
        if self.fmu is not None:
            self._fmi.free_fmu_state(snapshot[0])









