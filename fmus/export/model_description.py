"""modelDescription.xml (FMI 2.0 or 3.0) and, for FMI 3.0, buildDescription.xml of an exported system.

Both versions describe the same layout (see :mod:`.layout`); they differ in spelling: FMI 2.0 writes a
``<ScalarVariable>`` with a ``<Real>`` child and refers to variables by 1-based position, FMI 3.0 writes a
``<Float64>`` and refers to them by value reference. :data:`_DIALECTS` holds those differences.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence
from xml.sax.saxutils import escape as _xml_escape

from blocks.symbolic import Dependency, SymbolicSystem

from .identity import GENERATION_TOOL
from .layout import Layout, Var
from .units import base_units

__all__ = ["model_description", "build_description"]


@dataclass(frozen=True)
class _Dialect:
    """How one FMI version spells the model description."""

    token: str  # the attribute that holds the token
    root_extra: str  # attributes of <fmiModelDescription> only this version has
    capabilities: str  # the capability flags both interfaces share
    model_exchange: str  # the interface's own attributes
    co_simulation: str
    source_files: bool  # <SourceFiles> inside each interface (FMI 2.0) or buildDescription.xml (3.0)
    variable: str  # "ScalarVariable" with a <Real> child, or the type element itself
    by_position: bool  # variables referred to by 1-based position (FMI 2.0) or by value reference
    outputs: tuple[str, str, str]  # (group element or "", element, indentation) for outputs
    derivatives: tuple[str, str, str]
    initial_unknowns: tuple[str, str, str]


_DIALECTS = {
    "2.0": _Dialect(
        token="guid", root_extra=' numberOfEventIndicators="0"',
        capabilities=('canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" '
                      'canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" '
                      'needsExecutionTool="false"'),
        model_exchange='completedIntegratorStepNotNeeded="true"',
        co_simulation=('canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" '
                       'maxOutputDerivativeOrder="0" canRunAsynchronuously="false"'),
        source_files=True, variable="ScalarVariable", by_position=True,
        outputs=("Outputs", "Unknown", "      "), derivatives=("Derivatives", "Unknown", "      "),
        initial_unknowns=("InitialUnknowns", "Unknown", "      ")),
    "3.0": _Dialect(
        token="instantiationToken", root_extra="",
        capabilities=('canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" '
                      'providesAdjointDerivatives="true" canBeInstantiatedOnlyOncePerProcess="false" '
                      'needsExecutionTool="false"'),
        model_exchange='needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"',
        co_simulation=('canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" '
                       'providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" '
                       'canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" '
                       'providesEvaluateDiscreteStates="false"'),
        source_files=False, variable="Float64", by_position=False,
        outputs=("", "Output", "    "), derivatives=("", "ContinuousStateDerivative", "    "),
        initial_unknowns=("", "InitialUnknown", "    ")),
}

_LOG_CATEGORIES = ['  <LogCategories>',
                   '    <Category name="logStatusError" description="Errors: calls that return an error status, '
                   'e.g. a parameter outside its range"/>',
                   '  </LogCategories>']


def _attr(value: object) -> str:
    """``value`` as an XML attribute's text; newline, carriage return and tab as character references,
    which XML's attribute normalization keeps (written as they are, each would be read back as a space)."""
    return _xml_escape(str(value), {'"': "&quot;", "\n": "&#10;", "\r": "&#13;", "\t": "&#9;"})


def _num(value: float) -> str:
    return repr(float(value))


def _variable_attributes(v: Var, ref: Callable[[int], int]) -> tuple[list[str], list[str]]:
    """The attributes of a variable: its own and its type's (FMI 2.0 ``<Real>``; FMI 3.0 writes both on one element)."""
    own = [f'name="{_attr(v.name)}"', f'valueReference="{v.vr}"', f'description="{_attr(v.description)}"',
           f'causality="{v.causality}"', f'variability="{v.variability}"']
    if v.initial:
        own.append(f'initial="{v.initial}"')
    typed = []
    if v.unit is not None:
        typed.append(f'unit="{_attr(v.unit)}"')
    if v.start is not None:
        typed.append(f'start="{_num(v.start)}"')
    if v.min is not None and v.min > -math.inf:
        typed.append(f'min="{_num(v.min)}"')
    if v.max is not None and v.max < math.inf:
        typed.append(f'max="{_num(v.max)}"')
    if v.derivative_of is not None:
        typed.append(f'derivative="{ref(v.derivative_of)}"')
    return own, typed


