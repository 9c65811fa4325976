"""``load_ssp``: an SSP 1.0 archive (or an ``.ssd`` file beside its resources) as a diagram, read liberally,
as tools write them (OMSimulator, the reference SSP tool, writes all of what follows; the SSP 1.0
standard says how each resolves):

* components (``application/x-fmu-sharedlibrary``) become :class:`fmus.FmuBlock` s, one port per FMU
  variable, named as the FMU names it (``q[1]``); ``implementation`` is honoured (CoSimulation -> "cs",
  ModelExchange -> "me", any -> the FMU's own choice); a connector of kind output that is not an FMU
  output is recorded with ``observe=``;
* an FMU input that no connection drives keeps its start value (the parameter set's, else the FMU's):
  a :class:`blocks.Constant` named ``<component>_<input>_start`` feeds it;
* nested ``ssd:System`` s become subsystems whose system connectors are exposed ports; the top system's
  input connectors become :class:`blocks.Constant` blocks of their parameter value (0 if none), its
  output connectors exposed outputs;
* connections become wires; an ``ssc:LinearTransformation`` (factor, offset) and a unit conversion
  (connector units differ and ``suppressUnitConversion`` is false; the SSD's ``ssd:Units`` and the
  FMUs' own unit definitions give each unit's factor and offset) become a :class:`blocks.Gain` and/or
  :class:`blocks.Offset` on the wire (conversion first, then the transformation, as the standard says);
* parameter values: ``ssd:ParameterBinding`` s with inline ``ssv:ParameterSet`` s or ``.ssv`` files by
  ``source=`` (relative to the SSD), a ``prefix``, and parameter mappings (inline or ``.ssm`` by
  ``source=``, with linear transformations); later bindings of one element win over earlier ones, and a
  value given at a higher level of the hierarchy wins over a lower one's (``B.C.P2`` set on system A
  wins over ``P2`` on component C); a system parameter connector wired to a component's parameter
  passes its value on (with the wire's transformation); names matching no variable are ignored, as the
  standard says (and named in a warning);
* the default experiment: ``startTime``/``stopTime``; the master step from a tool's annotation (any
  ``baseStepSize`` or ``stepSize`` attribute in the DefaultExperiment's or the system's annotations:
  libcosim's ``osp:FixedStepAlgorithm``, OMSimulator's ``oms:FixedStepMaster``), else the caller's
  ``dt``, else the smallest default step of the FMUs; a component's own step from ``osp:StepSizeHint``.

What is not supported is refused with the element named: signal dictionaries, components that are not
FMUs, ``sourceBase="component"``, Boolean/Integer/Enumeration mapping transformations, ``inout``
connectors, a wire from a system input straight to a system output, calculated-parameter propagation.
The returned diagram carries ``diagram.experiment = {"t0", "t_end", "dt"}``.

The archive is read as hostile (:mod:`blocks.untrusted`): checked from its central directory and unpacked
within ``limits`` (one budget for the SSP and every FMU it holds); every XML file bounded and without a
document type; every reference (a component's ``source``, a ParameterBinding's or ParameterMapping's
``source``) resolved inside the archive after normalisation, or refused naming it without looking at what
lies outside (``allow_outside=True`` reads files outside: absolute paths and ``file:`` URIs of the user's
own); every number of the experiment, the annotations, the transformations and the units a finite number,
the step positive, refused naming the attribute; the run the experiment asks for checked as ``simulate``
checks it (:func:`diagrams.engine.limits.check_times`, :func:`~diagrams.engine.limits.check_log_size`,
:func:`~diagrams.engine.limits.check_steps`:
:class:`~diagrams.errors.RunRequestError`). Systems nest at most :data:`DEEPEST` levels. The unpacked
folder lives as long as the FMUs loaded from it (an export of the diagram copies them from there), and
goes at exit or on SIGTERM; on any error everything made is removed before the error is raised.
"""

from __future__ import annotations

import difflib
import warnings
import zipfile
from pathlib import Path
from types import SimpleNamespace

