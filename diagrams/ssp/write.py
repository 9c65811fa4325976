"""``export_ssp``: a diagram as one SSP 1.0 archive (``SystemStructure.ssd`` at the root, the FMUs and
parameter sets under ``resources/``) that other co-simulation tools run.

* every :class:`fmus.FmuBlock` becomes a component with its own FMU file (``resources/<block>.fmu``, the
  block's name made a safe, unique file name: :mod:`.entries`; the SSD names the component as the block is),
  its ``implementation`` its interface (CoSimulation or ModelExchange), its co-simulation step, where it
  has its own, an ``osp:StepSizeHint`` annotation;
* every block with equations (a :class:`~blocks.symbolic.SymbolicBlock`, or a library block whose
  ``as_symbolic()`` gives them: Gain, Sum, Constant, Unicycle...) is exported with :func:`fmus.export_fmu`
  (Co-Simulation and Model Exchange in one FMU; ``plants`` chooses the implementation the SSD asks for,
  discrete blocks included): the FMU's state start values are the block's initial state and its
  parameter defaults the block's parameters, so a tool that applies no parameter set still runs the
  diagram's values; the CS internal RK4 step is ``dt``;
* a block without equations (a Python-only block) is refused by name: it has no FMU export;
* a subsystem (a :class:`~diagrams.Diagram` inside the diagram) becomes a nested ``ssd:System`` whose
  connectors are its exposed ports;
* connectors are typed (``ssc:Real`` with the FMU variable's unit, ``ssc:Integer``, ``ssc:Boolean``):
  a vector port maps to the FMU's scalar names (``q[1]``, ``q[2]``...), one connection per element; a
  wire between ports of different units (made with ``check_units=False``) carries the value unchanged,
  so its connection says ``suppressUnitConversion="true"``;
* parameter values (an FmuBlock's ``parameters=``/``start=``, an exported block's parameters) are one
  ``resources/<block>.ssv`` parameter set per component, all named ``parameter_set``, bound to the
  component by ``source=`` (libcosim applies the first set of each component; Ecos applies them when
  ``init(parameter_set=<that name>)`` asks);
* a block's, the system's or the parameter set's name that XML 1.0 cannot hold (a control character) is
  refused naming it (:mod:`fmus.export.xml_text`);
* the default experiment (start, stop) and the master step as the Open Simulation Platform's
  ``osp:FixedStepAlgorithm baseStepSize`` annotation (SSP 1.0 has no standard element for it);
* ``ssd:Units`` with the definitions (SI exponents, factor, offset) the FMUs give for the units used.

The SSD and every SSV are validated against the SSP 1.0 schemas (:mod:`.schema`) before the archive
is written. ``diagrams`` imports ``fmus`` only here, inside the functions.
"""

from __future__ import annotations

import dataclasses
import os
import tempfile
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from xml.etree import ElementTree as ET

from ..graph import Diagram
from .common import OSP, SspError, register_prefixes, scalar_names, tag
from .entries import entry_stems
from .parameters import SSV_TYPES, parameter_set
from .schema import validate
from .units import units_of_fmu, write_units

__all__ = ["export_ssp", "IMPLEMENTATIONS"]