def _variable(dialect: _Dialect, v: Var, ref: Callable[[int], int]) -> str:
    own, typed = _variable_attributes(v, ref)
    if dialect.variable == "ScalarVariable":
        return f'    <ScalarVariable {" ".join(own)}><Real{"".join(" " + a for a in typed)}/></ScalarVariable>'
    return f'    <{dialect.variable} {" ".join(own + typed)}/>'


def _through_holds(system: SymbolicSystem, exprs, direct) -> list[tuple[Dependency, ...]]:
    """``direct`` dependencies of each expression, with those through the held values it reads: at a hit
    (Event Mode; a Co-Simulation communication point with a hit pending) h is H(t, x, xd, u, p) of the
    current states and inputs. Such a dependency is "dependent"."""
    held = dict(zip(system.held_symbols, system.held_expressions))
    knowns = [("state", s) for s in system.state_symbols] + [("input", s) for s in system.input_symbols]
    index = {("state", s): j for j, s in enumerate(system.state_symbols)}
    index.update({("input", s): j for j, s in enumerate(system.input_symbols)})
    rows = []
    for expr, deps in zip(exprs, direct):
        read = set().union(*(held[h].free_symbols for h in expr.free_symbols if h in held))
        by_known = {(d.known, d.index): d for d in deps}
        for known, symbol in knowns:
            if symbol in read:
                by_known[(known, index[(known, symbol)])] = Dependency(known, index[(known, symbol)], "dependent")
        rows.append(tuple(by_known[k] for k in sorted(by_known, key=lambda k: (k[0] != "state", k[1]))))
    return rows


def _dependencies(system: SymbolicSystem, layout: Layout, ref) -> dict[int, tuple[list[int], list[str]]]:
    """vr of each derivative/output -> (dependency references, kinds), for Outputs and Derivatives."""
    result = {}
    derivative_deps = _through_holds(system, system.derivative_expressions, system.derivative_dependencies)
    output_deps = _through_holds(system, system.output_expressions, system.output_dependencies)
    rows = [(layout.vr_dx + i, deps) for i, deps in enumerate(derivative_deps)]
    rows += [(layout.vr_y + i, deps) for i, deps in enumerate(output_deps)]
    for vr, deps in rows:
        pairs = sorted((ref(layout.vr_x + d.index if d.known == "state" else layout.vr_u + d.index), d.kind)
                       for d in deps)
        result[vr] = ([p[0] for p in pairs], [p[1] for p in pairs])
    return result


def _initial_dependencies(system: SymbolicSystem, layout: Layout, ref) -> dict[int, list[int]]:
    """vr of each initial unknown -> references of the knowns (states, inputs, parameters, held values at
    their start) it depends on in Initialization Mode."""
    vr_of = {s: layout.vr_x + i for i, s in enumerate(system.state_symbols)}
    vr_of.update({s: layout.vr_u + i for i, s in enumerate(system.input_symbols)})
    vr_of.update({s: layout.vr_p + i for i, s in enumerate(system.parameter_symbols)})
    vr_of.update({s: layout.vr_h + i for i, s in enumerate(system.held_symbols)})
    result = {}
    exprs = [(layout.vr_dx + i, e) for i, e in enumerate(system.derivative_expressions)]
    exprs += [(layout.vr_y + i, e) for i, e in enumerate(system.output_expressions)]
    for vr, expr in exprs:
        result[vr] = sorted(ref(vr_of[s]) for s in expr.free_symbols if s in vr_of)
    return result


def _unknowns(dialect: _Dialect, spelling: tuple[str, str, str], vrs: Sequence[int], ref,
              dependencies: dict, with_kinds: bool) -> list[str]:
    """One ModelStructure list (outputs, derivatives or initial unknowns), in the dialect's spelling."""
    group, element, indent = spelling
    key = "index" if dialect.by_position else "valueReference"
    lines = []
    for vr in vrs:
        refs, kinds = dependencies[vr] if with_kinds else (dependencies[vr], None)
        line = f'{indent}<{element} {key}="{ref(vr)}" dependencies="{" ".join(map(str, refs))}"'
        lines.append(line + (f' dependenciesKind="{" ".join(kinds)}"/>' if with_kinds else "/>"))
    return [f"    <{group}>", *lines, f"    </{group}>"] if group else lines


