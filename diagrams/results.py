"""Simulation results: the time vector and every logged signal by ``"block.port"`` name.

A signal's array has its port's type (:func:`blocks.dtypes.result_dtype`): float64 for reals, int64 and
uint64 for integers (exact, to 2**64 - 1), bool for Booleans, object arrays of ``str`` and ``bytes``."""

from __future__ import annotations

import csv
import re
from itertools import chain
from pathlib import Path

import numpy as np

from blocks.dtypes import result_dtype

try:  # a dependency (pyproject.toml): formats floats (repr's digits) many times faster; without it
    import orjson  # (a bare checkout) the same bytes come from repr alone
except ImportError:
    orjson = None

__all__ = ["Result", "csv_rows"]

_CRLF = "\r\n"  # the csv module's line terminator
_INTEGER = re.compile(r"-?[0-9]+")


def _csv_rows_repr(table: np.ndarray) -> bytes:
    """:func:`csv_rows` with ``float.__repr__`` only: one ``%`` per row, no csv module."""
    row = ",".join(["%s"] * table.shape[1]) + _CRLF
    return "".join(map(row.__mod__, zip(*[map(float.__repr__, table.ravel().tolist())] * table.shape[1]))).encode()


def csv_rows(table) -> bytes:
    """The text ``csv.writer(f).writerows(table.tolist())`` writes for a 2-D float64 array, as ASCII
    bytes: each value as ``repr``, ``,`` between them, ``\\r\\n`` after each row.

    With orjson its digits are the same (both the shortest that read back, the nearest of those)
    and so is its layout, except where ``repr`` uses an exponent (``|x| < 1e-4``, ``|x| >= 1e16``)
    or writes ``nan``/``inf``: those few values are written by ``repr`` in their place."""
    table = np.asarray(table)
    if table.ndim != 2 or table.dtype != np.float64:
        raise ValueError(f"csv_rows needs a 2-D float64 array, got a {table.ndim}-D {table.dtype} one")
    if table.shape[0] == 0 or table.shape[1] == 0:
        return _CRLF.encode() * table.shape[0]  # csv writes an empty row as a bare line end
    if orjson is None:
        return _csv_rows_repr(table)
    mag = np.abs(table)
    own = ~(mag >= 1e-4) & (mag != 0.0) | (mag >= 1e16)  # nan: ~(nan >= 1e-4) holds
    values = table[own].tolist()  # in C order, as orjson meets them
    table = np.array(table, order="C")  # a copy, whose own values orjson writes as null (nan)
    table[own] = np.nan
    text = orjson.dumps(table, option=orjson.OPT_SERIALIZE_NUMPY)[2:-2].replace(b"],[", b"\r\n")
    if values:
        parts = text.split(b"null")
        text = b"".join(chain.from_iterable(zip(parts, [v.encode() for v in map(float.__repr__, values)])))
        text += parts[-1]
    return text + b"\r\n"


class Logged:
    """Rows logged by the C loop (:mod:`diagrams.engine.native.loop`): ``time`` (shape (n,)) and
    ``data`` {signal index: its C-ordered (n, size) array}, of the signals kept only. A run's
    ``times`` list holds the times of its other rows only (a Logged block carries its own)."""

    __slots__ = ("time", "data")

    def __init__(self, time: np.ndarray, data: dict[int, np.ndarray]):
        self.time, self.data = time, data

    def __len__(self) -> int:
        return len(self.time)


def _part(row, i: int, size: int) -> np.ndarray:
    """Signal ``i``'s values in one entry of a run's rows: a :class:`Logged` block, or one row of
    per-signal values (the Python loops')."""
    return row.data[i] if isinstance(row, Logged) else np.asarray(row[i], dtype=float).reshape(1, size)