from blocks import BlockError, Constant, Gain, Offset
from blocks.untrusted.archive import Archive, ArchiveError, resolve
from blocks.untrusted.limits import Budget, size
from blocks.untrusted.scratch import Scratch
from blocks.untrusted.shown import one_line, shown
from blocks.untrusted.xml import XmlError, parse, read

from ..engine.compile import Signal
from ..engine.limits import check_log_size, check_steps, check_times
from ..errors import DiagramError, RunRequestError
from ..graph import Diagram, flatten
from .common import NS, SspError, number, tag
from .parameters import apply_mapping, read_mapping, read_parameter_set
from .schema import validate as check_schema
from .units import conversion, read_units, units_of_fmu

__all__ = ["load_ssp", "DEEPEST"]

#: levels of nested systems at most
DEEPEST = 64

_FMU_TYPE = "application/x-fmu-sharedlibrary"
_IMPLEMENTATION = {"CoSimulation": "cs", "ModelExchange": "me", "any": "auto", None: "auto"}
_GEOMETRY = {"ElementGeometry", "SystemGeometry", "GraphicalElements", "Annotations", "ConnectorGeometry",
             "ConnectionGeometry"}


def _local(el) -> str:
    return el.tag.rpartition("}")[2]


def _prefixed(el) -> str:
    uri = el.tag[1:].partition("}")[0]
    prefix = next((p for p, u in NS.items() if u == uri), None)  # a tool's namespace: the local name
    return f"{prefix}:{_local(el)}" if prefix else _local(el)


def _parse(data: bytes, name: str, limit: int):
    try:
        return parse(data, limit)
    except XmlError as exc:
        raise SspError(f"{name}: {exc}") from None


def _step_from_annotations(*elements) -> float | None:
    for el in elements:
        if el is None:
            continue
        anns = el.find("ssd:Annotations", NS)
        if anns is None:
            continue
        for node in anns.iter():
            for key in ("baseStepSize", "stepSize"):
                if node.get(key) is not None:
                    return number(node.get(key), f"{_prefixed(node)} {key}", positive=True)
    return None


