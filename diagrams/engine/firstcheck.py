"""First-evaluation checks: the first call of each block method in a run is checked against the block's
declaration (:mod:`blocks.contract`), then the bare method takes its place.

The generated code calls its blocks through globals (``out<i>``, ``der<i>``, ``upd<i>``); :func:`arm`
puts a checking wrapper in each, which, once its first result passed, puts the bare method back: after
the first evaluation of every block the hot loop runs exactly as before and pays nothing. A result
that breaks the declaration raises :class:`~diagrams.errors.BlockContractError` (a ``BlockError``)
naming the block, the method, the port and the expected and given sizes.
"""

from __future__ import annotations

from blocks.contract import checked_outputs, checked_vector
from blocks.errors import BlockError

from ..errors import BlockContractError

__all__ = ["arm", "checks", "check_outputs", "check_vector"]


def _contract(check, *args):
    try:
        check(*args)
    except BlockError as exc:
        raise BlockContractError(str(exc)) from None


def check_outputs(blk, ys, method: str = "compute_outputs"):
    """``ys`` if it fits ``blk``'s output ports, else BlockContractError."""
    _contract(checked_outputs, blk, ys, method)
    return ys


def check_vector(blk, method: str, values, n: int, what: str):
    """``values`` if it is ``n`` floats, else BlockContractError."""
    _contract(checked_vector, blk, method, values, n, what)
    return values


def _first(ns, name, fn, check):
    """``fn`` checked at its first call, after which ``ns[name]`` is ``fn`` itself."""
    def first(t, x, u):
        result = check(fn(t, x, u))
        ns[name] = fn
        return result
    return first


def checks(ns, blocks) -> dict:
    """``{global name: (bare method, check of its result)}`` for the block methods the generated
    code in ``ns`` calls (``blocks``: in the generated code's order)."""
    out = {}
    for i, blk in enumerate(blocks):
        if f"out{i}" in ns:
            out[f"out{i}"] = (ns[f"out{i}"], lambda ys, b=blk: check_outputs(b, ys))
        if f"der{i}" in ns:
            out[f"der{i}"] = (ns[f"der{i}"], lambda v, b=blk: check_vector(
                b, "derivatives", v, b.n_states, "continuous states"))
        if f"upd{i}" in ns:
            out[f"upd{i}"] = (ns[f"upd{i}"], lambda v, b=blk: check_vector(
                b, "update", v, b.n_dstates, "discrete states"))
    return out


def arm(ns, checks_: dict) -> None:
    """Put a checking wrapper in ``ns`` for each of ``checks_`` (:func:`checks`), for a new run."""
    for name, (fn, check) in checks_.items():
        ns[name] = _first(ns, name, fn, check)
