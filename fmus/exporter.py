"""Export a `SymbolicPlant` as a real FMU (FMI 2.0 or 3.0, Co-Simulation and/or Model Exchange).

The FMU is a source FMU that also carries the binary for this platform:

* ``modelDescription.xml``: UnitDefinitions (SI base units), variables with
  causality/variability/initial/start, parameters as tunable with min/max,
  DefaultExperiment, ModelStructure (outputs, derivatives, initial unknowns with
  their dependencies), and capability flags that say what the C code does;
* ``sources/``: ``model.c``/``model.h`` generated from the plant's sympy
  expressions (``sympy.ccode`` after ``cse``: f, g, the exact Jacobian and the
  parameter checks), the FMI runtime ``fmi2.c`` or ``fmi3.c`` (ME: states,
  derivatives, outputs; CS: fixed-step RK4 whose internal step ``rk4_step`` is
  a parameter, landing exactly on each communication point; get/set/serialize
  FMU state; directional (and in 3.0 adjoint) derivatives from the exact
  Jacobian; range checks that return an error status and log why), the
  standard FMI headers and, for FMI 3.0, ``buildDescription.xml``;
* ``binaries/<platform>/``: built with FMPy's CMake project
  (``fmpy/c-code/CMakeLists.txt`` configured by ``fmpy.build``).

No Python is involved at run time.  The archive is deterministic: the same
plant and options give the same bytes except ``generationDateAndTime``; the
GUID / instantiationToken is a hash of the content.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import io
import math
import os
import re
import shutil
import subprocess
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence
from xml.sax.saxutils import escape as _xml_escape

import sympy as sp

from blocks.symbolic import SymbolicPlant

__all__ = ["export_fmu", "fmu_files", "FMUBuildError", "base_units", "derivative_unit", "SUPPORTED_VERSIONS",
           "SUPPORTED_INTERFACES", "INTERNAL_STEP_NAME"]

SUPPORTED_VERSIONS = ("2.0", "3.0")
SUPPORTED_INTERFACES = ("cs", "me")
INTERNAL_STEP_NAME = "rk4_step"
GENERATION_TOOL = "formation-cosim fmus.exporter"
_TOKEN_PLACEHOLDER = "{00000000-0000-0000-0000-000000000000}"
_ZIP_TIME = (1980, 1, 1, 0, 0, 0)


class FMUBuildError(RuntimeError):
    """The platform binary could not be built (missing tool or compiler error)."""


# --------------------------------------------------------------------------- inputs
def _resolve_plant(plant: SymbolicPlant | str) -> SymbolicPlant:
    if isinstance(plant, SymbolicPlant):
        return plant
    if isinstance(plant, str):
        from blocks.robots.models import PLANTS

        if plant not in PLANTS:
            raise ValueError(f"unknown plant {plant!r}; exportable plants: {', '.join(sorted(PLANTS))}")
        return PLANTS[plant]()
    raise TypeError(f"plant must be a SymbolicPlant or a plant name, got {type(plant).__name__}")


def _resolve_version(fmi_version: str) -> str:
    version = str(fmi_version).strip()
    if version in ("2", "3"):
        version += ".0"
    if version not in SUPPORTED_VERSIONS:
        raise ValueError(f"unsupported FMI version {fmi_version!r}; supported: {', '.join(SUPPORTED_VERSIONS)}")
    return version


def _resolve_interfaces(interfaces: str | Iterable[str]) -> tuple[str, ...]:
    items = interfaces.split(",") if isinstance(interfaces, str) else list(interfaces)
    chosen = []
    for item in items:
        key = str(item).strip().lower()
        if key not in SUPPORTED_INTERFACES:
            raise ValueError(f"unknown FMU interface {item!r}; use 'cs' (Co-Simulation) and/or 'me' (Model Exchange)")
        if key not in chosen:
            chosen.append(key)
    if not chosen:
        raise ValueError("no FMU interface given; use 'cs' (Co-Simulation) and/or 'me' (Model Exchange)")
    return tuple(k for k in SUPPORTED_INTERFACES if k in chosen)


# ---------------------------------------------------------------------------- units
_BASE_ORDER = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
_UNIT_SYMBOLS = {
    "kg": {"kg": 1}, "m": {"m": 1}, "s": {"s": 1}, "A": {"A": 1}, "K": {"K": 1}, "mol": {"mol": 1},
    "cd": {"cd": 1}, "rad": {"rad": 1}, "N": {"kg": 1, "m": 1, "s": -2}, "J": {"kg": 1, "m": 2, "s": -2},
    "W": {"kg": 1, "m": 2, "s": -3}, "Hz": {"s": -1}, "Pa": {"kg": 1, "m": -1, "s": -2},
    "V": {"kg": 1, "m": 2, "s": -3, "A": -1},
}
_UNIT_TERM = re.compile(r"([A-Za-z]+)(-?\d+)?\Z")


def base_units(unit: str) -> dict[str, int]:
    """SI base-unit exponents of a unit string such as "N.m", "m/s2", "1/(kg.m)"."""
    text = unit.strip()
    numerator, slash, denominator = text.partition("/")
    denominator = denominator.strip()
    if denominator.startswith("(") and denominator.endswith(")"):
        denominator = denominator[1:-1]
    if "/" in denominator or (slash and not denominator) or not numerator.strip():
        raise ValueError(f"unit {unit!r} is not of the form 'a.b2/(c.d)'")
    exponents: dict[str, int] = {}
    for part, sign in ((numerator.strip(), 1), (denominator, -1)):
        if not part or part == "1":
            continue
        for term in part.split("."):
            match = _UNIT_TERM.match(term.strip())
            if not match or match.group(1) not in _UNIT_SYMBOLS:
                raise ValueError(f"unit {unit!r}: unknown unit symbol {term!r} "
                                 f"(known: {', '.join(sorted(_UNIT_SYMBOLS))})")
            power = int(match.group(2) or 1)
            for base, exponent in _UNIT_SYMBOLS[match.group(1)].items():
                exponents[base] = exponents.get(base, 0) + sign * power * exponent
    return {k: exponents[k] for k in _BASE_ORDER if exponents.get(k)}


def derivative_unit(unit: str | None) -> str:
    """Unit of d/dt of a quantity in ``unit``: "m" -> "m/s", "m/s" -> "m/s2"."""
    if unit is None or unit == "1":
        return "1/s"
    numerator, slash, denominator = unit.partition("/")
    if not slash:
        return f"{unit}/s"
    match = re.fullmatch(r"s(\d*)", denominator)
    if match:
        return f"{numerator}/s{int(match.group(1) or 1) + 1}"
    inner = denominator[1:-1] if denominator.startswith("(") else denominator
    return f"{numerator}/({inner}.s)"


# ------------------------------------------------------------------------ variables
@dataclass(frozen=True)
class _Var:
    name: str
    vr: int
    causality: str
    variability: str
    initial: str | None
    start: float | None
    unit: str
    description: str
    min: float | None = None
    max: float | None = None
    derivative_of: int | None = None  # value reference of the state


@dataclass(frozen=True)
class _Layout:
    variables: tuple[_Var, ...]
    vr_x: int
    vr_dx: int
    vr_u: int
    vr_y: int
    vr_p: int
    vr_step: int | None

    @property
    def n_vr(self) -> int:
        return len(self.variables)


def _layout(plant: SymbolicPlant, has_cs: bool, internal_step: float) -> _Layout:
    nx, nu, ny, npar = plant.n_states, plant.n_inputs, plant.n_outputs, len(plant.parameters)
    vr_x = 1
    vr_dx, vr_u = vr_x + nx, vr_x + 2 * nx
    vr_y = vr_u + nu
    vr_p = vr_y + ny
    out = [_Var("time", 0, "independent", "continuous", None, None, "s", "Simulation time")]
    for i, s in enumerate(plant.states):
        out.append(_Var(s.name, vr_x + i, "local", "continuous", "exact", s.start, s.unit,
                        s.description or f"state {s.name}"))
    for i, s in enumerate(plant.states):
        out.append(_Var(f"der({s.name})", vr_dx + i, "local", "continuous", "calculated", None,
                        derivative_unit(s.unit), f"time derivative of {s.name}", derivative_of=vr_x + i))
    for i, s in enumerate(plant.input_scalars):
        out.append(_Var(s.name, vr_u + i, "input", "continuous", None, s.start, s.unit, s.description))
    for i, s in enumerate(plant.output_scalars):
        out.append(_Var(s.name, vr_y + i, "output", "continuous", "calculated", None, s.unit, s.description))
    for i, p in enumerate(plant.parameters):
        out.append(_Var(p.name, vr_p + i, "parameter", "tunable", "exact", p.default, p.unit,
                        p.description or f"parameter {p.name}", p.min, p.max))
    vr_step = None
    if has_cs:
        if INTERNAL_STEP_NAME in {v.name for v in out}:
            raise ValueError(f"plant '{plant.name}': the name '{INTERNAL_STEP_NAME}' is reserved for the "
                             f"Co-Simulation step size")
        vr_step = vr_p + npar
        out.append(_Var(INTERNAL_STEP_NAME, vr_step, "parameter", "tunable", "exact", internal_step, "s",
                        "Co-Simulation only: internal fixed RK4 step; each communication step H is split into "
                        "ceil(H/rk4_step) equal substeps that end exactly on the communication point",
                        1e-12, math.inf))
    for v in out:
        if v.unit is not None:
            try:
                base_units(v.unit)
            except ValueError as error:
                raise ValueError(f"plant '{plant.name}': variable '{v.name}': {error}") from None
    return _Layout(tuple(out), vr_x, vr_dx, vr_u, vr_y, vr_p, vr_step)


# ------------------------------------------------------------------------------ XML
def _attr(value: object) -> str:
    return _xml_escape(str(value), {'"': "&quot;", "\n": "&#10;"})


def _num(value: float) -> str:
    return repr(float(value))


def _dependencies(plant: SymbolicPlant, layout: _Layout, ref) -> dict[int, tuple[list[int], list[str]]]:
    """vr of each derivative/output -> (dependency references, kinds), for Outputs and Derivatives."""
    result = {}
    rows = [(layout.vr_dx + i, deps) for i, deps in enumerate(plant.derivative_dependencies)]
    rows += [(layout.vr_y + i, deps) for i, deps in enumerate(plant.output_dependencies)]
    for vr, deps in rows:
        pairs = sorted((ref(layout.vr_x + d.index if d.known == "state" else layout.vr_u + d.index), d.kind)
                       for d in deps)
        result[vr] = ([p[0] for p in pairs], [p[1] for p in pairs])
    return result


def _initial_dependencies(plant: SymbolicPlant, layout: _Layout, ref) -> dict[int, list[int]]:
    """vr of each initial unknown -> references of the knowns (states, inputs, parameters) it depends on."""
    vr_of = {s: layout.vr_x + i for i, s in enumerate(plant.state_symbols)}
    vr_of.update({s: layout.vr_u + i for i, s in enumerate(plant.input_symbols)})
    vr_of.update({s: layout.vr_p + i for i, s in enumerate(plant.parameter_symbols)})
    result = {}
    exprs = [(layout.vr_dx + i, e) for i, e in enumerate(plant.derivative_expressions)]
    exprs += [(layout.vr_y + i, e) for i, e in enumerate(plant.output_expressions)]
    for vr, expr in exprs:
        result[vr] = sorted(ref(vr_of[s]) for s in expr.free_symbols)
    return result


def _unit_definitions(layout: _Layout) -> list[str]:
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


_LOG_CATEGORIES = ['  <LogCategories>',
                   '    <Category name="logStatusError" description="Errors: calls that return an error status, '
                   'e.g. a parameter outside its range"/>',
                   '  </LogCategories>']


def _model_description_2(plant, layout, interfaces, token, timestamp, experiment, sources) -> str:
    index = {v.vr: k + 1 for k, v in enumerate(layout.variables)}  # FMI 2: 1-based position
    files = "".join(f'<File name="{f}"/>' for f in sources)
    common = ('canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" '
              'canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" '
              'needsExecutionTool="false"')
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<fmiModelDescription fmiVersion="2.0" modelName="{_attr(plant.name)}" guid="{token}" '
             f'description="{_attr(plant.description)}" generationTool="{GENERATION_TOOL}" '
             f'generationDateAndTime="{timestamp}" variableNamingConvention="structured" '
             f'numberOfEventIndicators="0">']
    if "me" in interfaces:
        lines += [f'  <ModelExchange modelIdentifier="{plant.name}" completedIntegratorStepNotNeeded="true" {common}>',
                  f'    <SourceFiles>{files}</SourceFiles>', '  </ModelExchange>']
    if "cs" in interfaces:
        lines += [f'  <CoSimulation modelIdentifier="{plant.name}" canHandleVariableCommunicationStepSize="true" '
                  f'canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" {common}>',
                  f'    <SourceFiles>{files}</SourceFiles>', '  </CoSimulation>']
    lines += _unit_definitions(layout) + _LOG_CATEGORIES + [_experiment(*experiment), "  <ModelVariables>"]
    for v in layout.variables:
        attrs = f'name="{_attr(v.name)}" valueReference="{v.vr}" description="{_attr(v.description)}" ' \
                f'causality="{v.causality}" variability="{v.variability}"'
        if v.initial:
            attrs += f' initial="{v.initial}"'
        real = []
        if v.unit is not None:
            real.append(f'unit="{_attr(v.unit)}"')
        if v.start is not None:
            real.append(f'start="{_num(v.start)}"')
        if v.min is not None and v.min > -math.inf:
            real.append(f'min="{_num(v.min)}"')
        if v.max is not None and v.max < math.inf:
            real.append(f'max="{_num(v.max)}"')
        if v.derivative_of is not None:
            real.append(f'derivative="{index[v.derivative_of]}"')
        lines.append(f'    <ScalarVariable {attrs}><Real {" ".join(real)}/></ScalarVariable>'.replace("<Real />",
                                                                                                      "<Real/>"))
    lines.append("  </ModelVariables>")
    deps = _dependencies(plant, layout, lambda vr: index[vr])
    init = _initial_dependencies(plant, layout, lambda vr: index[vr])

    def unknown(vr: int, with_kind: bool = True) -> str:
        if with_kind:
            refs, kinds = deps[vr]
            return (f'      <Unknown index="{index[vr]}" dependencies="{" ".join(map(str, refs))}" '
                    f'dependenciesKind="{" ".join(kinds)}"/>')
        return f'      <Unknown index="{index[vr]}" dependencies="{" ".join(map(str, init[vr]))}"/>'

    outputs = [layout.vr_y + i for i in range(plant.n_outputs)]
    derivs = [layout.vr_dx + i for i in range(plant.n_states)]
    lines.append("  <ModelStructure>")
    if outputs:
        lines += ["    <Outputs>"] + [unknown(vr) for vr in outputs] + ["    </Outputs>"]
    lines += ["    <Derivatives>"] + [unknown(vr) for vr in derivs] + ["    </Derivatives>"]
    lines += ["    <InitialUnknowns>"] + [unknown(vr, False) for vr in sorted(outputs + derivs, key=index.get)]
    lines += ["    </InitialUnknowns>", "  </ModelStructure>", "</fmiModelDescription>", ""]
    return "\n".join(lines)


def _model_description_3(plant, layout, interfaces, token, timestamp, experiment) -> str:
    common = ('canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" '
              'providesAdjointDerivatives="true" canBeInstantiatedOnlyOncePerProcess="false" '
              'needsExecutionTool="false"')
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<fmiModelDescription fmiVersion="3.0" modelName="{_attr(plant.name)}" instantiationToken="{token}" '
             f'description="{_attr(plant.description)}" generationTool="{GENERATION_TOOL}" '
             f'generationDateAndTime="{timestamp}" variableNamingConvention="structured">']
    if "me" in interfaces:
        lines.append(f'  <ModelExchange modelIdentifier="{plant.name}" needsCompletedIntegratorStep="false" '
                     f'providesEvaluateDiscreteStates="false" {common}/>')
    if "cs" in interfaces:
        lines.append(f'  <CoSimulation modelIdentifier="{plant.name}" canHandleVariableCommunicationStepSize="true" '
                     f'maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" '
                     f'mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" '
                     f'hasEventMode="false" providesEvaluateDiscreteStates="false" {common}/>')
    lines += _unit_definitions(layout) + _LOG_CATEGORIES + [_experiment(*experiment), "  <ModelVariables>"]
    for v in layout.variables:
        attrs = [f'name="{_attr(v.name)}"', f'valueReference="{v.vr}"', f'description="{_attr(v.description)}"',
                 f'causality="{v.causality}"', f'variability="{v.variability}"']
        if v.initial:
            attrs.append(f'initial="{v.initial}"')
        if v.unit is not None:
            attrs.append(f'unit="{_attr(v.unit)}"')
        if v.start is not None:
            attrs.append(f'start="{_num(v.start)}"')
        if v.min is not None and v.min > -math.inf:
            attrs.append(f'min="{_num(v.min)}"')
        if v.max is not None and v.max < math.inf:
            attrs.append(f'max="{_num(v.max)}"')
        if v.derivative_of is not None:
            attrs.append(f'derivative="{v.derivative_of}"')
        lines.append(f'    <Float64 {" ".join(attrs)}/>')
    lines.append("  </ModelVariables>")
    deps = _dependencies(plant, layout, lambda vr: vr)
    init = _initial_dependencies(plant, layout, lambda vr: vr)
    outputs = [layout.vr_y + i for i in range(plant.n_outputs)]
    derivs = [layout.vr_dx + i for i in range(plant.n_states)]
    lines.append("  <ModelStructure>")
    for tag, vrs in (("Output", outputs), ("ContinuousStateDerivative", derivs)):
        for vr in vrs:
            refs, kinds = deps[vr]
            lines.append(f'    <{tag} valueReference="{vr}" dependencies="{" ".join(map(str, refs))}" '
                         f'dependenciesKind="{" ".join(kinds)}"/>')
    for vr in sorted(outputs + derivs):
        lines.append(f'    <InitialUnknown valueReference="{vr}" dependencies="{" ".join(map(str, init[vr]))}"/>')
    lines += ["  </ModelStructure>", "</fmiModelDescription>", ""]
    return "\n".join(lines)


def _build_description(plant: SymbolicPlant, sources: Sequence[str]) -> str:
    files = "\n".join(f'      <SourceFile name="{f}"/>' for f in sources)
    return ('<?xml version="1.0" encoding="UTF-8"?>\n<fmiBuildDescription fmiVersion="3.0">\n'
            f'  <BuildConfiguration modelIdentifier="{plant.name}">\n'
            f'    <SourceFileSet language="C99">\n{files}\n    </SourceFileSet>\n'
            '    <Library name="m" external="true" description="C math library (link with -lm)"/>\n'
            '  </BuildConfiguration>\n</fmiBuildDescription>\n')


# -------------------------------------------------------------------------- C model
def _c_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", " ") + '"'


def _c_double(value: float | None, default: str = "0.0") -> str:
    if value is None:
        return default
    if math.isinf(value):
        return "HUGE_VAL" if value > 0 else "-HUGE_VAL"
    return repr(float(value))


def _c_body(exprs: Sequence[sp.Expr], target: str, skip_zeros: bool) -> list[str]:
    """C statements computing target[k] = exprs[k] with common sub-expressions hoisted."""
    indexed = [(k, e) for k, e in enumerate(exprs) if not (skip_zeros and e == 0)]
    replacements, reduced = sp.cse([e for _, e in indexed], symbols=sp.numbered_symbols("t"))
    lines = [f"    const double {sp.ccode(sym)} = {sp.ccode(expr)};" for sym, expr in replacements]
    lines += [f"    {target}[{k}] = {sp.ccode(expr)};" for (k, _), expr in zip(indexed, reduced)]
    return lines


def _model_sources(plant: SymbolicPlant, layout: _Layout, has_cs: bool, has_me: bool) -> dict[str, str]:
    nx, nu, ny, npar = plant.n_states, plant.n_inputs, plant.n_outputs, len(plant.parameters)
    xs = sp.IndexedBase("x", shape=(nx,))
    us = sp.IndexedBase("u", shape=(max(nu, 1),))
    ps = sp.IndexedBase("p", shape=(max(npar, 1),))
    to_c = {s: xs[i] for i, s in enumerate(plant.state_symbols)}
    to_c.update({s: us[i] for i, s in enumerate(plant.input_symbols)})
    to_c.update({s: ps[i] for i, s in enumerate(plant.parameter_symbols)})

    def c(exprs):
        return [sp.sympify(e).xreplace(to_c) for e in exprs]

    jac = plant.jacobian_expressions()
    n_cols = nx + nu
    top = jac["dfdx"].row_join(jac["dfdu"]) if nu else jac["dfdx"]
    bottom = (jac["dgdx"].row_join(jac["dgdu"]) if nu else jac["dgdx"]) if ny else sp.zeros(0, n_cols)
    full = top.col_join(bottom) if ny else top
    unused = "    (void)x; (void)u; (void)p;"
    comment = plant.description.replace("*/", "* /")

    header = f"""/* Generated by {GENERATION_TOOL} from the SymbolicPlant '{plant.name}'. Do not edit. */