class _Loader:
    def __init__(self, folder: Path, validate: bool, units: dict, budget: Budget, allow_outside: bool,
                 scratch: Scratch | None):
        self.folder, self.validate, self.units = folder, validate, units
        self.budget, self.allow_outside, self.scratch = budget, allow_outside, scratch
        self.ignored: list[str] = []
        self.fmu_steps: list[float] = []
        self.step: float | None = None
        self.blocks: list = []  # the FmuBlocks made, closed if the load fails
        self.validated: set[Path] = set()  # FMU files validated already (one file, one validation)

    # -- files -----------------------------------------------------------------------------
    def resolve(self, source, where: str, what: str) -> Path:
        """The file a reference of the SSD names (relative to the SSD, inside the archive), or SspError
        naming it (:func:`blocks.untrusted.archive.resolve`)."""
        try:
            return resolve(self.folder, source, outside=self.allow_outside)
        except ArchiveError as exc:
            text, prefix = str(exc), f"reference {shown(source)}"
            text = f"{what} {shown(source)}{text[len(prefix):]}" if text.startswith(prefix) else f"{what}: {text}"
            if text.endswith("points outside the archive"):
                text += "; load_ssp(..., allow_outside=True) reads files outside it"
            raise SspError(f"{where}: {text}") from None

    def read_file(self, source: str, kind: str, where: str):
        path = self.resolve(source, where, "its file")
        try:
            data = read(path, self.budget.limits.xml)
        except FileNotFoundError:
            raise SspError(f"{where}: {source!r} is not in the archive") from None
        except (XmlError, OSError) as exc:
            raise SspError(f"{where}: {shown(source)}: {exc}") from None
        if self.validate:
            check_schema(data, kind, source)
        return _parse(data, source, self.budget.limits.xml)

    # -- parameters --------------------------------------------------------------------------
    def bindings(self, el, where: str) -> dict:
        """{name relative to ``el``: value} from the element's ParameterBindings (later ones win)."""
        out = {}
        binds = el.find("ssd:ParameterBindings", NS)
        for b in [] if binds is None else binds.findall("ssd:ParameterBinding", NS):
            btype = b.get("type", "application/x-ssp-parameter-set")
            if btype != "application/x-ssp-parameter-set":
                raise SspError(f"{where}: ssd:ParameterBinding of type {btype!r} is not supported")
            if b.get("sourceBase", "SSD") != "SSD":
                raise SspError(f"{where}: ssd:ParameterBinding with sourceBase={b.get('sourceBase')!r} is not "
                               "supported (only sources relative to the SSD)")
            if b.get("source"):
                root = self.read_file(b.get("source"), "ssv", where)
                values = read_parameter_set(root, b.get("source"))
            else:
                inline = b.find("ssd:ParameterValues/ssv:ParameterSet", NS)
                values = {} if inline is None else read_parameter_set(inline, where)
            prefix = b.get("prefix", "")
            if prefix:
                values = {n[len(prefix):]: v for n, v in values.items() if n.startswith(prefix)}
            m = b.find("ssd:ParameterMapping", NS)
            if m is not None:
                if m.get("sourceBase", "SSD") != "SSD":
                    raise SspError(f"{where}: ssd:ParameterMapping with sourceBase={m.get('sourceBase')!r} is not "
                                   "supported")
                if m.get("source"):
                    mroot = self.read_file(m.get("source"), "ssm", where)
                else:
                    mroot = m.find("ssm:ParameterMapping", NS)
                if mroot is not None:
                    values = apply_mapping(values, read_mapping(mroot, m.get("source") or where))
            out.update(values)
        return out

    # -- systems ------------------------------------------------------------------------------
    def system(self, el, path: tuple, inherited: dict, top: bool) -> Diagram:
        name = el.get("name")
        where = f"system {'/'.join(path) or name!r}"
        if len(path) > DEEPEST:
            raise SspError(f"{where}: systems nested more than {DEEPEST} levels deep")
        for child in el:
            if _local(child) not in {"Connectors", "ParameterBindings", "Elements", "Connections"} | _GEOMETRY:
                raise SspError(f"{where}: {_prefixed(child)} is not supported")
        values = {**self.bindings(el, where), **inherited}  # a higher level's value wins
        connectors = self.connectors(el, where, system=True)
        elements = {}
        for child in [] if el.find("ssd:Elements", NS) is None else el.find("ssd:Elements", NS):
            cname = child.get("name")
            if _local(child) not in ("Component", "System"):
                raise SspError(f"{where}: {_prefixed(child)} {cname!r} is not supported")
            if not cname or "." in cname or "/" in cname:
                raise SspError(f"{where}: element name {cname!r} must be non-empty, without '.' or '/'")
            elements[cname] = child
        child_values = {n: {} for n in elements}
        own_values = {}
        connections = [] if el.find("ssd:Connections", NS) is None else el.find("ssd:Connections", NS).findall(
            "ssd:Connection", NS)
        # split the values among the elements (the longest element name that prefixes the parameter's)
        for pname, value in values.items():
            owner = max((n for n in elements if pname.startswith(n + ".")), key=len, default=None)
            if owner is not None:
                child_values[owner][pname[len(owner) + 1:]] = value
            elif pname in connectors:
                own_values[pname] = value
            else:
                self.ignored.append(f"{'/'.join(path + (pname,))}")
        # system parameter connectors wired to element parameters pass their values on
        signal = []
        for c in connections:
            start, end = c.get("startElement"), c.get("endElement")
            kind = connectors.get(c.get("startConnector"), {}).get("kind") if start is None else None
            if start is None and kind in ("parameter", "calculatedParameter"):
                value = own_values.get(c.get("startConnector"))
                if end is None or end not in elements:
                    raise SspError(f"{where}: parameter connection to {end!r}.{c.get('endConnector')!r} is not supported")
                if value is not None:
                    k, b = self.transformation(c, None, None, where)
                    child_values[end].setdefault(c.get("endConnector"), k * value + b)
            else:
                signal.append(c)
        d = Diagram(name)
        built = {}
        for cname, child in elements.items():
            if _local(child) == "System":
                built[cname] = self.system(child, path + (cname,), child_values[cname], top=False)
            else:
                built[cname] = self.component(child, path + (cname,), child_values[cname], signal)
            d.add(cname, built[cname])
        self.wire(d, signal, connectors, built, elements, where, top, own_values)
        self.hold_unconnected(d, built)
        return d

    @staticmethod
    def hold_unconnected(d: Diagram, built: dict) -> None:
        """An FMU input no connection drives keeps its start value (the parameter set's, else the FMU's):
        a Constant block feeds it (the master wants every input driven)."""
        exposed = {t for ts in d.exposed_inputs.values() for t in ts}
        for cname, blk in built.items():
            if isinstance(blk, Diagram):
                continue
            for port, vs in blk.in_ports:
                if (cname, port) in d.connections or (cname, port) in exposed:
                    continue
                value = blk.start_values.get(vs[0].name, vs[0].start)
                hold = f"{cname}_{port}_start".replace(".", "_").replace("/", "_")
                d.add(hold, Constant(_start(value, f"component {cname!r}: input {port!r}")))
                d.connect((hold, "y"), (cname, port), check_units=False)

    def connectors(self, el, where: str, system: bool) -> dict:
        out = {}
        cons = el.find("ssd:Connectors", NS)
        for c in [] if cons is None else cons.findall("ssd:Connector", NS):
            kind = c.get("kind")
            if not c.get("name"):
                raise SspError(f"{where}: an ssd:Connector without a name")
            if kind == "inout":
                raise SspError(f"{where}: connector {c.get('name')!r} of kind 'inout' is not supported")
            unit = None
            for t in c:
                if _local(t) == "Real":
                    unit = t.get("unit")
            out[c.get("name")] = {"kind": kind, "unit": unit}
        return out

    # -- components --------------------------------------------------------------------------
    def component(self, el, path: tuple, inherited: dict, connections):

        name = el.get("name")
        where = f"component {'/'.join(path)!r}"
        ctype = el.get("type", _FMU_TYPE)
        if ctype != _FMU_TYPE:
            raise SspError(f"{where}: ssd:Component of type {ctype!r} is not supported (only FMUs, {_FMU_TYPE})")
        source = el.get("source", "")
        file = self.resolve(source, where, "its FMU") if source else None
        if file is None or not file.is_file():
            raise SspError(f"{where}: its FMU {source!r} is not in the archive")
        implementation = el.get("implementation")
        if implementation not in _IMPLEMENTATION:
            raise SspError(f"{where}: implementation {implementation!r} is not supported")
        from fmus.importer.archive import FmuError, open_fmu

        validate = self.validate and file not in self.validated  # one file, one validation
        try:
            unpacked = open_fmu(file, validate, self.budget, keep=self.scratch)
        except FmuError as exc:
            raise SspError(f"{where}: {exc}") from None
        if validate:
            self.validated.add(file)
        try:
            return self._component(el, path, inherited, connections, where, name, source, implementation, unpacked)
        except BaseException:
            unpacked.close()
            raise

    def _component(self, el, path, inherited, connections, where, name, source, implementation, unpacked):
        from fmus import FmuBlock

        md = unpacked.md
        variables = {v.name: v for v in md.modelVariables}
        self.units = {**units_of_fmu(md), **self.units}
        connectors = self.connectors(el, where, system=False)
        used = {c.get("startConnector") for c in connections if c.get("startElement") == name}
        used |= {c.get("endConnector") for c in connections if c.get("endElement") == name}
        observe = []
        for cname in list(connectors) + sorted(n for n in used if n):
            var = variables.get(cname)
            if var is None:
                near = difflib.get_close_matches(cname, list(variables), n=5)
                raise SspError(f"{where}: unknown connector {cname!r}: the FMU {source!r} has no variable of that name"
                               f"; near names: {', '.join(near) or 'none'}")
            kind = connectors.get(cname, {}).get("kind")
            if cname in used and kind in (None, "output") and var.causality not in ("input", "output"):
                if cname not in observe and any(c.get("startElement") == name and c.get("startConnector") == cname
                                                for c in connections):
                    observe.append(cname)
        values = {**self.bindings(el, where), **inherited}
        parameters, start = {}, {}
        for vname, value in values.items():
            var = variables.get(vname)
            if var is None:
                self.ignored.append("/".join(path) + "." + vname)
            elif var.causality in ("parameter", "structuralParameter"):
                parameters[vname] = value
            else:
                start[vname] = value
        step = None
        anns = el.find("ssd:Annotations", NS)
        if anns is not None:
            for node in anns.iter():
                if _local(node) == "StepSizeHint" and node.get("value"):
                    step = number(node.get("value"), f"{where}: {_prefixed(node)} value", positive=True)
        interface = _IMPLEMENTATION[implementation]
        if step is None and self.step is not None and (interface == "cs" or (interface == "auto" and md.coSimulation)):
            step = self.step
        if md.defaultExperiment is not None and md.defaultExperiment.stepSize:
            self.fmu_steps.append(float(md.defaultExperiment.stepSize))
        try:
            block = FmuBlock(unpacked, interface=interface, parameters=parameters, start=start, step_size=step,
                             observe=observe, validate=self.validate)
        except Exception as exc:
            raise SspError(f"{where}: {one_line(exc)}") from exc
        self.blocks.append(block)
        return block

    def close(self) -> None:
        """After a failure: every FMU unpacked so far removed."""
        for block in self.blocks:
            block.close()
        self.blocks.clear()

    # -- connections --------------------------------------------------------------------------
    def transformation(self, c, start_unit, end_unit, where) -> tuple[float, float]:
        """``(k, b)``: the unit conversion, then the connection's linear transformation."""
        k, b = 1.0, 0.0
        what = (f"{where}: connection {c.get('startElement') or ''}.{c.get('startConnector')} -> "
                f"{c.get('endElement') or ''}.{c.get('endConnector')}")
        suppress = c.get("suppressUnitConversion", "false").strip().lower() in ("true", "1")
        if start_unit and end_unit and start_unit != end_unit and not suppress:
            k, b = conversion(self.units, start_unit, end_unit, what)
        for t in c:
            kind = _local(t)
            if kind == "LinearTransformation":
                f = number(t.get("factor", 1.0), f"{what}: ssc:LinearTransformation factor")
                o = number(t.get("offset", 0.0), f"{what}: ssc:LinearTransformation offset")
                k, b = f * k, f * b + o
            elif kind not in _GEOMETRY:
                raise SspError(f"{what}: {_prefixed(t)} is not supported (only ssc:LinearTransformation)")
        return k, b

    def wire(self, d: Diagram, connections, connectors, built, elements, where, top, own_values):
        def unit(element, connector):
            if element is None:
                return connectors.get(connector, {}).get("unit")
            declared = self.connectors(elements[element], where, False).get(connector, {}).get("unit") \
                if element in elements else None
            if declared:
                return declared
            blk = built[element]
            port = next((p for p in blk.outputs + blk.inputs if p.name == connector), None)
            return None if port is None else port.unit

        exposed_in: dict[str, list] = {}
        for c in connections:
            se, sc, ee, ec = c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector")
            for e, cn in ((se, sc), (ee, ec)):
                if e is not None and e not in elements:
                    raise SspError(f"{where}: connection {se or ''}.{sc} -> {ee or ''}.{ec}: no element named {e!r}")
                if e is None and cn not in connectors:
                    raise SspError(f"{where}: connection {se or ''}.{sc} -> {ee or ''}.{ec}: unknown connector {cn!r} "
                                   f"of the system; its connectors: {', '.join(connectors) or 'none'}")
            if se is None and ee is None:
                raise SspError(f"{where}: connection from system connector {sc!r} straight to system connector "
                               f"{ec!r} is not supported")
            k, b = self.transformation(c, unit(se, sc), unit(ee, ec), where)
            src = None if se is None else (se, sc)
            if (k, b) != (1.0, 0.0):
                src, dst = self.insert(d, src, k, b, ee, ec)
            else:
                dst = None if ee is None else (ee, ec)
            if se is None:  # from the system's own input connector
                exposed_in.setdefault(sc, []).append(dst)
                continue
            if ee is None:
                d.expose_output(ec, src)
                continue
            if dst is not None and src is not None:
                try:
                    d.connect(src, dst, check_units=False)
                except Exception as exc:
                    raise SspError(f"{where}: connection {se}.{sc} -> {ee}.{ec}: {exc}") from exc
        for sc, targets in exposed_in.items():
            if top:
                cname = sc.replace(".", "_")
                d.add(cname, Constant(_start(own_values.get(sc, 0.0), f"{where}: input connector {sc!r}")))
                for t in targets:
                    d.connect((cname, "y"), t, check_units=False)
            else:
                d.expose_input(sc, *targets)

    def insert(self, d: Diagram, src, k: float, b: float, ee, ec):
        """Gain and/or Offset blocks between ``src`` and ``(ee, ec)``; returns the new (src, dst)."""
        base = f"ssp_{ee or 'out'}_{ec}".replace(".", "_").replace("/", "_")
        first = last = None
        if k != 1.0:
            first = last = f"{base}_gain"
            d.add(first, Gain(k))
        if b != 0.0:
            name = f"{base}_offset"
            d.add(name, Offset(b))
            if last is not None:
                d.connect((last, "y"), (name, "u"))
            first = first or name
            last = name
        if src is not None:
            d.connect(src, (first, "u"), check_units=False)
            new_src = (last, "y")
        else:
            new_src = (last, "y")
        dst_after = None if ee is None else (ee, ec)
        if src is None:  # from a system input: the input feeds the first block; the block feeds the target
            if dst_after is not None:
                d.connect(new_src, dst_after, check_units=False)
            return None, (first, "u")
        if ee is None:
            return new_src, None
        return new_src, dst_after


