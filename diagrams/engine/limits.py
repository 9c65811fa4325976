"""What a run may ask, checked before anything runs: finite times, a master step no longer than the
run, at most :data:`MAX_STEPS` steps, and a log that fits in this machine's memory (with how to log
less where it does not)."""

from __future__ import annotations

import math
import os

from ..errors import RunRequestError

__all__ = ["MAX_STEPS", "check_step", "check_times", "check_steps", "check_log_size", "available_memory"]

#: The most master steps a run may take (hours even where the whole loop runs in C); a module
#: attribute a user may raise.
MAX_STEPS = 10 ** 10


def _seconds(value) -> float:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else math.nan


def check_step(dt) -> float:
    """The master step ``dt`` as a float, or :class:`RunRequestError` unless it is a positive number."""
    if not (math.isfinite(_seconds(dt)) and dt > 0):
        raise RunRequestError(f"master step dt = {dt!r} must be a positive number of seconds")
    return float(dt)


def check_times(t0, t_end, dt) -> tuple[float, float]:
    """``(t0, t_end)`` as floats, or :class:`RunRequestError`: both finite, ``t_end`` after ``t0``, the
    master step ``dt`` no longer than the run (one step of the whole run is no simulation)."""
    a, b = _seconds(t0), _seconds(t_end)
    for name, value, given in (("t0", a, t0), ("t_end", b, t_end)):
        if not math.isfinite(value):
            raise RunRequestError(f"{name} = {given!r} must be a finite number of seconds")
    if not b > a:
        raise RunRequestError(f"t_end = {t_end!r} must be after t0 = {t0!r}")
    if dt > b - a:
        raise RunRequestError(f"the master step dt = {dt:g} s is longer than the run (t_end - t0 = {b - a:g} s): "
                              "choose dt at most t_end - t0 (a fraction of the fastest time constant)")
    return a, b


def check_steps(steps: float, dt: float) -> None:
    """RunRequestError if a run of ``steps`` master steps of ``dt`` is more than :data:`MAX_STEPS`."""
    if steps > MAX_STEPS:
        raise RunRequestError(f"the run would take {steps:.4g} master steps of dt = {dt:g} s, more than the limit of "
                              f"{MAX_STEPS:.0e} (diagrams.engine.limits.MAX_STEPS): choose a larger dt or a shorter run")


def available_memory() -> int | None:
    """Bytes of memory this process can still take (Linux's MemAvailable, else the physical memory),
    or None where neither is known."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, OSError, ValueError):
        return None


def _size(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.3g} {unit}"
        n /= 1024
    return f"{n:.3g} PiB"  # pragma: no cover - the loop returns


def check_log_size(compiled, points: float, kept, native: bool, memory: int | None = None) -> None:
    """RunRequestError if ``points`` logged points of the signals ``kept`` (indices, None: all) would
    not fit in ``memory`` bytes (default: :func:`available_memory`). The estimate is what the loops
    hold: the C loop 8 bytes a value; the Python loops a row of every signal's values as Python
    floats in lists (about 32 bytes a value and 72 a signal), then the result's arrays."""
    memory = available_memory() if memory is None else memory
    if memory is None:
        return
    signals = compiled.signals
    values = sum(signals[i].size for i in (range(len(signals)) if kept is None else kept)) + 1
    per_point = 8.0 * values
    if not native:
        per_point += 56 + sum(72 + 32 * s.size for s in signals)
    need = points * per_point
    if need <= 0.8 * memory:
        return
    raise RunRequestError(
        f"the run would log {points:.4g} points of {values - 1} values (about {_size(need)}), more than the "
        f"{_size(memory)} of memory free: log fewer points (log_interval, a multiple of dt), fewer signals "
        "(signals=[...]), or run a shorter time")