/* {comment} */
#ifndef MODEL_H
#define MODEL_H

#include <stddef.h>

#if defined(__GNUC__) && !defined(_WIN32)
#define MODEL_HIDDEN __attribute__((visibility("hidden")))
#else
#define MODEL_HIDDEN
#endif

#define MODEL_NAME {_c_string(plant.name)}
#define MODEL_TOKEN {_c_string(_TOKEN_PLACEHOLDER)}
#define MODEL_HAS_CS {int(has_cs)}
#define MODEL_HAS_ME {int(has_me)}

#define NX {nx}  /* continuous states */
#define NU {nu}  /* scalar inputs */
#define NY {ny}  /* scalar outputs */
#define NP {npar}  /* plant parameters */

/* value references: time, states, derivatives, inputs, outputs, parameters{', rk4_step' if has_cs else ''} */
#define VR_TIME 0
#define VR_X {layout.vr_x}
#define VR_DX {layout.vr_dx}
#define VR_U {layout.vr_u}
#define VR_Y {layout.vr_y}
#define VR_P {layout.vr_p}
{f'#define VR_STEP {layout.vr_step}' if has_cs else '/* no VR_STEP: Model Exchange only */'}
#define N_VR {layout.n_vr}

/* Jacobian [df/dx df/du; dg/dx dg/du], row-major, (NX+NY) x (NX+NU) */
#define JAC_ROWS (NX + NY)
#define JAC_COLS (NX + NU)