def _start(value, what: str):
    """A start value (a number, a bool, an FMU's start attribute: one number or an FMI 3.0 array's) as what a
    Constant holds; SspError naming ``what`` if it is not numbers."""
    if value is None:
        return 0.0
    if isinstance(value, (bool, int, float)):
        values = [float(value)]
    else:  # an FMU's attribute: numbers, or FMI's Booleans
        booleans = {"true": 1.0, "false": 0.0}
        values = [booleans[v.lower()] if v.lower() in booleans else number(v, f"{what}: start value")
                  for v in str(value).split()] or [0.0]
    for v in values:
        number(v, f"{what}: start value")
    return values[0] if len(values) == 1 else values


def _open(path: Path, budget: Budget) -> tuple[Path, bytes, Scratch | None]:
    """(folder, SSD bytes, the scratch folder it is unpacked in) of an .ssp archive or an .ssd file."""
    if not path.is_file():
        raise SspError(f"no SSP file at {str(path)!r}")
    limit = budget.limits.xml
    if not zipfile.is_zipfile(path):
        try:
            return path.parent, read(path, limit), None
        except (XmlError, OSError) as exc:
            raise SspError(f"{path.name}: {exc}") from None
    try:
        archive = Archive(path, budget)
    except ArchiveError as exc:
        raise SspError(f"{path.name!r}: {exc}") from None
    with archive:
        declared = archive.size_of("SystemStructure.ssd")
        if declared is None:
            raise SspError(f"{path.name!r} is not an SSP: the archive has no SystemStructure.ssd at its root")
        if declared > limit:
            raise SspError(f"{path.name!r}: its SystemStructure.ssd is {size(declared)}, more than the {size(limit)} "
                           f"an XML document may have ({Budget.how_to_raise('xml')})")
        scratch = Scratch(f"ssp-{path.stem}")
        try:
            archive.unpack(scratch.path)
            return scratch.path, read(scratch.path / "SystemStructure.ssd", limit), scratch
        except (ArchiveError, XmlError, OSError) as exc:
            scratch.remove()
            raise SspError(f"{path.name!r}: {exc}") from None
        except BaseException:
            scratch.remove()
            raise