IMPLEMENTATIONS = {"cs": "CoSimulation", "me": "ModelExchange"}
_CONNECTOR_TYPES = {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean"}


@dataclasses.dataclass
class _Component:
    path: tuple[str, ...]  # block names from the top system down
    fmu: object  # an FmuBlock (the diagram's own, or one made from the FMU exported for a block with equations)
    source: str  # resources/...fmu inside the archive
    file: Path  # the FMU file to copy in
    interface: str
    values: list  # (name, type, value, unit) for the parameter set
    step: float | None  # the component's own communication step, if it has one


def _refuse(path, block, why: str):
    raise SspError(f"block {'/'.join(path)!r} ({block.describe()}) cannot go into an SSP: only FmuBlocks and "
                   f"blocks with equations (as_symbolic()) do; {why}")


def _component_paths(diagram: Diagram, prefix: tuple = ()):
    """The path of every component (a block that is no subsystem), in the diagram's order."""
    for name, block in diagram.blocks.items():
        if isinstance(block, Diagram):
            yield from _component_paths(block, prefix + (name,))
        else:
            yield prefix + (name,)


def _collect(diagram: Diagram, prefix: tuple, plants: str, jobs: list, comps: dict, stems: dict):
    """Walk the diagram: FmuBlocks now, blocks with equations as export jobs, anything else refused; a
    name XML cannot hold refused first."""
    from fmus.export.xml_text import xml_problem
    from fmus.importer.block import FmuBlock

    for name, block in diagram.blocks.items():
        path = prefix + (name,)
        problem = xml_problem(name)
        if problem:
            raise SspError(f"block {'/'.join(path)!r}: its name {problem}, so the SSD cannot name it; rename the block")
        if isinstance(block, Diagram):
            _collect(block, path, plants, jobs, comps, stems)
        elif isinstance(block, FmuBlock):
            for pname, vs in block.in_ports + block.out_ports:
                arrays = [v.name for v in vs if getattr(v, "dimensions", None)]
                if arrays:
                    _refuse(path, block, f"its variable {arrays[0]!r} is an FMI 3.0 array, which SSP 1.0 "
                                         "connectors cannot carry")
            values = [(n, block.by_name[n].type, v, block.by_name[n].unit)
                      for n, v in {**block.start_values, **block.parameter_values}.items()]
            own = block.sample_time if block.interface == "cs" else None
            comps[path] = _Component(path, block, f"resources/{stems[path]}.fmu", block.path,
                                     block.interface, values, own)
        elif block.as_symbolic() is not None:
            jobs.append((path, block))
        else:
            _refuse(path, block, f"a {type(block).__name__} has no equations (it runs in Python only), so no FMU")


def _export_plants(jobs, comps, stems, plants, fmi_version, t0, t_end, dt, folder: Path):
    from blocks.symbolic import SymbolicSystem
    from fmus import FmuBlock, export_fmu

    def build(job):
        path, block = job
        target = folder / "plants" / f"{stems[path]}.fmu"  # unique as the entries are
        target.parent.mkdir(parents=True, exist_ok=True)
        system = SymbolicSystem.of_block(block)
        export_fmu(system, target, fmi_version, ("cs", "me"), start_time=t0, stop_time=t_end,
                   step_size=dt, internal_step=dt, work_dir=folder)
        fmu = FmuBlock(target, interface=plants, vectors=True)
        values = [(p.name, "Real", p.default, p.unit) for p in system.parameters]
        return _Component(path, fmu, f"resources/{stems[path]}.fmu", target, plants, values, None)

    with ThreadPoolExecutor(max_workers=min(2, max(1, len(jobs)))) as pool:
        for comp in pool.map(build, jobs):
            comps[comp.path] = comp


def _unit(var) -> str | None:
    from fmus.importer.variables import declared_unit

    return var.unit or declared_unit(var)


def _connector(parent, name: str, kind: str, var_type: str | None, unit: str | None):
    c = ET.SubElement(parent, tag("ssd:Connector"), name=name, kind=kind)
    ctype = _CONNECTOR_TYPES.get(SSV_TYPES.get(var_type or "Real", "Real"), "Real")
    attrs = {"unit": unit} if ctype == "Real" and unit else {}
    ET.SubElement(c, tag(f"ssc:{ctype}"), attrs)


def _annotation(parent, xml_tag: str, **attrs):
    anns = ET.SubElement(parent, tag("ssd:Annotations"))
    ann = ET.SubElement(anns, tag("ssc:Annotation"), type=OSP[0])
    return ET.SubElement(ann, f"{{{OSP[1]}}}{xml_tag}", {k: str(v) for k, v in attrs.items()})


class _Writer:
    def __init__(self, comps, parameter_set_name: str, dt: float):
        self.comps, self.set_name, self.dt = comps, parameter_set_name, dt
        self.files: dict[str, bytes] = {}
        self.units: dict = {}

    def ports(self, block, path) -> dict:
        """{(kind, port name): [(scalar name, FMI type, unit)]} of an element."""
        if isinstance(block, Diagram):
            out = {}
            for pname, targets in block.exposed_inputs.items():
                inner = self.ports(block.blocks[targets[0][0]], path + (targets[0][0],))[("in", targets[0][1])]
                size = len(inner)
                out[("in", pname)] = [(n, t, u) for n, (_, t, u) in zip(scalar_names(pname, None, size), inner)]
            for pname, (b, p) in block.exposed_outputs.items():
                inner = self.ports(block.blocks[b], path + (b,))[("out", p)]
                out[("out", pname)] = [(n, t, u) for n, (_, t, u) in zip(scalar_names(pname, None, len(inner)), inner)]
            return out
        fmu = self.comps[path].fmu
        out = {("in", n): [(v.name, v.type, _unit(v)) for v in vs] for n, vs in fmu.in_ports}
        out.update({("out", n): [(v.name, v.type, _unit(v)) for v in vs] for n, vs in fmu.out_ports})
        return out

    def system(self, parent, diagram: Diagram, path: tuple, name: str):
        system = ET.SubElement(parent, tag("ssd:System"), name=name)
        if path and (diagram.exposed_inputs or diagram.exposed_outputs):
            cons = ET.SubElement(system, tag("ssd:Connectors"))
            for (kind, _), scalars in self.ports(diagram, path).items():
                for n, t, u in scalars:
                    _connector(cons, n, "input" if kind == "in" else "output", t, u)
        elements = ET.SubElement(system, tag("ssd:Elements"))
        for bname, block in diagram.blocks.items():
            if isinstance(block, Diagram):
                self.system(elements, block, path + (bname,), bname)
            else:
                self.component(elements, self.comps[path + (bname,)], bname)
        self.connections(system, diagram, path)
        return system

    def component(self, parent, comp: _Component, name: str):
        el = ET.SubElement(parent, tag("ssd:Component"), name=name, type="application/x-fmu-sharedlibrary",
                           source=comp.source, implementation=IMPLEMENTATIONS[comp.interface])
        cons = ET.SubElement(el, tag("ssd:Connectors"))
        fmu = comp.fmu
        defined = units_of_fmu(fmu.md)
        for kind, ports in (("input", fmu.in_ports), ("output", fmu.out_ports)):
            for _, vs in ports:
                for v in vs:
                    unit = _unit(v)
                    _connector(cons, v.name, kind, v.type, unit)
                    if unit in defined:
                        self.units[unit] = defined[unit]
        if comp.values:
            source = comp.source[: -len(".fmu")] + ".ssv"
            ssv = parameter_set(self.set_name, comp.values)
            ET.indent(ssv)
            data = ET.tostring(ssv, xml_declaration=True, encoding="UTF-8")
            validate(data, "ssv", source)
            self.files[source] = data
            binds = ET.SubElement(el, tag("ssd:ParameterBindings"))
            ET.SubElement(binds, tag("ssd:ParameterBinding"), source=source)
        if comp.step is not None and abs(comp.step - self.dt) > 1e-15 * max(1.0, self.dt):
            _annotation(el, "StepSizeHint", value=repr(comp.step))

    def connections(self, system, diagram: Diagram, path: tuple):
        rows = []

        def names(bname, kind, pname):
            return [n for n, _, _ in self.ports(diagram.blocks[bname], path + (bname,))[(kind, pname)]]

        def units(bname, kind, pname):
            return [u for _, _, u in self.ports(diagram.blocks[bname], path + (bname,))[(kind, pname)]]

        for (db, dp), (sb, sp) in diagram.connections.items():
            for a, b, ua, ub in zip(names(sb, "out", sp), names(db, "in", dp), units(sb, "out", sp),
                                    units(db, "in", dp)):
                row = dict(startElement=sb, startConnector=a, endElement=db, endConnector=b)
                if ua and ub and ua != ub:  # wired as is in the diagram (check_units=False): no conversion
                    row["suppressUnitConversion"] = "true"
                rows.append(row)
        if path:
            own = self.ports(diagram, path)
            for pname, targets in diagram.exposed_inputs.items():
                outer = [n for n, _, _ in own[("in", pname)]]
                for b, p in targets:
                    for a, c in zip(outer, names(b, "in", p)):
                        rows.append(dict(startConnector=a, endElement=b, endConnector=c))
            for pname, (b, p) in diagram.exposed_outputs.items():
                outer = [n for n, _, _ in own[("out", pname)]]
                for a, c in zip(names(b, "out", p), outer):
                    rows.append(dict(startElement=b, startConnector=a, endConnector=c))
        if rows:
            cons = ET.SubElement(system, tag("ssd:Connections"))
            for row in rows:
                ET.SubElement(cons, tag("ssd:Connection"), row)


def export_ssp(diagram: Diagram, path, dt: float, t_end: float, t0: float = 0.0, *, plants: str = "cs",
               fmi_version: str = "2.0", name: str | None = None, parameter_set_name: str = "parameters",
               work_dir=None) -> Path:
    """Write ``diagram`` as the SSP archive ``path`` and return the path (see the module docstring).

    dt, t_end, t0 : the master step and the default experiment (s); exported plants get ``dt`` as their
        default and internal step.
    plants : the implementation asked for the exported blocks: "cs" (Co-Simulation, what libcosim and
        Ecos run) or "me" (Model Exchange: integrated with the rest of the diagram, as the native block is).
    fmi_version : of the exported plants ("2.0" or "3.0"; libcosim runs 2.0 only).
    name : the SSD's and the top system's name (default: the diagram's name, else the file's stem).
    parameter_set_name : the name of every component's parameter set.
    work_dir : where exported plants are built (a temporary folder if None).
    """
    if not isinstance(diagram, Diagram):
        raise SspError(f"export_ssp needs a Diagram, got {type(diagram).__name__}")
    if plants not in IMPLEMENTATIONS:
        raise SspError(f"plants = {plants!r} must be 'cs' or 'me'")
    if not (float(dt) > 0 and float(t_end) > float(t0)):
        raise SspError(f"need dt > 0 and t_end > t0 (got dt = {dt!r}, t0 = {t0!r}, t_end = {t_end!r})")
    path = Path(path)
    if not path.parent.is_dir():
        raise SspError(f"cannot write {path}: directory {path.parent} does not exist")
    from fmus.export.xml_text import xml_problem

    title = name or diagram.name or path.stem
    for what, text in (("the system's name", title), ("parameter_set_name", parameter_set_name)):
        problem = xml_problem(text)
        if problem:
            raise SspError(f"{what} {text!r} {problem}")
    register_prefixes()
    jobs, comps = [], {}
    stems = entry_stems(_component_paths(diagram))
    _collect(diagram, (), plants, jobs, comps, stems)
    with tempfile.TemporaryDirectory(dir=work_dir, prefix="ssp-") as tmp:
        if jobs:
            _export_plants(jobs, comps, stems, plants, fmi_version, float(t0), float(t_end), float(dt), Path(tmp))
        writer = _Writer(comps, parameter_set_name, float(dt))
        root = ET.Element(tag("ssd:SystemStructureDescription"), version="1.0", name=title,
                          generationTool="formation-cosim diagrams.ssp")
        writer.system(root, diagram, (), title)
        if writer.units:
            write_units(ET.SubElement(root, tag("ssd:Units")), writer.units)
        experiment = ET.SubElement(root, tag("ssd:DefaultExperiment"), startTime=repr(float(t0)),
                                   stopTime=repr(float(t_end)))
        algorithm = _annotation(experiment, "Algorithm")
        ET.SubElement(algorithm, f"{{{OSP[1]}}}FixedStepAlgorithm", baseStepSize=repr(float(dt)))
        ET.indent(root)
        ssd = ET.tostring(root, xml_declaration=True, encoding="UTF-8")
        validate(ssd, "ssd", "SystemStructure.ssd")
        partial = path.with_name(path.name + ".part")
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("SystemStructure.ssd", ssd)
            for comp in comps.values():
                z.write(comp.file, comp.source)
            for name_, data in writer.files.items():
                z.writestr(name_, data)
        os.replace(partial, path)
    return path