MODEL_HIDDEN extern const char *const model_names[N_VR];
MODEL_HIDDEN extern const char *const model_units[N_VR];
MODEL_HIDDEN extern const double model_start[N_VR];
MODEL_HIDDEN extern const double model_min[N_VR];
MODEL_HIDDEN extern const double model_max[N_VR];

/* f(x, u, p) */
MODEL_HIDDEN void model_derivatives(const double *x, const double *u, const double *p, double *dx);
/* g(x, u, p) */
MODEL_HIDDEN void model_outputs(const double *x, const double *u, const double *p, double *y);
/* exact Jacobian */
MODEL_HIDDEN void model_jacobian(const double *x, const double *u, const double *p, double *jac);
/* 0 if the parameter constraints hold, else 1 with a message */
MODEL_HIDDEN int model_check_constraints(const double *p, char *message, size_t size);

#endif /* MODEL_H */
"""
    names = ",\n    ".join(_c_string(v.name) for v in layout.variables)
    units = ",\n    ".join(_c_string("" if v.unit is None else " " + v.unit) for v in layout.variables)
    starts = ", ".join(_c_double(v.start) for v in layout.variables)
    mins = ", ".join(_c_double(v.min, "-HUGE_VAL") for v in layout.variables)
    maxs = ", ".join(_c_double(v.max, "HUGE_VAL") for v in layout.variables)

    checks = []
    for con in plant.constraints:
        condition = sp.ccode(con.condition.xreplace(to_c))
        used = [(i, s) for i, s in enumerate(plant.parameter_symbols) if s in con.condition.free_symbols]
        fmt = ", ".join(f"{s.name}=%.17g" for _, s in used)
        text = f"plant '{plant.name}': parameters violate {con.text} ({fmt}): {con.message}"
        args = "".join(f", p[{i}]" for i, _ in used)
        checks.append(f"    if (!({condition})) {{\n"
                      f"        snprintf(message, size, {_c_string(text.replace('%', '%%').replace('%%.17g', '%.17g'))}{args});\n"
                      f"        return 1;\n    }}")
    source = f"""/* Generated by {GENERATION_TOOL} from the SymbolicPlant '{plant.name}'. Do not edit. */