def _experiment(experiment, name: str) -> tuple[float, float | None]:
    """(startTime, stopTime or None) of the ssd:DefaultExperiment, finite numbers."""
    if experiment is None:
        return 0.0, None
    t0 = number(experiment.get("startTime", 0.0), f"{name}: ssd:DefaultExperiment startTime")
    stop = experiment.get("stopTime")
    return t0, (None if not stop else number(stop, f"{name}: ssd:DefaultExperiment stopTime"))


def _check_run(diagram: Diagram, t0: float, t_end: float, dt: float, name: str) -> None:
    """The run the experiment asks for, checked as simulate checks it: finite times, a step no longer than
    the run, a log (of every output, as the Python loop that runs FMUs holds it) that fits in memory, at
    most MAX_STEPS steps."""
    try:
        check_times(t0, t_end, dt)
        flat = flatten(diagram)
        signals = [Signal(b, p.name, p.size, p.unit) for b, blk in flat.blocks.items() for p in blk.outputs]
        check_log_size(SimpleNamespace(signals=signals), (t_end - t0) / dt + 2, None, native=False)
        check_steps((t_end - t0) / dt, dt)
    except RunRequestError as exc:
        raise RunRequestError(f"{name}: its experiment (t0 = {t0:g} s, t_end = {t_end:g} s, dt = {dt:g} s): "
                              f"{exc}") from None


