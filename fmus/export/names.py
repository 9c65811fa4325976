"""The names of an exported FMU's variables: FMI's structured naming convention, which every exported
modelDescription.xml declares (``variableNamingConvention="structured"``, FMI 2.0 section 2.2.9 and
FMI 3.0 section 2.4.7.1 give the same grammar):

    name       = identifier | "der(" identifier ["," unsignedInteger] ")"
    identifier = B-name [arrayIndices] {"." B-name [arrayIndices]}
    B-name     = nondigit {digit | nondigit} | Q-name
    Q-name     = "'" (Q-char | escape) {Q-char | escape} "'"

``robot.q[1]``, ``der(robot.x)`` and ``'my block'.k`` are names; ``my block.k``, ``x\\n`` and ``été`` are
not (FMPy's ``validate_fmu`` says so too). A Q-name's escapes (``\\'``, ``\\n``...) are refused here:
FMPy's validator reads them otherwise than the standard, so a name holding one would not validate.
"""

from __future__ import annotations

import re

__all__ = ["STRUCTURED_RULE", "is_structured_name"]

_Q_CHAR = r"[A-Za-z0-9_!#$%&()*+,\-./:;<=>?@\[\]^{}|~ ]"
_B_NAME = rf"(?:[A-Za-z_][A-Za-z0-9_]*|'{_Q_CHAR}+')"
_INDICES = r"(?:\[[0-9]+(?:,[0-9]+)*\])"
_IDENTIFIER = rf"{_B_NAME}{_INDICES}?(?:\.{_B_NAME}{_INDICES}?)*"
_NAME = re.compile(rf"(?:{_IDENTIFIER}|der\({_IDENTIFIER}(?:,[0-9]+)?\))\Z")

#: the rule, for messages
STRUCTURED_RULE = ("FMI's structured naming convention: parts joined by '.', each an identifier (ASCII letters, "
                   "digits, _; not first a digit) or quoted in '' (ASCII letters, digits, space and "
                   "!#$%&()*+,-./:;<=>?@[]^{}|~), each with an optional index such as [1] or [1,2]")


def is_structured_name(name: object) -> bool:
    """``name`` is a variable name under FMI's structured naming convention (the module docstring)."""
    return isinstance(name, str) and _NAME.match(name) is not None