/* {comment} */
#define _USE_MATH_DEFINES
#include <math.h>
#include <stdio.h>
#include "model.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

const char *const model_names[N_VR] = {{
    {names}
}};

/* unit suffixes for messages */
const char *const model_units[N_VR] = {{
    {units}
}};

const double model_start[N_VR] = {{{starts}}};
const double model_min[N_VR] = {{{mins}}};
const double model_max[N_VR] = {{{maxs}}};

void model_derivatives(const double *x, const double *u, const double *p, double *dx) {{
{unused}
{chr(10).join(_c_body(c(plant.derivative_expressions), "dx", False))}
}}

void model_outputs(const double *x, const double *u, const double *p, double *y) {{
{unused}
    (void)y;
{chr(10).join(_c_body(c(plant.output_expressions), "y", False))}
}}

void model_jacobian(const double *x, const double *u, const double *p, double *jac) {{
    int k;
{unused}
    for (k = 0; k < JAC_ROWS * JAC_COLS; k++) jac[k] = 0.0;
{chr(10).join(_c_body(c(list(full)), "jac", True))}
}}

int model_check_constraints(const double *p, char *message, size_t size) {{
    (void)p; (void)message; (void)size;
{"".join(check + chr(10) for check in checks)}    return 0;
}}
"""
    return {"model.h": header, "model.c": source}


# ------------------------------------------------------------------------ C runtime
_RUNTIME = r"""
/* ---------------------------------------------------------------------------
 * Runtime shared by the FMI 2.0 and 3.0 wrappers: the instance, value access
 * with range checks, the RK4 Co-Simulation step, FMU states and derivatives.
 * Status codes 0..4 are OK, Warning, Discard, Error, Fatal in both versions.
 * ------------------------------------------------------------------------- */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model.h"

#define ST_OK 0
#define ST_ERROR 3

enum { PH_INSTANTIATED, PH_INIT, PH_EVENT, PH_CONT, PH_STEP, PH_TERMINATED };
static const char *const phase_names[] = {
    "the Instantiated state", "Initialization Mode", "Event Mode", "Continuous-Time Mode", "Step Mode",
    "the Terminated state"};
#define IN(ph) (1u << (ph))
#define ALIVE (IN(PH_INSTANTIATED) | IN(PH_INIT) | IN(PH_EVENT) | IN(PH_CONT) | IN(PH_STEP))

typedef struct {            /* everything that defines the FMU state */
    double v[N_VR];         /* all variables, indexed by value reference */
    int params_checked;     /* constraints checked since the last parameter change */
} Snapshot;

#define SNAPSHOT_MAGIC 0x53554d46u  /* "FMUS" */
#define SERIAL_SIZE (2 * sizeof(unsigned) + sizeof(Snapshot))

typedef struct {
    Snapshot s;
    int phase;
    int is_cs;
    int logging_on;
    char *name;
    API_FIELDS                       /* version-specific callbacks */
    double jac[JAC_ROWS * JAC_COLS];
    double k1[NX], k2[NX], k3[NX], k4[NX], xt[NX];
} Instance;

static void api_log(Instance *c, int status, const char *category, const char *message);

static int rt_error(Instance *c, const char *format, ...) {
    char buffer[1024];
    va_list args;
    va_start(args, format);
    vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    api_log(c, ST_ERROR, "logStatusError", buffer);
    return ST_ERROR;
}

static int rt_allowed(Instance *c, const char *function, unsigned phases) {
    if (phases & IN(c->phase)) return 1;
    rt_error(c, "plant '%s': %s must not be called in %s", MODEL_NAME, function, phase_names[c->phase]);
    return 0;
}

static Instance *rt_new(const char *name, int is_cs, int logging_on) {
    Instance *c = (Instance *)calloc(1, sizeof(Instance));
    if (c == NULL) return NULL;
    if (name == NULL) name = MODEL_NAME;
    c->name = (char *)malloc(strlen(name) + 1);
    if (c->name == NULL) { free(c); return NULL; }
    strcpy(c->name, name);
    memcpy(c->s.v, model_start, sizeof c->s.v);
    c->s.params_checked = 0;
    c->phase = PH_INSTANTIATED;
    c->is_cs = is_cs;
    c->logging_on = logging_on;
    return c;
}

static void rt_free(Instance *c) {
    if (c == NULL) return;
    free(c->name);
    free(c);
}

static void rt_reset(Instance *c) {
    memcpy(c->s.v, model_start, sizeof c->s.v);
    c->s.params_checked = 0;
    c->phase = PH_INSTANTIATED;
}

static int rt_check_parameters(Instance *c) {
    char message[1024];
    if (c->s.params_checked) return ST_OK;
    if (model_check_constraints(c->s.v + VR_P, message, sizeof message)) return rt_error(c, "%s", message);
    c->s.params_checked = 1;
    return ST_OK;
}

static void rt_update(Instance *c) {
    double *v = c->s.v;
    model_derivatives(v + VR_X, v + VR_U, v + VR_P, v + VR_DX);
    model_outputs(v + VR_X, v + VR_U, v + VR_P, v + VR_Y);
}

static int rt_get_real(Instance *c, const unsigned *vr, size_t n, double *value) {
    size_t i;
    int need_update = 0;
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_VR) return rt_error(c, "plant '%s': unknown value reference %u", MODEL_NAME, vr[i]);
        if (vr[i] >= VR_DX && vr[i] < VR_U) need_update = 1;
        if (vr[i] >= VR_Y && vr[i] < VR_P) need_update = 1;
    }
    if (need_update) {
        if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
        rt_update(c);
    }
    for (i = 0; i < n; i++) value[i] = c->s.v[vr[i]];
    return ST_OK;
}

static int rt_set_real(Instance *c, const unsigned *vr, size_t n, const double *value) {
    size_t i;
    for (i = 0; i < n; i++) {
        unsigned r = vr[i];
        double x = value[i];
        if (r >= N_VR) return rt_error(c, "plant '%s': unknown value reference %u", MODEL_NAME, r);
        if (r >= VR_X && r < VR_DX) {
            if (c->phase != PH_INSTANTIATED && c->phase != PH_INIT)
                return rt_error(c, "plant '%s': the start value of state '%s' can only be set before the end of "
                                   "initialization (then use SetContinuousStates)", MODEL_NAME, model_names[r]);
        } else if (r >= VR_U && r < VR_Y) {
            /* inputs can be set at any time */
        } else if (r >= VR_P) {
            int positive = 0;
#if MODEL_HAS_CS
            positive = (r == VR_STEP);
#endif
            if (c->phase == PH_CONT)
                return rt_error(c, "plant '%s': tunable parameter '%s' can only be changed in Event Mode, "
                                   "not in Continuous-Time Mode", MODEL_NAME, model_names[r]);
            if (!(x >= model_min[r] && x <= model_max[r]) || (positive && !(x > 0.0)))
                return rt_error(c, "plant '%s': parameter '%s' = %.17g%s is outside its range [%g, %g]%s",
                                MODEL_NAME, model_names[r], x, model_units[r], model_min[r], model_max[r],
                                model_units[r]);
            c->s.params_checked = 0;
        } else {
            return rt_error(c, "plant '%s': variable '%s' (value reference %u) cannot be set", MODEL_NAME,
                            model_names[r], r);
        }
        c->s.v[r] = x;
    }
    return ST_OK;
}

#if MODEL_HAS_CS
static int rt_states_finite(Instance *c) {
    int i;
    for (i = 0; i < NX; i++)
        if (!isfinite(c->s.v[VR_X + i]))
            return rt_error(c, "plant '%s': state '%s' is not finite (%g) at t = %.17g", MODEL_NAME,
                            model_names[VR_X + i], c->s.v[VR_X + i], c->s.v[VR_TIME]);
    return ST_OK;
}

