"""The C sources of an exported FMU: the model generated from the system's sympy expressions and the
static runtime, both rendered from the templates in ``templates/``.

``model.h``/``model.c``: f, g, the exact Jacobian, the hit (H and F) and the parameter checks
(``sympy.ccode`` after ``cse``), the variables' names, units, start values and ranges. ``fmi2.c``/``fmi3.c``: the FMI API of
either version around the shared runtime (``templates/runtime.c``). The placeholder scheme is described
in each template's head comment and implemented by :func:`render`.
"""

from __future__ import annotations

import math
from importlib.resources import files
from typing import Sequence

import sympy as sp

from blocks.symbolic import SymbolicSystem
from blocks.symbolic.c_text import c_comment, c_string
from blocks.symbolic.ccode import c_expression, c_statements, c_support, needed_support, render as render_template

from .identity import GENERATION_TOOL, TOKEN_PLACEHOLDER
from .layout import Layout

__all__ = ["render", "model_sources", "runtime_source", "RUNTIME_FILES"]

#: the FMI API file of each version (in sources/ of the FMU)
RUNTIME_FILES = {"2.0": "fmi2.c", "3.0": "fmi3.c"}


def render(template: str, **values: str) -> str:
    """The template ``templates/<template>`` without its head comment, each ``@NAME@`` replaced by ``values[NAME]``."""
    return render_template(template, (files(__package__) / "templates" / template).read_text(encoding="utf-8"), **values)


def runtime_source(version: str) -> str:
    """``fmi2.c`` or ``fmi3.c``: the FMI API of ``version`` with the shared runtime."""
    return render(RUNTIME_FILES[version], RUNTIME=render("runtime.c"))


def _c_double(value: float | None, default: str = "0.0") -> str:
    if value is None:
        return default
    if math.isinf(value):
        return "HUGE_VAL" if value > 0 else "-HUGE_VAL"
    return repr(float(value))


def _c_body(exprs: Sequence[sp.Expr], target, skip_zeros: bool, rename: dict) -> str:
    """C statements computing target[k] = exprs[k] with common sub-expressions hoisted, one per line,
    the model's symbols renamed to the C arrays."""
    return "\n".join(c_statements([sp.sympify(e) for e in exprs], target, skip_zeros, rename=rename))


def _check(system: SymbolicSystem, con, to_c) -> str:
    """The C of one parameter constraint: if it fails, the message ``model 'NAME': parameters violate
    CONDITION (p1=value, ...): MESSAGE``. The format is made here of ``%s`` and ``%.17g`` only; every text
    (the names, the condition, the user's message) is an argument, so none is read as a format."""
    condition = c_expression(con.condition.xreplace(to_c))
    used = [(i, s) for i, s in enumerate(system.parameter_symbols) if s in con.condition.free_symbols]
    fmt = "%s (" + ", ".join("%s=%.17g" for _ in used) + "): %s"
    args = [c_string(f"model '{system.name}': parameters violate {con.text}")]
    args += [f"{c_string(s.name)}, p[{i}]" for i, s in used] + [c_string(con.message)]
    return (f"    if (!({condition})) {{\n"
            f"        snprintf(message, size, {c_string(fmt)}, {', '.join(args)});\n"
            f"        return 1;\n    }}\n")


def model_sources(system: SymbolicSystem, layout: Layout, has_cs: bool, has_me: bool) -> dict[str, str]:
    """``model.h`` and ``model.c`` of ``system``: {file name: text}."""
    nx, nu, ny, npar = system.n_states, system.n_inputs, system.n_outputs, len(system.parameters)
    nxd, nh = len(system.discrete_states), len(system.held)
    arrays = {name: sp.IndexedBase(name, shape=(max(n, 1),))
              for name, n in (("x", nx), ("xd", nxd), ("h", nh), ("u", nu), ("p", npar))}
    to_c = {}
    for name, symbols in (("x", system.state_symbols), ("xd", system.discrete_symbols), ("h", system.held_symbols),
                          ("u", system.input_symbols), ("p", system.parameter_symbols)):
        to_c.update({s: arrays[name][i] for i, s in enumerate(symbols)})
    if system.time is not None:
        to_c[system.time] = sp.Symbol("t", real=True)

    jac = system.jacobian_expressions()
    n_cols = nx + nu
    top = jac["dfdx"].row_join(jac["dfdu"]) if nu else jac["dfdx"]
    bottom = (jac["dgdx"].row_join(jac["dgdu"]) if nu else jac["dgdx"]) if ny else sp.zeros(0, n_cols)
    full = top.col_join(bottom) if ny else top
    head = dict(GENERATION_TOOL=c_comment(GENERATION_TOOL), PLANT=c_comment(system.name),
                DESCRIPTION=c_comment(system.description))

    header = render(
        "model.h", **head, NAME_STRING=c_string(system.name), TOKEN_STRING=c_string(TOKEN_PLACEHOLDER),
        HAS_CS=str(int(has_cs)), HAS_ME=str(int(has_me)), NX=str(nx), NXD=str(nxd), NH=str(nh), NU=str(nu),
        NY=str(ny), NP=str(npar), HAS_CLOCK=str(int(system.has_clock)),
        SAMPLE_TIME=_c_double(system.sample_time), OFFSET=_c_double(system.offset),
        STEP_IN_LIST=", rk4_step" if has_cs else "", VR_X=str(layout.vr_x), VR_DX=str(layout.vr_dx),
        VR_U=str(layout.vr_u), VR_Y=str(layout.vr_y), VR_P=str(layout.vr_p), VR_X0=str(layout.vr_x0),
        VR_XD=str(layout.vr_xd), VR_H=str(layout.vr_h),
        VR_STEP_LINE=f"#define VR_STEP {layout.vr_step}" if has_cs else "/* no VR_STEP: Model Exchange only */",
        N_VR=str(layout.n_vr))

    checks = [_check(system, con, to_c) for con in system.constraints]
    hit_targets = [f"xd_next[{i}]" for i in range(nxd)] + [f"h_next[{i}]" for i in range(nh)]
    every = (system.derivative_expressions + system.output_expressions + system.update_expressions
             + system.held_expressions + tuple(full))
    source = render(
        "model.c", **head, SUPPORT=c_support(needed_support(every)),
        NAMES=",\n    ".join(c_string(v.name) for v in layout.variables),
        UNITS=",\n    ".join(c_string("" if v.unit is None else " " + v.unit) for v in layout.variables),
        STARTS=", ".join(_c_double(v.start) for v in layout.variables),
        MINS=", ".join(_c_double(v.min, "-HUGE_VAL") for v in layout.variables),
        MAXS=", ".join(_c_double(v.max, "HUGE_VAL") for v in layout.variables),
        DERIVATIVES=_c_body(system.derivative_expressions, "dx", False, to_c),
        OUTPUTS=_c_body(system.output_expressions, "y", False, to_c),
        JACOBIAN=_c_body(list(full), "jac", True, to_c),
        HIT=_c_body(system.update_expressions + system.held_expressions, hit_targets, False, to_c),
        CHECKS="".join(checks))
    return {"model.h": header, "model.c": source}