def _unit_definitions(layout: Layout) -> list[str]:
    units = sorted({v.unit for v in layout.variables if v.unit is not None})
    lines = ["  <UnitDefinitions>"]
    for unit in units:
        exponents = " ".join(f'{k}="{e}"' for k, e in base_units(unit).items())
        lines.append(f'    <Unit name="{_attr(unit)}"><BaseUnit {exponents}/></Unit>'
                     if exponents else f'    <Unit name="{_attr(unit)}"><BaseUnit/></Unit>')
    lines.append("  </UnitDefinitions>")
    return lines


def _experiment(start: float, stop: float, step: float, tolerance: float) -> str:
    return (f'  <DefaultExperiment startTime="{_num(start)}" stopTime="{_num(stop)}" '
            f'tolerance="{_num(tolerance)}" stepSize="{_num(step)}"/>')


def model_description(version: str, system: SymbolicSystem, layout: Layout, interfaces: Sequence[str], token: str,
                      timestamp: str, experiment: tuple[float, float, float, float],
                      sources: Sequence[str]) -> str:
    """modelDescription.xml of ``system`` for FMI ``version`` ("2.0" or "3.0").

    experiment : (start, stop, step, tolerance) of the DefaultExperiment.
    sources : the C files to compile (listed here in FMI 2.0, in buildDescription.xml in 3.0).
    """
    dialect = _DIALECTS[version]
    if dialect.by_position:
        index = {v.vr: k + 1 for k, v in enumerate(layout.variables)}
        ref = index.__getitem__
    else:
        ref = int
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<fmiModelDescription fmiVersion="{version}" modelName="{_attr(system.name)}" '
             f'{dialect.token}="{token}" '
             f'description="{_attr(system.description)}" generationTool="{GENERATION_TOOL}" '
             f'generationDateAndTime="{timestamp}" variableNamingConvention="structured"'
             f'{dialect.root_extra}>']
    for key, element, own in (("me", "ModelExchange", dialect.model_exchange),
                              ("cs", "CoSimulation", dialect.co_simulation)):
        if key not in interfaces:
            continue
        opening = f'  <{element} modelIdentifier="{system.name}" {own} {dialect.capabilities}'
        if dialect.source_files:
            files = "".join(f'<File name="{f}"/>' for f in sources)
            lines += [opening + ">", f"    <SourceFiles>{files}</SourceFiles>", f"  </{element}>"]
        else:
            lines.append(opening + "/>")
    lines += _unit_definitions(layout) + _LOG_CATEGORIES + [_experiment(*experiment), "  <ModelVariables>"]
    lines += [_variable(dialect, v, ref) for v in layout.variables]
    lines.append("  </ModelVariables>")
    deps = _dependencies(system, layout, ref)
    init = _initial_dependencies(system, layout, ref)
    outputs = [layout.vr_y + i for i in range(system.n_outputs)]
    derivatives = [layout.vr_dx + i for i in range(system.n_states)]
    lines.append("  <ModelStructure>")
    if outputs:
        lines += _unknowns(dialect, dialect.outputs, outputs, ref, deps, True)
    if derivatives:
        lines += _unknowns(dialect, dialect.derivatives, derivatives, ref, deps, True)
    if outputs or derivatives:
        lines += _unknowns(dialect, dialect.initial_unknowns, sorted(outputs + derivatives), ref, init, False)
    lines += ["  </ModelStructure>", "</fmiModelDescription>", ""]
    return "\n".join(lines)


def build_description(system: SymbolicSystem, sources: Sequence[str]) -> str:
    """buildDescription.xml (FMI 3.0): the C sources and the math library."""
    files = "\n".join(f'      <SourceFile name="{f}"/>' for f in sources)
    return ('<?xml version="1.0" encoding="UTF-8"?>\n<fmiBuildDescription fmiVersion="3.0">\n'
            f'  <BuildConfiguration modelIdentifier="{system.name}">\n'
            f'    <SourceFileSet language="C99">\n{files}\n    </SourceFileSet>\n'
            '    <Library name="m" external="true" description="C math library (link with -lm)"/>\n'
            '  </BuildConfiguration>\n</fmiBuildDescription>\n')