/* Classical RK4 with inputs held over the step; ceil(H/rk4_step) equal substeps end exactly at t + H. */
static int rt_do_step(Instance *c, double t, double H) {
    double *v = c->s.v, *x = v + VR_X;
    const double *u = v + VR_U, *p = v + VR_P;
    double h = v[VR_STEP], dt;
    long n, k;
    int i;
    if (!(H >= 0.0) || !isfinite(H))
        return rt_error(c, "plant '%s': communication step size %g must be finite and >= 0", MODEL_NAME, H);
    if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
    v[VR_TIME] = t;
    if (H == 0.0) return ST_OK;
    n = (long)ceil(H / h - 1e-9);
    if (n < 1) n = 1;
    dt = H / (double)n;
    for (k = 0; k < n; k++) {
        model_derivatives(x, u, p, c->k1);
        for (i = 0; i < NX; i++) c->xt[i] = x[i] + 0.5 * dt * c->k1[i];
        model_derivatives(c->xt, u, p, c->k2);
        for (i = 0; i < NX; i++) c->xt[i] = x[i] + 0.5 * dt * c->k2[i];
        model_derivatives(c->xt, u, p, c->k3);
        for (i = 0; i < NX; i++) c->xt[i] = x[i] + dt * c->k3[i];
        model_derivatives(c->xt, u, p, c->k4);
        for (i = 0; i < NX; i++) x[i] += dt / 6.0 * (c->k1[i] + 2.0 * c->k2[i] + 2.0 * c->k3[i] + c->k4[i]);
    }
    v[VR_TIME] = t + H;
    return rt_states_finite(c);
}
#endif

static int rt_row(unsigned r) {
    if (r >= VR_DX && r < VR_U) return (int)(r - VR_DX);
    if (r >= VR_Y && r < VR_P) return NX + (int)(r - VR_Y);
    return -1;
}

static int rt_col(unsigned r) {
    if (r >= VR_X && r < VR_DX) return (int)(r - VR_X);
    if (r >= VR_U && r < VR_Y) return NX + (int)(r - VR_U);
    return -1;
}

/* sensitivity = J seed (forward) or J^T seed (adjoint), J from the exact Jacobian */
static int rt_derivative(Instance *c, const unsigned *unknowns, size_t n_unknowns, const unsigned *knowns,
                         size_t n_knowns, const double *seed, double *sensitivity, int adjoint) {
    const double *v = c->s.v;
    size_t i, j;
    for (i = 0; i < n_unknowns; i++)
        if (unknowns[i] >= N_VR || rt_row(unknowns[i]) < 0)
            return rt_error(c, "plant '%s': unknown %u of a directional derivative is not a state derivative "
                               "or an output", MODEL_NAME, unknowns[i]);
    for (j = 0; j < n_knowns; j++)
        if (knowns[j] >= N_VR || rt_col(knowns[j]) < 0)
            return rt_error(c, "plant '%s': known %u of a directional derivative is not a state or an input",
                            MODEL_NAME, knowns[j]);
    if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
    model_jacobian(v + VR_X, v + VR_U, v + VR_P, c->jac);
    if (!adjoint) {
        for (i = 0; i < n_unknowns; i++) {
            double sum = 0.0;
            int row = rt_row(unknowns[i]);
            for (j = 0; j < n_knowns; j++) sum += c->jac[row * JAC_COLS + rt_col(knowns[j])] * seed[j];
            sensitivity[i] = sum;
        }
    } else {
        for (j = 0; j < n_knowns; j++) {
            double sum = 0.0;
            int col = rt_col(knowns[j]);
            for (i = 0; i < n_unknowns; i++) sum += seed[i] * c->jac[rt_row(unknowns[i]) * JAC_COLS + col];
            sensitivity[j] = sum;
        }
    }
    return ST_OK;
}

static int rt_get_state(Instance *c, void **state) {
    Snapshot *s = (Snapshot *)*state;
    if (s == NULL) {
        s = (Snapshot *)malloc(sizeof(Snapshot));
        if (s == NULL) return rt_error(c, "plant '%s': out of memory for an FMU state", MODEL_NAME);
    }
    *s = c->s;
    *state = s;
    return ST_OK;
}

static int rt_set_state(Instance *c, const void *state) {
    if (state == NULL) return rt_error(c, "plant '%s': FMU state is NULL", MODEL_NAME);
    c->s = *(const Snapshot *)state;
    return ST_OK;
}

static int rt_free_state(void **state) {
    if (state != NULL && *state != NULL) {
        free(*state);
        *state = NULL;
    }
    return ST_OK;
}

static int rt_serialize(Instance *c, const void *state, unsigned char *bytes, size_t size) {
    unsigned header[2];
    if (state == NULL) return rt_error(c, "plant '%s': FMU state is NULL", MODEL_NAME);
    if (size != SERIAL_SIZE)
        return rt_error(c, "plant '%s': serialized FMU state needs %u bytes, got %u", MODEL_NAME,
                        (unsigned)SERIAL_SIZE, (unsigned)size);
    header[0] = SNAPSHOT_MAGIC;
    header[1] = N_VR;
    memcpy(bytes, header, sizeof header);
    memcpy(bytes + sizeof header, state, sizeof(Snapshot));
    return ST_OK;
}

static int rt_deserialize(Instance *c, const unsigned char *bytes, size_t size, void **state) {
    unsigned header[2];
    if (size != SERIAL_SIZE)
        return rt_error(c, "plant '%s': serialized FMU state has %u bytes, expected %u", MODEL_NAME,
                        (unsigned)size, (unsigned)SERIAL_SIZE);
    memcpy(header, bytes, sizeof header);
    if (header[0] != SNAPSHOT_MAGIC || header[1] != N_VR)
        return rt_error(c, "plant '%s': serialized FMU state does not belong to this model", MODEL_NAME);
    if (*state == NULL) {
        *state = malloc(sizeof(Snapshot));
        if (*state == NULL) return rt_error(c, "plant '%s': out of memory for an FMU state", MODEL_NAME);
    }
    memcpy(*state, bytes + sizeof header, sizeof(Snapshot));
    return ST_OK;
}

static int rt_set_states(Instance *c, const double *x, size_t n) {
    if (n != NX) return rt_error(c, "plant '%s': %u continuous states given, the model has %d", MODEL_NAME,
                                 (unsigned)n, NX);
    memcpy(c->s.v + VR_X, x, NX * sizeof(double));
    return ST_OK;
}

static int rt_get_states(Instance *c, double *x, size_t n) {
    if (n != NX) return rt_error(c, "plant '%s': %u continuous states requested, the model has %d", MODEL_NAME,
                                 (unsigned)n, NX);
    memcpy(x, c->s.v + VR_X, NX * sizeof(double));
    return ST_OK;
}

static int rt_get_derivatives(Instance *c, double *dx, size_t n) {
    if (n != NX) return rt_error(c, "plant '%s': %u derivatives requested, the model has %d", MODEL_NAME,
                                 (unsigned)n, NX);
    if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
    rt_update(c);
    memcpy(dx, c->s.v + VR_DX, NX * sizeof(double));
    return ST_OK;
}

static int rt_get_nominals(Instance *c, double *nominals, size_t n) {
    size_t i;
    if (n != NX) return rt_error(c, "plant '%s': %u nominals requested, the model has %d", MODEL_NAME,
                                 (unsigned)n, NX);
    for (i = 0; i < n; i++) nominals[i] = 1.0;
    return ST_OK;
}

static int rt_exit_initialization(Instance *c) {
    if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
    c->phase = c->is_cs ? PH_STEP : PH_EVENT;
    return ST_OK;
}

static int rt_no_variables(Instance *c, const char *type, size_t n) {
    if (n == 0) return ST_OK;
    return rt_error(c, "plant '%s': the model has no variables of type %s", MODEL_NAME, type);
}

static int rt_unsupported(Instance *c, const char *function) {
    return rt_error(c, "plant '%s': %s is not supported by this FMU", MODEL_NAME, function);
}

#define INSTANCE_OR_ERROR(comp) \
    Instance *c = (Instance *)(comp); \
    if (c == NULL) return ERROR_STATUS
#define REQUIRE(function, phases) \
    if (!rt_allowed(c, function, phases)) return ERROR_STATUS
"""

_FMI2_API = r"""/* FMI 2.0 wrapper of the generated model; see the runtime above. */
#include "fmi2Functions.h"

