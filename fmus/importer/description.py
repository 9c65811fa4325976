"""The model description of an unpacked FMU, read as hostile: bounded and checked before FMPy parses it,
its rules checked as ``fmpy.validation.validate_fmu`` does, and every value the importer uses checked
before it is used.

Before FMPy's parser sees ``modelDescription.xml`` (:func:`read_description`): at most ``limits.xml``
bytes, UTF-8, no document type declaration (:mod:`blocks.untrusted.xml`: no entity can read a file or
expand), FMI 2.0 or 3.0, at most ``limits.variables`` variables and ten times as many dependencies in
its ModelStructure (counted in the text, so that a million variables cost nothing to refuse).

The standard's rules (``validate=True``): FMPy's schema and model checks, read in the same pass, and its
check of structured variable names, which parses each name with an Earley parser (some 7 ms a name: 70 s
for 10^4 variables); here a name that matches a regular expression accepting only what that grammar
accepts (``a.b[1,2]``, ``der(x)``) passes at once, and only the others go to FMPy's parser.

After parsing (:func:`check_values`, whatever ``validate`` says): value references in the 32-bit range
the C functions take; start, min, max and nominal values numbers of their type (finite, as FMI requires:
no ``NaN`` or ``INF``); array dimensions and the values that size them whole numbers within the limit; the number
of event indicators within it; the default experiment's times finite and its step positive; unit factors
finite and non-zero; model identifiers C identifiers (FMPy makes the binary's path of one: ``/x`` or
``../x`` would load a library from outside the FMU). Variables that say two things (one name or one value
reference twice) are refused by :mod:`.aliases`.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from types import SimpleNamespace

from blocks.untrusted.limits import Budget
from blocks.untrusted.shown import one_line, shown
from blocks.untrusted.xml import XmlError, read

from .aliases import check_aliases, constant_problems
from .errors import FmuError

__all__ = ["read_description", "check_values", "name_problems"]

_VERSION = re.compile(rb'<fmiModelDescription[^>]*?\sfmiVersion\s*=\s*["\']([^"\']*)["\']')
_VARIABLE = re.compile(rb"<(?:ScalarVariable|Float32|Float64|Int8|UInt8|Int16|UInt16|Int32|UInt32|Int64|UInt64|"
                       rb"Boolean|String|Binary|Enumeration|Clock|Alias)[\s/>]")
_DEPENDENCIES = re.compile(rb"\sdependencies\s*=\s*[\"']([^\"']*)[\"']")
# a structured name FMPy's grammar accepts: identifiers, array indices, der(...) (q-names go to FMPy)
_IDENTIFIER = r"[A-Za-z_][A-Za-z0-9_]*(?:\[[0-9]+(?:,[0-9]+)*\])?"
_PLAIN = re.compile(rf"(?:{_IDENTIFIER}(?:\.{_IDENTIFIER})*|der\({_IDENTIFIER}(?:\.{_IDENTIFIER})*(?:,[0-9]+)?\))\Z")
_INT_RANGE = {"Integer": (-2**31, 2**31 - 1), "Enumeration": (-2**63, 2**63 - 1), "Int8": (-2**7, 2**7 - 1),
              "UInt8": (0, 2**8 - 1), "Int16": (-2**15, 2**15 - 1), "UInt16": (0, 2**16 - 1),
              "Int32": (-2**31, 2**31 - 1), "UInt32": (0, 2**32 - 1), "Int64": (-2**63, 2**63 - 1),
              "UInt64": (0, 2**64 - 1)}
_FLOATS = {"Real", "Float64", "Float32"}
_C_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
# FMI 3.0's interface elements and the capability FMPy reads under FMI 2.0's name only
_INTERFACE = {"modelExchange": re.compile(rb"<ModelExchange\s[^>]*>"), "coSimulation": re.compile(rb"<CoSimulation\s[^>]*>")}
_DIRECTIONAL3 = re.compile(rb'\sprovidesDirectionalDerivatives\s*=\s*["\'](?:true|1)["\']')


def fmi_version(xml: bytes) -> str | None:
    """The root's ``fmiVersion``, read before FMPy parses the file (None if unreadable)."""
    m = _VERSION.search(xml)
    return m.group(1).decode("ascii", "replace") if m else None


