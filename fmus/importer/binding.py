"""FMPy's low-level FMU classes, with optional FMI functions bound only when first called.

FMPy binds every function its class declares when the library loads, so a
binary that lacks (or misspells) an optional one (state serialisation,
directional derivatives, input/output derivatives, status queries) fails to
load at all. Here only the functions a run needs are bound at load; the others
on their first call, which then fails with a message naming the function.

Every instance keeps the FMU's own log messages (the logger callback of FMI 2.0,
``logMessage`` of FMI 3.0), so errors can quote them.
"""

from __future__ import annotations

import inspect
import itertools
import types
import typing
from collections import deque
from ctypes import byref, c_char_p, c_int

from fmpy.fmi2 import FMU2Model, FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, \
    fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy import calloc, free

from .archive import FmuError, check_unpacked_binary

__all__ = ["load", "release", "STATUS"]

STATUS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")

_COMMON2 = ("fmi2Instantiate", "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
            "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean",
            "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean")
_COMMON3 = ("fmi3FreeInstance", "fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3Terminate",
            "fmi3GetFloat64", "fmi3SetFloat64")
#: What a run cannot do without; everything else is bound on first use.
REQUIRED = {
    FMU2Model: _COMMON2 + ("fmi2EnterEventMode", "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode",
                           "fmi2CompletedIntegratorStep", "fmi2SetTime", "fmi2SetContinuousStates",
                           "fmi2GetDerivatives", "fmi2GetEventIndicators", "fmi2GetContinuousStates"),
    FMU2Slave: _COMMON2 + ("fmi2DoStep",),
    FMU3Model: _COMMON3 + ("fmi3InstantiateModelExchange", "fmi3EnterContinuousTimeMode", "fmi3SetTime",
                           "fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives",
                           "fmi3GetEventIndicators", "fmi3GetContinuousStates", "fmi3UpdateDiscreteStates",
                           "fmi3EnterEventMode", "fmi3CompletedIntegratorStep"),
    FMU3Slave: _COMMON3 + ("fmi3InstantiateCoSimulation", "fmi3DoStep"),
}


def _bind(fmu, name: str):
    """One C function of the library, typed from the FMPy method's annotations."""
    c_fun = getattr(fmu.dll, name, None)
    if c_fun is None:
        raise FmuError(f"FMU {fmu.instanceName!r}: its binary does not export the FMI function {name}")
    sig = inspect.signature(getattr(fmu, name))
    argtypes = []
    for p in sig.parameters.values():
        ann = p.annotation
        argtypes.append(typing.get_args(ann)[0] if isinstance(ann, types.UnionType) else ann)
    restype = sig.return_annotation
    c_fun.argnames = list(sig.parameters)
    c_fun.argtypes = argtypes
    c_fun.restype = c_char_p if restype is bytes else c_int if restype is int else restype
    return c_fun


class _Functions(dict):
    """Bound functions by name; a missing one is bound when first looked up."""

    def __init__(self, fmu):
        super().__init__()
        self.fmu = fmu

    def __missing__(self, name):
        f = self[name] = _bind(self.fmu, name)
        return f


class _Lazy:
    """Mixed into FMPy's classes: optional functions bound on first use."""

    def _loadFunctions(self):
        self._functions = _Functions(self)
        base = next(c for c in type(self).__mro__ if c in REQUIRED)
        missing = [n for n in REQUIRED[base] if getattr(self.dll, n, None) is None]
        if missing:
            raise FmuError(f"FMU {self.instanceName!r}: its binary lacks the required FMI function(s) "
                           f"{', '.join(missing)}")



class Model2(_Lazy, FMU2Model):
    pass


class Slave2(_Lazy, FMU2Slave):
    pass


class Model3(_Lazy, FMU3Model):
    pass


class Slave3(_Lazy, FMU3Slave):
    pass


_CLASSES = {("2", "me"): Model2, ("2", "cs"): Slave2, ("3", "me"): Model3, ("3", "cs"): Slave3}