#define API_FIELDS fmi2CallbackLogger logger; fmi2ComponentEnvironment environment;
#define ERROR_STATUS fmi2Error
""" + _RUNTIME + r"""
static void api_log(Instance *c, int status, const char *category, const char *message) {
    if (c != NULL && c->logger != NULL)
        c->logger(c->environment, c->name, (fmi2Status)status, category, "%s", message);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    size_t i;
    INSTANCE_OR_ERROR(comp);
    for (i = 0; i < nCategories; i++)
        if (categories[i] == NULL || strcmp(categories[i], "logStatusError") != 0) {
            rt_error(c, "plant '%s': unknown log category '%s'", MODEL_NAME, categories[i] ? categories[i] : "");
            return fmi2Error;
        }
    c->logging_on = loggingOn;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    Instance *c;
    const char *problem = NULL;
    (void)fmuResourceLocation; (void)visible;
    if (fmuGUID == NULL || strcmp(fmuGUID, MODEL_TOKEN) != 0)
        problem = "the GUID does not match the one this binary was built with";
    if (fmuType == fmi2ModelExchange && !MODEL_HAS_ME) problem = "this FMU does not support Model Exchange";
    if (fmuType == fmi2CoSimulation && !MODEL_HAS_CS) problem = "this FMU does not support Co-Simulation";
    if (problem != NULL) {
        if (functions != NULL && functions->logger != NULL)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                              "plant '%s': %s", MODEL_NAME, problem);
        return NULL;
    }
    c = rt_new(instanceName, fmuType == fmi2CoSimulation, loggingOn);
    if (c == NULL) return NULL;
    if (functions != NULL) {
        c->logger = functions->logger;
        c->environment = functions->componentEnvironment;
    }
    return c;
}

void fmi2FreeInstance(fmi2Component comp) { rt_free((Instance *)comp); }

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    INSTANCE_OR_ERROR(comp);
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    REQUIRE("fmi2SetupExperiment", IN(PH_INSTANTIATED));
    c->s.v[VR_TIME] = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2EnterInitializationMode", IN(PH_INSTANTIATED));
    c->phase = PH_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2ExitInitializationMode", IN(PH_INIT));
    return (fmi2Status)rt_exit_initialization(c);
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2Terminate", IN(PH_EVENT) | IN(PH_CONT) | IN(PH_STEP));
    c->phase = PH_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    rt_reset(c);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_get_real(c, vr, nvr, value);
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2SetReal", ALIVE);
    return (fmi2Status)rt_set_real(c, vr, nvr, value);
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "Integer", nvr);
}
fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "Boolean", nvr);
}
fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "String", nvr);
}
fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "Integer", nvr);
}
fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "Boolean", nvr);
}
fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "String", nvr);
}

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_get_state(c, state);
}
fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_set_state(c, state);
}
fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    INSTANCE_OR_ERROR(comp); (void)c;
    return (fmi2Status)rt_free_state(state);
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size) {
    INSTANCE_OR_ERROR(comp); (void)c; (void)state;
    *size = SERIAL_SIZE;
    return fmi2OK;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_serialize(c, state, (unsigned char *)bytes, size);
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_deserialize(c, (const unsigned char *)bytes, size, state);
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_derivative(c, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown, 0);
}

/* ---- Model Exchange ---- */
fmi2Status fmi2EnterEventMode(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2EnterEventMode", IN(PH_EVENT) | IN(PH_CONT));
    c->phase = PH_EVENT;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *info) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2NewDiscreteStates", IN(PH_EVENT));
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2EnterContinuousTimeMode", IN(PH_EVENT));
    c->phase = PH_CONT;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    INSTANCE_OR_ERROR(comp); (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE("fmi2CompletedIntegratorStep", IN(PH_CONT));
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2SetTime", IN(PH_EVENT) | IN(PH_CONT));
    c->s.v[VR_TIME] = time;
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2SetContinuousStates", IN(PH_EVENT) | IN(PH_CONT));
    return (fmi2Status)rt_set_states(c, x, nx);
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real derivatives[], size_t nx) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_get_derivatives(c, derivatives, nx);
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real eventIndicators[], size_t ni) {
    INSTANCE_OR_ERROR(comp); (void)eventIndicators;
    if (ni != 0) return (fmi2Status)rt_error(c, "plant '%s': the model has no event indicators", MODEL_NAME);
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_get_states(c, x, nx);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x_nominal[], size_t nx) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_get_nominals(c, x_nominal, nx);
}