def _rules_broken(name: str, problems: list) -> FmuError:
    first = one_line(problems[0])
    more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
    return FmuError(f"{name!r} breaks a rule of the FMI standard: {first}{more}; FmuBlock(..., validate=False) "
                    "runs it anyway (as fmpy.simulate_fmu(validate=False) does)")


def read_description(folder, name: str, validate: bool, limits):
    """FMPy's model description of the FMU unpacked in ``folder`` (``name``: the FMU's file name, for
    messages), checked as the module docstring says; :class:`~.errors.FmuError` in one line otherwise."""
    from fmpy import read_model_description
    from fmpy.model_description import ValidationError

    path = Path(folder) / "modelDescription.xml"
    try:
        xml = read(path, limits.xml)
    except FileNotFoundError:
        raise FmuError(f"{name!r} is not an FMU: the archive has no modelDescription.xml") from None
    except XmlError as exc:
        raise FmuError(f"{name!r}: modelDescription.xml is refused: {exc}") from None
    version = fmi_version(xml)
    if version is not None and version.split(".")[0] not in ("2", "3"):
        shown_version = version if re.fullmatch(r"[\w.+-]{1,32}", version) else shown(version)
        raise FmuError(f"{name!r} is an FMI {shown_version} FMU; only FMI 2.0 and 3.0 are supported "
                       "(FMPy's fmpy.simulate_fmu still runs FMI 1.0 FMUs)")
    variables = len(_VARIABLE.findall(xml))
    if variables > limits.variables:
        raise FmuError(f"{name!r} declares {variables} variables, more than the limit of {limits.variables} "
                       f"({Budget.how_to_raise('variables')})")
    dependencies = sum(len(m.split()) for m in _DEPENDENCIES.findall(xml))
    if dependencies > 10 * limits.variables:
        raise FmuError(f"{name!r} declares {dependencies} dependencies in its ModelStructure, more than ten times "
                       f"the limit of {limits.variables} variables ({Budget.how_to_raise('variables')})")
    try:
        md = read_model_description(str(folder), validate=validate, validate_variable_names=False,
                                    validate_model_structure=validate)
    except ValidationError as exc:
        raise _rules_broken(name, exc.problems or ["(no message)"]) from None
    except Exception as exc:  # noqa: BLE001 - lxml's and FMPy's own errors of a malformed file
        raise FmuError(f"{name!r}: malformed modelDescription.xml: {type(exc).__name__}: {one_line(exc)}") from None
    if validate:
        problems = name_problems(md) + constant_problems(md)
        if problems:
            raise _rules_broken(name, problems)
    check_values(md, name, limits)
    check_aliases(md, name)
    if md.fmiVersion.startswith("3"):
        _directional3(md, xml)
    return md


def _directional3(md, xml: bytes) -> None:
    """FMI 3.0's ``providesDirectionalDerivatives`` (plural) on each interface, which FMPy 0.3 leaves false,
    as the FMI 2.0 spelling FMPy's attribute has (``providesDirectionalDerivative``)."""
    for attr, element in _INTERFACE.items():
        kind, tag = getattr(md, attr, None), element.search(xml)
        if kind is not None and tag is not None and _DIRECTIONAL3.search(tag.group(0)):
            kind.providesDirectionalDerivative = True


def name_problems(md) -> list[str]:
    """FMPy's problems with the variable names (its ``_validate_variable_names``), the names matching the
    fast expression of the module docstring passed without its parser."""
    from fmpy import validation

    check = getattr(validation, "_validate_variable_names", None)
    if check is None:  # an FMPy without it: its whole check of the model description
        return [p for p in validation.validate_model_description(md, validate_variable_names=True)
                if "variable name" in p or "illegal" in p]
    if md.variableNamingConvention != "structured":
        return check(md)  # flat: a search for three characters per name
    slow = [v for v in md.modelVariables if not _PLAIN.match(v.name)]
    return check(SimpleNamespace(variableNamingConvention="structured", modelVariables=slow)) if slow else []