# FMI 2.0's logger is variadic: FMPy's C proxy formats the message and calls one logger for the whole
# process (the last one installed). Ours lives as long as the process and sends each message to the log of
# the instance whose componentEnvironment it carries, so no instance's logger can be freed under another.
_LOGS: dict[int, deque] = {}
_KEYS = itertools.count(1)


def _logger2(env, name, status, category, message):
    log = _LOGS.get(env or 0)
    if log is not None:
        _keep(log, status, category, message)


_LOGGER2 = fmi2CallbackLoggerTYPE(_logger2)
_ALLOCATE = fmi2CallbackAllocateMemoryTYPE(calloc)
_FREE = fmi2CallbackFreeMemoryTYPE(free)


def _keep(log, status, category, message):
    text = message.decode("utf-8", "replace") if isinstance(message, bytes) else str(message)
    cat = category.decode("utf-8", "replace") if isinstance(category, bytes) else category
    log.append(f"[{STATUS[status] if 0 <= status < len(STATUS) else status}]{f' {cat}:' if cat else ''} {text}")


def _install_logger(fmu) -> None:
    """(Re)install the process-wide FMI 2.0 logger proxy for ``fmu`` (another library may have
    installed, and freed, its own since)."""
    if fmu.fmi_major == "2":
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(fmu.callbacks))


def release(fmu) -> None:
    """Forget an instance's log routing (after ``FreeInstance``)."""
    _LOGS.pop(getattr(fmu, "log_key", 0), None)


def load(md, folder, interface: str, instance_name: str, logging_on: bool = False):
    """Load the library and instantiate it (FMI ``Instantiate``); returns the FMPy object.

    The object's ``log`` holds the FMU's last 200 log messages.
    """
    version = md.fmiVersion[0]
    kind = md.modelExchange if interface == "me" else md.coSimulation
    cls = _CLASSES[(version, interface)]
    check_unpacked_binary(folder, md, kind.modelIdentifier, instance_name)  # before dlopen (blocks.untrusted.elf)
    try:
        fmu = cls(guid=md.guid, modelIdentifier=kind.modelIdentifier, unzipDirectory=str(folder),
                  instanceName=instance_name)
    except FmuError:
        raise
    except Exception as exc:  # FMPy's "Cannot find/Failed to load shared library ..."
        raise FmuError(f"FMU {instance_name!r}: {exc}") from exc
    fmu.log = deque(maxlen=200)
    fmu.fmi_major = version
    if version == "2":
        cb = fmi2CallbackFunctions()
        cb.logger, cb.allocateMemory, cb.freeMemory = _LOGGER2, _ALLOCATE, _FREE
        fmu.log_key = next(_KEYS)
        cb.componentEnvironment = fmu.log_key
        _LOGS[fmu.log_key] = fmu.log
        fmu.callbacks = cb
        _install_logger(fmu)
        call = lambda: fmu.instantiate(callbacks=cb, loggingOn=logging_on)  # noqa: E731
    else:
        log = fmu.log
        # co-simulation in its basic mode: no event mode, no early return, no intermediate update (FmuBlock)
        basic = {"eventModeUsed": False, "earlyReturnAllowed": False, "intermediateUpdate": None} \
            if interface == "cs" else {}
        call = (lambda: fmu.instantiate(loggingOn=logging_on,  # noqa: E731
                                        logMessage=lambda env, status, cat, msg: _keep(log, status, cat, msg),
                                        **basic))
    try:
        call()
    except Exception as exc:
        messages = "; ".join(fmu.log) or "no log message"
        release(fmu)
        fmu.freeLibrary()
        raise FmuError(f"FMU {instance_name!r}: instantiation failed ({exc}); FMU log: {messages}") from exc
    if not fmu.component:
        release(fmu)
        fmu.freeLibrary()
        raise FmuError(f"FMU {instance_name!r}: instantiation returned NULL; FMU log: "
                       f"{'; '.join(fmu.log) or 'no log message'}")
    return fmu