/* ---- Co-Simulation ---- */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)nvr; (void)order; (void)value;
    return (fmi2Status)rt_unsupported(c, "fmi2SetRealInputDerivatives (canInterpolateInputs=false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)nvr; (void)order; (void)value;
    return (fmi2Status)rt_unsupported(c, "fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder=0)");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    INSTANCE_OR_ERROR(comp); (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE("fmi2DoStep", IN(PH_STEP));
#if MODEL_HAS_CS
    return (fmi2Status)rt_do_step(c, currentCommunicationPoint, communicationStepSize);
#else
    (void)currentCommunicationPoint; (void)communicationStepSize;
    return (fmi2Status)rt_unsupported(c, "fmi2DoStep");
#endif
}

fmi2Status fmi2CancelStep(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_unsupported(c, "fmi2CancelStep (doStep never returns fmi2Pending)");
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value) {
    INSTANCE_OR_ERROR(comp); (void)c;
    if (s != fmi2DoStepStatus) return fmi2Discard;
    *value = fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value) {
    INSTANCE_OR_ERROR(comp);
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = c->s.v[VR_TIME];
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value) {
    INSTANCE_OR_ERROR(comp); (void)c; (void)s; (void)value;
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value) {
    INSTANCE_OR_ERROR(comp); (void)c;
    if (s != fmi2Terminated) return fmi2Discard;
    *value = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value) {
    INSTANCE_OR_ERROR(comp); (void)c; (void)s; (void)value;
    return fmi2Discard;
}
"""

_FMI3_API = r"""/* FMI 3.0 wrapper of the generated model; see the runtime above. */
#include "fmi3Functions.h"

#define API_FIELDS fmi3LogMessageCallback logger; fmi3InstanceEnvironment environment;
#define ERROR_STATUS fmi3Error
""" + _RUNTIME + r"""
static void api_log(Instance *c, int status, const char *category, const char *message) {
    if (c != NULL && c->logger != NULL) c->logger(c->environment, (fmi3Status)status, category, message);
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    size_t i;
    INSTANCE_OR_ERROR(instance);
    for (i = 0; i < nCategories; i++)
        if (categories[i] == NULL || strcmp(categories[i], "logStatusError") != 0) {
            rt_error(c, "plant '%s': unknown log category '%s'", MODEL_NAME, categories[i] ? categories[i] : "");
            return fmi3Error;
        }
    c->logging_on = loggingOn;
    return fmi3OK;
}

static fmi3Instance instantiate(fmi3String instanceName, fmi3String token, int is_cs, const char *problem,
                                fmi3Boolean loggingOn, fmi3InstanceEnvironment environment,
                                fmi3LogMessageCallback logMessage) {
    Instance *c;
    char message[512];
    if (token == NULL || strcmp(token, MODEL_TOKEN) != 0)
        problem = "the instantiationToken does not match the one this binary was built with";
    if (problem != NULL) {
        if (logMessage != NULL) {
            snprintf(message, sizeof message, "plant '%s': %s", MODEL_NAME, problem);
            logMessage(environment, fmi3Error, "logStatusError", message);
        }
        return NULL;
    }
    c = rt_new(instanceName, is_cs, loggingOn);
    if (c == NULL) return NULL;
    c->logger = logMessage;
    c->environment = environment;
    return c;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)resourcePath; (void)visible;
    return instantiate(instanceName, instantiationToken, 0,
                       MODEL_HAS_ME ? NULL : "this FMU does not support Model Exchange", loggingOn,
                       instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    const char *problem = NULL;
    (void)resourcePath; (void)visible; (void)earlyReturnAllowed; (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables; (void)intermediateUpdate;
    if (!MODEL_HAS_CS) problem = "this FMU does not support Co-Simulation";
    else if (eventModeUsed) problem = "event mode is not supported in Co-Simulation (hasEventMode=false)";
    return instantiate(instanceName, instantiationToken, 1, problem, loggingOn, instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)resourcePath; (void)visible; (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    return instantiate(instanceName, instantiationToken, 0, "this FMU does not support Scheduled Execution",
                       loggingOn, instanceEnvironment, logMessage);
}

void fmi3FreeInstance(fmi3Instance instance) { rt_free((Instance *)instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    INSTANCE_OR_ERROR(instance);
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    REQUIRE("fmi3EnterInitializationMode", IN(PH_INSTANTIATED));
    c->s.v[VR_TIME] = startTime;
    c->phase = PH_INIT;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3ExitInitializationMode", IN(PH_INIT));
    return (fmi3Status)rt_exit_initialization(c);
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3EnterEventMode", IN(PH_EVENT) | IN(PH_CONT));
    c->phase = PH_EVENT;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3Terminate", IN(PH_EVENT) | IN(PH_CONT) | IN(PH_STEP));
    c->phase = PH_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    rt_reset(c);
    return fmi3OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
    INSTANCE_OR_ERROR(instance);
    if (nValues != nValueReferences)
        return (fmi3Status)rt_error(c, "plant '%s': nValues (%u) != nValueReferences (%u) for scalar variables",
                                    MODEL_NAME, (unsigned)nValues, (unsigned)nValueReferences);
    return (fmi3Status)rt_get_real(c, valueReferences, nValueReferences, values);
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3SetFloat64", ALIVE);
    if (nValues != nValueReferences)
        return (fmi3Status)rt_error(c, "plant '%s': nValues (%u) != nValueReferences (%u) for scalar variables",
                                    MODEL_NAME, (unsigned)nValues, (unsigned)nValueReferences);
    return (fmi3Status)rt_set_real(c, valueReferences, nValueReferences, values);
}

#define NO_VARIABLES(kind, ctype, qualifier) \
fmi3Status fmi3Get##kind(fmi3Instance instance, const fmi3ValueReference valueReferences[], \
                         size_t nValueReferences, ctype values[], size_t nValues) { \
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)values; (void)nValues; \
    return (fmi3Status)rt_no_variables(c, #kind, nValueReferences); \
} \
fmi3Status fmi3Set##kind(fmi3Instance instance, const fmi3ValueReference valueReferences[], \
                         size_t nValueReferences, qualifier ctype values[], size_t nValues) { \
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)values; (void)nValues; \
    return (fmi3Status)rt_no_variables(c, #kind, nValueReferences); \
}
NO_VARIABLES(Float32, fmi3Float32, const)
NO_VARIABLES(Int8, fmi3Int8, const)
NO_VARIABLES(UInt8, fmi3UInt8, const)
NO_VARIABLES(Int16, fmi3Int16, const)
NO_VARIABLES(UInt16, fmi3UInt16, const)
NO_VARIABLES(Int32, fmi3Int32, const)
NO_VARIABLES(UInt32, fmi3UInt32, const)
NO_VARIABLES(Int64, fmi3Int64, const)
NO_VARIABLES(UInt64, fmi3UInt64, const)
NO_VARIABLES(Boolean, fmi3Boolean, const)
NO_VARIABLES(String, fmi3String, const)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, size_t valueSizes[], fmi3Binary values[], size_t nValues) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)valueSizes; (void)values; (void)nValues;
    return (fmi3Status)rt_no_variables(c, "Binary", nValueReferences);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const size_t valueSizes[], const fmi3Binary values[],
                         size_t nValues) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)valueSizes; (void)values; (void)nValues;
    return (fmi3Status)rt_no_variables(c, "Binary", nValueReferences);
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Clock values[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)values;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Clock values[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)values;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    INSTANCE_OR_ERROR(instance); (void)valueReference; (void)nDependencies;
    return (fmi3Status)rt_unsupported(c, "fmi3GetNumberOfVariableDependencies (see ModelStructure)");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    INSTANCE_OR_ERROR(instance); (void)dependent; (void)elementIndicesOfDependent; (void)independents;
    (void)elementIndicesOfIndependents; (void)dependencyKinds; (void)nDependencies;
    return (fmi3Status)rt_unsupported(c, "fmi3GetVariableDependencies (see ModelStructure)");
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_get_state(c, FMUState);
}
fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_set_state(c, FMUState);
}
fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    INSTANCE_OR_ERROR(instance); (void)c;
    return (fmi3Status)rt_free_state(FMUState);
}
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {
    INSTANCE_OR_ERROR(instance); (void)c; (void)FMUState;
    *size = SERIAL_SIZE;
    return fmi3OK;
}
fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_serialize(c, FMUState, serializedState, size);
}
fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_deserialize(c, serializedState, size, FMUState);
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns,
                                        const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[],
                                        size_t nSensitivity) {
    INSTANCE_OR_ERROR(instance);
    if (nSeed != nKnowns || nSensitivity != nUnknowns)
        return (fmi3Status)rt_error(c, "plant '%s': directional derivative needs nSeed == nKnowns and "
                                       "nSensitivity == nUnknowns", MODEL_NAME);
    return (fmi3Status)rt_derivative(c, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity, 0);
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    INSTANCE_OR_ERROR(instance);
    if (nSeed != nUnknowns || nSensitivity != nKnowns)
        return (fmi3Status)rt_error(c, "plant '%s': adjoint derivative needs nSeed == nUnknowns and "
                                       "nSensitivity == nKnowns", MODEL_NAME);
    return (fmi3Status)rt_derivative(c, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity, 1);
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_unsupported(c, "fmi3EnterConfigurationMode (no structural parameters)");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_unsupported(c, "fmi3ExitConfigurationMode (no structural parameters)");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)intervals; (void)qualifiers;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)counters; (void)resolutions; (void)qualifiers;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)shifts;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)counters; (void)resolutions;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)intervals;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)counters; (void)resolutions;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)shifts;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)counters; (void)resolutions;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_unsupported(c, "fmi3EvaluateDiscreteStates (providesEvaluateDiscreteStates=false)");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3UpdateDiscreteStates", IN(PH_EVENT));
    *discreteStatesNeedUpdate = fmi3False;
    *terminateSimulation = fmi3False;
    *nominalsOfContinuousStatesChanged = fmi3False;
    *valuesOfContinuousStatesChanged = fmi3False;
    *nextEventTimeDefined = fmi3False;
    *nextEventTime = 0.0;
    return fmi3OK;
}

/* ---- Model Exchange ---- */
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3EnterContinuousTimeMode", IN(PH_EVENT));
    c->phase = PH_CONT;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    INSTANCE_OR_ERROR(instance); (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE("fmi3CompletedIntegratorStep", IN(PH_CONT));
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3SetTime", IN(PH_EVENT) | IN(PH_CONT));
    c->s.v[VR_TIME] = time;
    return fmi3OK;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3SetContinuousStates", IN(PH_EVENT) | IN(PH_CONT));
    return (fmi3Status)rt_set_states(c, continuousStates, nContinuousStates);
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_get_derivatives(c, derivatives, nContinuousStates);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators) {
    INSTANCE_OR_ERROR(instance); (void)eventIndicators;
    if (nEventIndicators != 0)
        return (fmi3Status)rt_error(c, "plant '%s': the model has no event indicators", MODEL_NAME);
    return fmi3OK;
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_get_states(c, continuousStates, nContinuousStates);
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_get_nominals(c, nominals, nContinuousStates);
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
    INSTANCE_OR_ERROR(instance); (void)c;
    *nEventIndicators = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
    INSTANCE_OR_ERROR(instance); (void)c;
    *nContinuousStates = NX;
    return fmi3OK;
}