def _numbers(text, vtype: str) -> bool:
    """Whether ``text`` (a start/min/max/nominal attribute; FMI 3.0 arrays space-separated) holds values of
    FMI type ``vtype`` (finite numbers; an integer type's in its range; Booleans as FMI writes them)."""
    tokens = str(text).split()
    if vtype == "Boolean":
        return all(t.lower() in ("true", "false", "1", "0") for t in tokens)
    for t in tokens:
        try:
            value = int(t) if vtype in _INT_RANGE and t.lstrip("+-").isdigit() else float(t)
        except (ValueError, OverflowError):
            return False
        if isinstance(value, float) and not math.isfinite(value):
            return False
        if vtype in _INT_RANGE:
            lo, hi = _INT_RANGE[vtype]
            if not lo <= value <= hi:
                return False
    return True


def _whole(value, limit: int) -> bool:
    try:
        n = int(str(value).strip())
    except (TypeError, ValueError):
        return False
    return 0 <= n <= limit


def _finite(value) -> bool:
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError, OverflowError):
        return False


def check_values(md, name: str, limits) -> None:
    """Raise :class:`~.errors.FmuError` naming the variable and attribute unless every value the importer
    takes from ``md`` is as the module docstring says."""
    sizes = {d.valueReference for v in md.modelVariables for d in (v.dimensions or ()) if d.valueReference is not None}
    for v in md.modelVariables:
        what = f"{name!r}: variable {shown(v.name)}"
        vr = v.valueReference
        if not isinstance(vr, int) or isinstance(vr, bool) or not 0 <= vr <= 0xFFFFFFFF:
            raise FmuError(f"{what}: valueReference {shown(vr)} is not a 32-bit unsigned integer")
        if v.type in _FLOATS or v.type in _INT_RANGE or v.type == "Boolean":
            for attr in ("start", "min", "max", "nominal"):
                value = getattr(v, attr, None)
                if value is not None and not _numbers(value, v.type):
                    raise FmuError(f"{what}: {attr}={shown(str(value))} is not a finite {v.type} value")
        if v.valueReference in sizes and v.start is not None and not _whole(v.start, limits.variables):
            raise FmuError(f"{what}: an array size (a dimension's value reference) of start "
                           f"{shown(str(v.start))}, not a whole number from 0 to the limit of {limits.variables} "
                           f"values ({Budget.how_to_raise('variables')})")
        for d in v.dimensions or ():
            if d.start is not None and not _whole(d.start, limits.variables):
                raise FmuError(f"{what}: a dimension of start {shown(str(d.start))}, not a whole number from 0 to "
                               f"the limit of {limits.variables} values ({Budget.how_to_raise('variables')})")
    for kind in (md.coSimulation, md.modelExchange, getattr(md, "scheduledExecution", None)):
        if kind is not None and not _C_IDENTIFIER.match(str(kind.modelIdentifier)):
            raise FmuError(f"{name!r}: modelIdentifier {shown(kind.modelIdentifier)} is not a C identifier (the "
                           "binary's name and its functions' prefix)")
    n = getattr(md, "numberOfEventIndicators", None)
    if n is not None and not _whole(n, limits.variables):
        raise FmuError(f"{name!r}: numberOfEventIndicators={shown(n)} is not a whole number from 0 to the limit "
                       f"of {limits.variables} ({Budget.how_to_raise('variables')})")
    de = md.defaultExperiment
    if de is not None:
        for attr in ("startTime", "stopTime", "tolerance", "stepSize"):
            value = getattr(de, attr, None)
            if value is not None and not _finite(value):
                raise FmuError(f"{name!r}: DefaultExperiment {attr}={shown(str(value))} is not a finite number")
        if de.stepSize is not None and not float(de.stepSize) > 0:
            raise FmuError(f"{name!r}: DefaultExperiment stepSize={shown(str(de.stepSize))} must be > 0")
    for unit in md.unitDefinitions or ():
        b = unit.baseUnit
        if b is None:
            continue
        factor = 1.0 if b.factor is None else b.factor
        if not _finite(factor) or float(factor) == 0.0 or not _finite(0.0 if b.offset is None else b.offset):
            raise FmuError(f"{name!r}: unit {shown(unit.name)}: BaseUnit factor={shown(b.factor)} "
                           f"offset={shown(b.offset)} must be finite, the factor non-zero")