def load_ssp(path, validate: bool = True, dt: float | None = None, allow_outside: bool = False,
             limits=None) -> Diagram:
    """The SSP archive (or ``.ssd`` file) ``path`` as a diagram (see the module docstring).

    validate : check the SSD, SSV and SSM files against the SSP 1.0 schemas and every FMU against the
        FMI rules (``FmuBlock(..., validate=...)``); ``False`` reads what breaks a rule that does not
        stop it running.
    dt : the master step where the SSP gives none (a tool's annotation wins).
    allow_outside : read the files that references name outside the archive (absolute paths, ``..``,
        ``file:`` URIs); by default such a reference is refused, naming it.
    limits : what reading the archive and its FMUs may cost, all of them together
        (:mod:`blocks.untrusted.limits`), e.g. ``{"unpacked": 4 << 30}``.

    Errors are one line: :class:`SspError` (a :class:`~diagrams.errors.DiagramError`) naming the file,
    element or reference, or :class:`~diagrams.errors.RunRequestError` for a run that cannot be done.
    """
    path = Path(path)
    budget = Budget.of(limits)
    folder, data, scratch = _open(path, budget)
    loader = None
    name = f"{path.name}: SystemStructure.ssd" if scratch is not None else path.name
    try:
        try:
            root = _parse(data, name, budget.limits.xml)
            if root.tag != tag("ssd:SystemStructureDescription"):
                raise SspError(f"{name}: the root element is {shown(root.tag)}, not ssd:SystemStructureDescription")
            if validate:
                check_schema(data, "ssd", name)
            system = root.find("ssd:System", NS)
            if system is None:
                raise SspError(f"{name}: no ssd:System element")
            loader = _Loader(folder, validate, read_units(root.find("ssd:Units", NS)), budget, allow_outside, scratch)
            experiment = root.find("ssd:DefaultExperiment", NS)
            loader.step = _step_from_annotations(experiment, system)
            if loader.step is None and dt is not None:
                loader.step = number(dt, "dt", positive=True)
            diagram = loader.system(system, (), {}, top=True)
            step = loader.step or (min(loader.fmu_steps) if loader.fmu_steps else None)
            if step is None:
                raise SspError(f"{path.name}: no step size in the SSP or its FMUs; pass load_ssp(..., dt=...)")
            t0, t_end = _experiment(experiment, name)
            t_end = t0 + 1.0 if t_end is None else t_end
            _check_run(diagram, t0, t_end, step, path.name)
        except (SspError, RunRequestError):
            raise
        except DiagramError as exc:  # the diagram's own (a wire it refuses): one line naming it already
            raise SspError(f"{path.name}: {one_line(exc)}") from None
        except (BlockError, ArchiveError, XmlError, ValueError, TypeError, KeyError, IndexError, AttributeError,
                OverflowError, ZeroDivisionError, RecursionError) as exc:  # what no check above foresaw
            raise SspError(f"{path.name}: {type(exc).__name__}: {one_line(exc)}") from None
    except BaseException:
        if loader is not None:
            loader.close()
        if scratch is not None:
            scratch.remove()
        raise
    if loader.ignored:
        warnings.warn(f"{path.name}: parameter values matching no variable, ignored as the SSP standard says: "
                      f"{', '.join(loader.ignored)}", stacklevel=2)
    diagram.experiment = {"t0": t0, "t_end": t_end, "dt": step}
    return diagram