/* ---- Co-Simulation ---- */
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_unsupported(c, "fmi3EnterStepMode (hasEventMode=false)");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)nValueReferences; (void)orders; (void)values;
    (void)nValues;
    return (fmi3Status)rt_unsupported(c, "fmi3GetOutputDerivatives (maxOutputDerivativeOrder=0)");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    int status;
    INSTANCE_OR_ERROR(instance); (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE("fmi3DoStep", IN(PH_STEP));
#if MODEL_HAS_CS
    status = rt_do_step(c, currentCommunicationPoint, communicationStepSize);
#else
    (void)currentCommunicationPoint; (void)communicationStepSize;
    status = rt_unsupported(c, "fmi3DoStep");
#endif
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (lastSuccessfulTime) *lastSuccessfulTime = c->s.v[VR_TIME];
    return (fmi3Status)status;
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    INSTANCE_OR_ERROR(instance); (void)clockReference; (void)activationTime;
    return (fmi3Status)rt_unsupported(c, "fmi3ActivateModelPartition");
}
"""

_HEADERS = {
    "2.0": ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"),
    "3.0": ("fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h"),
}


def _fmpy_c_code_dir() -> Path:
    import fmpy

    return Path(fmpy.__file__).parent / "c-code"


# --------------------------------------------------------------------------- build
def _find_cmake() -> str:
    found = shutil.which("cmake")
    if found:
        return found
    try:
        import cmake  # PyPI package "cmake"

        candidate = Path(cmake.CMAKE_BIN_DIR) / ("cmake.exe" if os.name == "nt" else "cmake")
        if candidate.is_file():
            return str(candidate)
    except ImportError:
        pass
    raise FMUBuildError("cannot build the FMU binary: no 'cmake' program on PATH and the PyPI package 'cmake' "
                        "is not installed; install it with `python -m pip install cmake` (or your system's "
                        "package manager), or export with binary=False for a source-only FMU")


def _check_compiler() -> None:
    compiler = os.environ.get("CC")
    if compiler and shutil.which(compiler.split()[0]):
        return
    if os.name == "nt" or any(shutil.which(name) for name in ("cc", "gcc", "clang")):
        return
    raise FMUBuildError("cannot build the FMU binary: no C compiler found (looked for $CC, cc, gcc, clang); "
                        "install one, e.g. `sudo apt-get install gcc` on Debian/Ubuntu or Xcode's command line "
                        "tools on macOS, or export with binary=False for a source-only FMU")


def _run(command: list[str], what: str, plant: str) -> None:
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        tail = "\n".join(result.stdout.strip().splitlines()[-40:])
        raise FMUBuildError(f"building the FMU binary of plant '{plant}' failed during {what} "
                            f"(exit code {result.returncode}): {' '.join(command)}\n{tail}")


def _build_binary(stage: Path, build_dir: Path, plant: SymbolicPlant) -> None:
    """Compile the sources in ``stage`` into ``stage/binaries/<platform>`` with FMPy's CMake project."""
    from fmpy.build import create_cmake_settings

    cmake = _find_cmake()
    _check_compiler()
    build_dir.mkdir(parents=True, exist_ok=True)
    options = {} if os.name == "nt" else {"CMAKE_C_STANDARD_LIBRARIES:STRING": "-lm"}
    create_cmake_settings(stage, build_dir, configuration="Release", cmake_options=options)
    source_dir = _fmpy_c_code_dir().as_posix()
    _run([cmake, "-S", source_dir, "-B", build_dir.as_posix()], "CMake configuration", plant.name)
    _run([cmake, "--build", build_dir.as_posix(), "--target", "install", "--config", "Release"],
         "compilation", plant.name)


# ---------------------------------------------------------------------------- export
def _timestamp(timestamp: _dt.datetime | None) -> str:
    if timestamp is None:
        epoch = os.environ.get("SOURCE_DATE_EPOCH")
        timestamp = (_dt.datetime.fromtimestamp(int(epoch), _dt.timezone.utc) if epoch
                     else _dt.datetime.now(_dt.timezone.utc))
    if timestamp.tzinfo is None:
        timestamp = timestamp.replace(tzinfo=_dt.timezone.utc)
    return timestamp.astimezone(_dt.timezone.utc).replace(microsecond=0).strftime("%Y-%m-%dT%H:%M:%SZ")


def _token(files: dict[str, bytes]) -> str:
    digest = hashlib.sha256()
    for name in sorted(files):
        digest.update(name.encode() + b"\0" + files[name] + b"\0")
    h = digest.hexdigest()
    return f"{{{h[0:8]}-{h[8:12]}-{h[12:16]}-{h[16:20]}-{h[20:32]}}}"


def fmu_files(plant: SymbolicPlant | str, fmi_version: str = "2.0", interfaces: str | Iterable[str] = ("cs", "me"),
              *, start_time: float = 0.0, stop_time: float = 10.0, step_size: float = 1e-2,
              tolerance: float = 1e-6, internal_step: float | None = None,
              timestamp: _dt.datetime | None = None) -> dict[str, bytes]:
    """The text files of the FMU (modelDescription.xml and sources/*) without the binary."""
    plant = _resolve_plant(plant)
    version = _resolve_version(fmi_version)
    chosen = _resolve_interfaces(interfaces)
    for label, value in (("start_time", start_time), ("stop_time", stop_time), ("step_size", step_size),
                         ("tolerance", tolerance)):
        if not math.isfinite(float(value)):
            raise ValueError(f"plant '{plant.name}': {label} must be finite, got {value!r}")
    if not stop_time > start_time or not step_size > 0 or not tolerance > 0:
        raise ValueError(f"plant '{plant.name}': need stop_time > start_time, step_size > 0 and tolerance > 0 "
                         f"(got {start_time}, {stop_time}, {step_size}, {tolerance})")
    internal = float(step_size if internal_step is None else internal_step)
    if not (internal > 0 and math.isfinite(internal)):
        raise ValueError(f"plant '{plant.name}': internal_step must be positive and finite, got {internal_step!r}")
    has_cs, has_me = "cs" in chosen, "me" in chosen
    layout = _layout(plant, has_cs, internal)
    experiment = (float(start_time), float(stop_time), float(step_size), float(tolerance))
    runtime_name = "fmi2.c" if version == "2.0" else "fmi3.c"
    sources = ["model.c", runtime_name]
    texts = _model_sources(plant, layout, has_cs, has_me)
    texts[runtime_name] = _FMI2_API if version == "2.0" else _FMI3_API
    files = {f"sources/{name}": text.encode() for name, text in texts.items()}
    for header in _HEADERS[version]:
        files[f"sources/{header}"] = (_fmpy_c_code_dir() / header).read_bytes()
    if version == "3.0":
        files["sources/buildDescription.xml"] = _build_description(plant, sources).encode()

    def description(token: str, stamp: str) -> str:
        if version == "2.0":
            return _model_description_2(plant, layout, chosen, token, stamp, experiment, sources)
        return _model_description_3(plant, layout, chosen, token, stamp, experiment)

    files["modelDescription.xml"] = description(_TOKEN_PLACEHOLDER, "1970-01-01T00:00:00Z").encode()
    token = _token(files)
    files = {name: data.replace(_TOKEN_PLACEHOLDER.encode(), token.encode()) for name, data in files.items()}
    files["modelDescription.xml"] = description(token, _timestamp(timestamp)).encode()
    return files


def export_fmu(plant: SymbolicPlant | str, path: str | os.PathLike, fmi_version: str = "2.0",
               interfaces: str | Iterable[str] = ("cs", "me"), *, binary: bool = True, start_time: float = 0.0,
               stop_time: float = 10.0, step_size: float = 1e-2, tolerance: float = 1e-6,
               internal_step: float | None = None, timestamp: _dt.datetime | None = None,
               work_dir: str | os.PathLike | None = None) -> Path:
    """Write ``plant`` as an FMU to ``path`` and return the path.

    plant : a SymbolicPlant or a name from ``blocks.robots.models.PLANTS``.
    fmi_version : "2.0" or "3.0".
    interfaces : "cs" (Co-Simulation) and/or "me" (Model Exchange), or "cs,me".
    binary : build the binary for this platform (needs cmake and a C compiler);
        False writes a source-only FMU.
    start_time, stop_time, step_size, tolerance : the DefaultExperiment (s).
    internal_step : default of the CS parameter ``rk4_step`` (s); step_size if None.
    timestamp : generationDateAndTime (now, or $SOURCE_DATE_EPOCH, if None).
    work_dir : where to stage and build (a temporary directory if None).
    """
    plant = _resolve_plant(plant)
    path = Path(path)
    files = fmu_files(plant, fmi_version, interfaces, start_time=start_time, stop_time=stop_time,
                      step_size=step_size, tolerance=tolerance, internal_step=internal_step, timestamp=timestamp)
    if not path.parent.is_dir():
        raise ValueError(f"cannot write the FMU of plant '{plant.name}' to {path}: "
                         f"directory {path.parent} does not exist")
    if binary:
        with tempfile.TemporaryDirectory(dir=work_dir, prefix=f"fmu-{plant.name}-") as tmp:
            stage = Path(tmp) / "fmu"
            for name, data in files.items():
                target = stage / name
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(data)
            _build_binary(stage, Path(tmp) / "build", plant)
            for binary_path in sorted((stage / "binaries").rglob("*")):
                if binary_path.is_file():
                    files[binary_path.relative_to(stage).as_posix()] = binary_path.read_bytes()
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name in sorted(files):
            info = zipfile.ZipInfo(name, date_time=_ZIP_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = (0o755 if name.startswith("binaries/") else 0o644) << 16
            archive.writestr(info, files[name])
    path.write_bytes(buffer.getvalue())
    return path
