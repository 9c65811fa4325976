"""Variables that say two things, refused naming both: one name for two variables, and two variables on one
value reference where the FMI standard does not let them share it.

A value reference is what the C functions know a variable by; two variables on one reference are one
value (an *alias set*). The standard's rules:

* **FMI 3.0** (2.4.7, ``valueReference``): value references are unique among all variables; an alias is
  an ``<Alias>`` element of its variable (FMPy lists it as a variable whose ``alias`` is that variable),
  so any two variables that share a reference are refused, whatever their types and causalities.
* **FMI 2.0** (2.2.7): references are unique per base type (Real; Integer and Enumeration, both set by
  ``fmi2SetInteger``; Boolean; String) but for aliases, for which (p. 51) "variables a and b that can
  both be set with fmi2SetXXX cannot be alias variables", "at most one variable of the same alias set of
  variables with variability != constant can have a start attribute", and a constant can only be an
  alias of constants, all of one start value; and (p. 54) aliases are "only allowed if the behavior of
  the FMU would be exactly the same as if a and b would not be treated as alias variables". A variable
  can be set with ``fmi2Set{Type}`` if it is an input, or not constant and has a start value
  (initial exact or approx: parameters among them).

What is refused, with ``validate`` or without: in FMI 2.0, two settable variables of one set (setting one
would overwrite the other: two inputs, an input and a parameter); the independent variable (time) in a set
with a settable one (setting it would set time); an output in a set with an input while the output's
ModelStructure dependencies do not list that input (the output *is* the input, the FMU says it does not
depend on it: the master would read it before setting it). With ``validate`` also the constant rules.
An output that is an alias of a local, or of a parameter, or of an input it declares it depends on, is
what tools write (OpenModelica does) and is accepted.
"""

from __future__ import annotations

from blocks.untrusted.shown import shown

from .errors import FmuError

__all__ = ["check_aliases", "constant_problems"]

#: FMI 2.0's base type of each variable type: the value reference namespaces
_BASE = {"Real": "Real", "Integer": "Integer", "Enumeration": "Integer", "Boolean": "Boolean", "String": "String"}


def _label(v) -> str:
    return f"{shown(v.name)} ({v.causality or 'local'})"


def _settable(v) -> bool:
    return v.causality == "input" or (v.variability != "constant" and v.start is not None)


def _sets(md) -> dict:
    """{(base type, value reference): [variables]} of the FMI 2.0 alias sets of two or more."""
    sets: dict = {}
    for v in md.modelVariables:
        sets.setdefault((_BASE.get(v.type, v.type), v.valueReference), []).append(v)
    return {k: vs for k, vs in sets.items() if len(vs) > 1}


def check_aliases(md, name: str) -> None:
    """Raise :class:`~.errors.FmuError` naming both variables for a name given twice or an alias the module
    docstring refuses."""
    seen: dict = {}
    for v in md.modelVariables:
        other = seen.setdefault(v.name, v)
        if other is not v:
            raise FmuError(f"{name!r}: two variables are named {shown(v.name)} (value references "
                           f"{other.valueReference} and {v.valueReference}): a model description that says two things")
    if md.fmiVersion.startswith("3"):
        owners: dict = {}
        for v in md.modelVariables:
            if getattr(v, "alias", None) is not None:  # an <Alias> element of its variable
                continue
            other = owners.setdefault(v.valueReference, v)
            if other is not v:
                raise FmuError(f"{name!r}: variables {_label(other)} and {_label(v)} share value reference "
                               f"{v.valueReference}; FMI 3.0 value references are unique (an alias is an "
                               "<Alias> element of its variable)")
        return
    depends = {u.variable.name: u.dependencies for u in md.outputs}
    for (base, vr), vs in _sets(md).items():
        where = f"{name!r}: variables {{}} and {{}} share the {base} value reference {vr}"
        settable = [v for v in vs if _settable(v)]
        if len(settable) > 1:
            a, b = settable[:2]
            raise FmuError(where.format(_label(a), _label(b)) + f" and can both be set with fmi2Set{base}: "
                           "FMI 2.0 does not allow such aliases (setting one would overwrite the other)")
        time = next((v for v in vs if v.causality == "independent"), None)
        if time is not None and settable:
            raise FmuError(where.format(_label(time), _label(settable[0])) + ": the independent variable "
                           "cannot be an alias of a variable that can be set")
        for out in (v for v in vs if v.causality == "output"):
            for inp in (v for v in vs if v.causality == "input"):
                deps = depends.get(out.name)
                if deps is not None and all(d is not inp for d in deps):
                    raise FmuError(where.format(_label(out), _label(inp)) + ": the output is the input, but its "
                                   "ModelStructure dependencies do not list it (the FMU says two things)")


def constant_problems(md) -> list[str]:
    """FMI 2.0's rules on constants in alias sets (checked with ``validate``): a constant is an alias of
    constants only, all of one start value."""
    if md.fmiVersion.startswith("3"):
        return []
    problems = []
    for (base, vr), vs in _sets(md).items():
        constants = [v for v in vs if v.variability == "constant"]
        if constants and len(constants) != len(vs):
            other = next(v for v in vs if v.variability != "constant")
            problems.append(f"The constant {shown(constants[0].name)} and the {other.variability or 'continuous'} "
                            f"{shown(other.name)} share the {base} value reference {vr}; a constant can only be "
                            "an alias of constants.")
        elif len({str(v.start) for v in constants if v.start is not None}) > 1:
            problems.append(f"The constants {shown(constants[0].name)} and {shown(constants[1].name)} share the "
                            f"{base} value reference {vr} with different start values.")
    return problems