class Result:
    """``res.time`` (shape (n,)) and ``res["block.port"]`` (shape (n, size)).

    ``res.units[name]`` is the port's unit string; ``res.names`` lists the
    signals in evaluation order.
    """

    def __init__(self, time, signals: dict[str, np.ndarray], units: dict[str, str | None] | None = None):
        self.time = np.asarray(time, dtype=float)
        self.signals = dict(signals)
        self.terminated: str | None = None  # why a block ended the run early (TerminateSimulation)
        self.units = dict(units or {})

    @classmethod
    def from_rows(cls, compiled, times, rows, keep=None) -> "Result":
        """The result of a run's logged ``rows`` (each the per-signal values of one point, whose time
        is the next of ``times``, or a :class:`Logged` block of points, used as it is)."""
        blocks = any(isinstance(r, Logged) for r in rows)  # the C loop's: floats only
        sigs, units = {}, {}
        for i, s in compiled.result_signals(keep):
            dtype = result_dtype(compiled.blocks[s.block].output_port(s.port).dtype)
            if blocks:
                data = (rows[0].data[i] if len(rows) == 1 else
                        np.concatenate([_part(r, i, s.size) for r in rows]))
            elif rows:
                data = np.array([r[i] for r in rows], dtype=dtype).reshape(len(rows), s.size)
            else:
                data = np.zeros((0, s.size), dtype=dtype)
            sigs[s.name], units[s.name] = data, s.unit
        if blocks:  # the Logged blocks' times in their place among the listed ones
            listed = iter(times)
            times = rows[0].time if len(rows) == 1 else np.concatenate(
                [r.time if isinstance(r, Logged) else [next(listed)] for r in rows])
        return cls(times, sigs, units)

    @property
    def names(self) -> list[str]:
        return list(self.signals)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.signals[name]
        except KeyError:
            raise KeyError(f"no signal {name!r} in the result; signals: {self.names}") from None

    def __contains__(self, name) -> bool:
        return name in self.signals

    def __len__(self) -> int:
        return len(self.time)

    def __repr__(self):
        span = f"{self.time[0]:g}..{self.time[-1]:g} s" if len(self.time) else "empty"
        return f"<Result {span}, {len(self.time)} samples, signals: {', '.join(self.names)}>"

    def slice(self, mask) -> "Result":
        """The samples where ``mask`` is true."""
        return Result(self.time[mask], {k: v[mask] for k, v in self.signals.items()}, self.units)

    def at(self, t: float) -> dict[str, np.ndarray]:
        """Every signal at the logged time nearest to ``t``."""
        i = int(np.argmin(np.abs(self.time - t)))
        return {k: v[i] for k, v in self.signals.items()}

    def first_non_finite(self):
        """``(signal name, time)`` of the earliest non-finite value (evaluation order breaks ties), or None."""
        reals = {name: data for name, data in self.signals.items() if data.dtype.kind == "f"}
        if all(np.isfinite(data).all() for data in reals.values()):
            return None  # the common case, without a per-row pass
        best = None
        for name, data in reals.items():
            bad = ~np.isfinite(data).all(axis=1)
            if bad.any():
                i = int(np.argmax(bad))
                if best is None or i < best[1]:
                    best = (name, i)
        return None if best is None else (best[0], float(self.time[best[1]]))

    # -- files -------------------------------------------------------------------------
    def columns(self) -> list[str]:
        """CSV column names: ``time``, then ``block.port`` or ``block.port[i]`` (1-based) per scalar."""
        cols = ["time"]
        for name, data in self.signals.items():
            size = data.shape[1]
            cols += [name] if size == 1 else [f"{name}[{i + 1}]" for i in range(size)]
        return cols

    def to_csv(self, path) -> Path:
        """Write the result in FMPy's CSV layout (a ``time`` column, then one per scalar)."""
        path = Path(path)
        reals = all(d.dtype == np.float64 for d in self.signals.values())
        table = np.column_stack([self.time] + [d for d in self.signals.values()]) if len(self.time) and reals \
            else None
        with path.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(self.columns())
            if table is not None:
                f.flush()  # the header, then the rows' bytes beneath the text layer
                f.buffer.write(csv_rows(table))
            elif len(self.time):  # typed signals: each column's values written exactly
                cols = [[repr(float(t)) for t in self.time]]
                for data in self.signals.values():
                    cols += [[_text(v) for v in data[:, j].tolist()] for j in range(data.shape[1])]
                w.writerows(zip(*cols))
        return path

    @classmethod
    def read_csv(cls, path) -> "Result":
        """Read a CSV written by :meth:`to_csv` (vector signals are joined back). A column of reals is read
        as float64; one of integers (no point, no exponent) as int64 (uint64 beyond int64), of ``true`` and
        ``false`` as bool; any other as ``str`` (bytes, which :meth:`to_csv` writes in hex, read as that text)."""
        with Path(path).open(newline="") as f:
            reader = csv.reader(f)
            header = next(reader)
            rows = [r for r in reader if r]
        columns = list(zip(*rows)) if rows else [()] * len(header)
        sigs: dict[str, list] = {}
        for col, cells in zip(header[1:], columns[1:]):
            base = col.rsplit("[", 1)[0] if col.endswith("]") else col
            sigs.setdefault(base, []).append(_column(cells))
        time = np.array(columns[0], dtype=float) if rows else np.zeros(0)
        return cls(time, {k: np.column_stack(v) if rows else np.zeros((0, len(v))) for k, v in sigs.items()})


def _text(v) -> str:
    """A value of a typed signal as :meth:`Result.to_csv` writes it: reals by ``repr``, integers in full,
    Booleans ``true``/``false``, bytes in hex, text as it is."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, bytes):
        return v.hex()
    return str(v)


def _column(cells) -> np.ndarray:
    """One CSV column as the array :meth:`Result.to_csv` wrote it from (see :meth:`Result.read_csv`)."""
    if all(c in ("true", "false") for c in cells) and cells:
        return np.array([c == "true" for c in cells])
    if all(_INTEGER.fullmatch(c) for c in cells) and cells:
        values = [int(c) for c in cells]
        return np.array(values, dtype=np.uint64 if max(values) > 2 ** 63 - 1 else np.int64)
    try:
        return np.array(cells, dtype=float)
    except ValueError:
        return np.array(cells, dtype=object)
