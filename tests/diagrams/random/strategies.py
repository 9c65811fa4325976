"""Hypothesis strategies of random **legal** diagrams: :func:`diagrams` and :func:`runs`.

A drawn diagram is a :class:`DiagramSpec`: each block is one line of Python (``"Gain(0.5, size=2)"``,
``"DrawnBlock(inputs=(1, 2), outputs=((1, ()), (2, (1,))), n_states=1, seed=7)"``) or a nested spec (a
subsystem), and the wires are ``("b0.y", "b1.u")`` pairs; :meth:`DiagramSpec.build` makes a fresh
:class:`~diagrams.Diagram` of it, :meth:`DiagramSpec.source` (its ``repr``) the Python that does the same,
so a failing draw is a test to paste.

Blocks come from the library (sources, static maps, routing, tables, linear systems, PID, delays, holds,
noise, Relay, TransportDelay, Function), from ``drawn_blocks.py`` (a Python block and an equation block of
drawn sizes and per-output dependencies, continuous, discrete or static; a state-event and a time-event
hybrid block), an algebraic loop ``y = u + k y`` (a Sum and a Gain, ``|k| < 1``) and subsystems.

Legal by construction: every input is wired (or exposed, where :class:`Options` asks); an input is fed
by an output of a block drawn before it, or by a *free* output of any block (one that depends on no input:
the master evaluates it apart from the block's other outputs where a loop closes through it, as FMI's
per-output dependencies allow), so the only algebraic loops are the drawn ones; sample times and offsets
are multiples of :data:`BASE`, and so of every drawn master step; an input whose size no output has gets a
Constant of its own; a divisor is a Constant away from 0.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass, field

import control
import hypothesis.strategies as st
from hypothesis import assume

import blocks
from blocks.core import Port
from diagrams import Diagram

from tests.diagrams.random.drawn_blocks import FORMS, SMOOTH_FORMS, DrawnBlock, Sawtooth, Toggle, drawn_equations

__all__ = ["BASE", "DiagramSpec", "Options", "RunSpec", "diagrams", "runs", "NAMESPACE"]

#: The grid of every sample time and offset (s); a drawn master step divides it.
BASE = 0.01

#: What a block's line is evaluated with.
NAMESPACE = {**{name: getattr(blocks, name) for name in blocks.library.__all__}, "control": control, "math": math,
             "Port": Port,
             "DrawnBlock": DrawnBlock, "drawn_equations": drawn_equations, "Sawtooth": Sawtooth, "Toggle": Toggle}


# -- the drawn diagram -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DiagramSpec:
    """A drawn diagram: ``blocks`` ``((name, line or DiagramSpec), ...)``, ``wires`` ``((src, dst), ...)``,
    exposed ``inputs`` ``((name, (target, ...)), ...)`` and ``outputs`` ``((name, src), ...)``."""

    name: str
    blocks: tuple
    wires: tuple
    inputs: tuple = ()
    outputs: tuple = ()

    def build(self) -> Diagram:
        """A fresh diagram of this spec (new blocks each time: a run may change a block's memory)."""
        d = Diagram(self.name)
        for name, what in self.blocks:
            d.add(name, what.build() if isinstance(what, DiagramSpec) else eval(what, dict(NAMESPACE)))  # noqa: S307
        for src, dst in self.wires:
            d.connect(src, dst)
        for name, targets in self.inputs:
            d.expose_input(name, *targets)
        for name, src in self.outputs:
            d.expose_output(name, src)
        return d

    def source(self, var: str = "d") -> str:
        """Python that builds the same diagram (with the names of :data:`NAMESPACE`)."""
        lines = [f"{var} = Diagram({self.name!r})"]
        for name, what in self.blocks:
            if isinstance(what, DiagramSpec):
                inner = f"{var}_{name}"
                lines += [what.source(inner), f"{var}.add({name!r}, {inner})"]
            else:
                lines.append(f"{var}.add({name!r}, {what})")
        lines += [f"{var}.connect({src!r}, {dst!r})" for src, dst in self.wires]
        lines += [f"{var}.expose_input({name!r}, {', '.join(map(repr, targets))})" for name, targets in self.inputs]
        lines += [f"{var}.expose_output({name!r}, {src!r})" for name, src in self.outputs]
        return "\n".join(lines)

    __repr__ = source

    def leaves(self, prefix: str = ""):
        """``(flat name, line)`` of every block that is no subsystem, as the flattened diagram names them."""
        for name, what in self.blocks:
            if isinstance(what, DiagramSpec):
                yield from what.leaves(f"{prefix}{name}/")
            else:
                yield f"{prefix}{name}", what

    def kinds(self) -> set[str]:
        """The class (or function) names of the leaves."""
        return {line.split("(", 1)[0] for _, line in self.leaves()}


@dataclass(frozen=True)
class RunSpec:
    """A run: master step ``dt``, ``t_end`` on the grid, ``t_short`` (off the grid: a shortened last
    step) and ``log_interval`` (a multiple of dt)."""

    dt: float
    t_end: float
    t_short: float
    log_interval: float


@st.composite
def runs(draw, max_time: float = 1.0) -> RunSpec:
    """A master step ``BASE / d`` (d in 1, 2, 4), a duration of 5 to ``max_time / BASE`` base steps, a
    shortened variant (a fraction of dt beyond it) and a log interval of 2 to 5 steps."""
    d = draw(st.sampled_from([1, 2, 4]))
    dt = BASE / d
    k = draw(st.integers(5, max(5, round(max_time / BASE))))
    frac = draw(st.sampled_from([0.5, 0.25, 0.7]))
    every = draw(st.integers(2, 5))
    return RunSpec(dt, k * BASE, k * BASE + frac * dt, every * dt)


# -- what may be drawn -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Options:
    """What :func:`diagrams` may draw.

    equations_only: every block has equations (``as_symbolic()``): no Python-only block, so the diagram
        composes into one system (``Diagram.as_system``) and exports as FMUs;
    loops: algebraic loops; hybrid: blocks with events (Relay, Sawtooth, Toggle, TransportDelay);
    discrete: sampled blocks; single_clock: every sampled block on one clock (what an exported model has);
    chattering: static maps discontinuous in their input (Sign, Switch, Quantizer, tables that hold or
        pick the nearest), which a feedback makes chatter; smooth: no kinks either (no Abs, Saturation,
        MinMax, dead zone, rate limiter, tables, limited PID, non-smooth forms): what finite differences
        can check;
    python_blocks: Python-only blocks (DrawnBlock, Function, a matrix Gain) besides the hybrid ones;
    subsystems: diagrams in the diagram (to ``depth`` levels);
    expose_inputs: leave some inputs of the top diagram unwired and expose them (``in0``...);
    expose_outputs: expose every output of the top diagram's blocks (``<block>_<port>``);
    max_blocks, min_blocks: how many blocks are drawn in the top diagram (a subsystem: 1 to half the
        most; Constants added for sizes and divisors come on top);
    time_events: Toggle (time events); records: TransportDelay, whose memory is the inputs at the
        solver's accepted steps (so its output depends on the steps a solver takes);
    grid_jumps: a Step's time and a Pulse's edges on the base grid (so on every master step's grid): a
        fixed step over a jump off its grid makes an error that depends on where in the step the jump
        falls, not on the step alone, which the change from dt/4 to dt/8 does not bound (RK4 at dt/8 was
        off by 2.7e-4 where RK45 at rtol 1e-8 was right).
    """

    equations_only: bool = False
    loops: bool = True
    hybrid: bool = True
    discrete: bool = True
    single_clock: bool = False
    chattering: bool = True
    smooth: bool = False
    python_blocks: bool = True
    subsystems: bool = True
    depth: int = 2
    expose_inputs: bool = False
    expose_outputs: bool = False
    max_blocks: int = 8
    min_blocks: int = 1
    time_events: bool = True
    records: bool = True
    grid_jumps: bool = False


@dataclass
class _Part:
    """One drawn block before wiring: its line (or spec), ports ``[(name, size)]``, outputs ``[(name, size,
    free)]``, and ``pins`` {input: the source it must have}."""

    name: str
    what: object
    inputs: list
    outputs: list
    pins: dict = field(default_factory=dict)


def _ports_of(what) -> tuple[list, list]:
    """``(inputs, outputs)`` of a block line: ``[(name, size)]`` and ``[(name, size, free)]``."""
    blk = eval(what, dict(NAMESPACE))  # noqa: S307
    free = [not blk.output_dependencies(p.name) for p in blk.outputs]
    return [(p.name, p.size) for p in blk.inputs], [(p.name, p.size, f) for p, f in zip(blk.outputs, free)]


# -- numbers and small pieces --------------------------------------------------------------------------------
def _num(lo: float, hi: float, places: int = 3):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False).map(lambda v: round(v, places) + 0.0)  # no -0.0


def _vec(draw, n: int, lo: float, hi: float) -> str:
    values = [draw(_num(lo, hi)) for _ in range(n)]
    return repr(values[0]) if n == 1 else repr(values)


_SIZES = st.sampled_from([1, 1, 1, 2, 3])


class _Context:
    """The options, the clock of a single-clock diagram and a counter for names and seeds."""

    def __init__(self, draw, options: Options):
        self.draw, self.options = draw, options
        self.single = None
        if options.discrete and options.single_clock:
            self.single = (draw(st.integers(1, 4)), draw(st.integers(0, 2)))
        self.seeds = itertools.count(1)

    def clock(self, with_offset: bool = True):
        """``(sample time, offset)`` in seconds; None where the single clock has an offset the block cannot take."""
        if self.single is not None:
            p, o = self.single
            if o and not with_offset:
                return None
        else:
            p = self.draw(st.integers(1, 5))
            o = self.draw(st.integers(0, 3)) if with_offset else 0
        return round(p * BASE, 12), round(o * BASE, 12)


# -- the kinds of block ----------------------------------------------------------------------------------
# Each takes (draw, ctx) and returns a line, or (line, pins) with pins {input: a line of a Constant}.
def _constant(draw, ctx):
    return f"Constant({_vec(draw, draw(_SIZES), -1.0, 1.0)})"


def _step(draw, ctx):
    s = draw(_SIZES)
    on_grid = st.integers(1, 60).map(lambda k: round(k * BASE, 12))
    t = draw(on_grid if ctx.options.grid_jumps else st.one_of(on_grid, _num(0.0, 0.6)))
    return f"Step({t}, {_vec(draw, s, -1, 1)}, {_vec(draw, s, -1, 1)}, size={s})"


def _sine(draw, ctx):
    return f"Sine({draw(_num(-1, 1))}, {draw(_num(0.5, 12))}, {draw(_num(-3, 3))}, {draw(_num(-0.5, 0.5))})"


def _ramp(draw, ctx):
    return f"Ramp({draw(_num(-2, 2))}, {draw(_num(0, 0.5))}, {draw(_num(-1, 1))})"


def _pulse(draw, ctx):
    if ctx.options.grid_jumps:  # period, delay and width whole multiples of BASE
        j = draw(st.integers(5, 50))
        return (f"Pulse({draw(_num(-1, 1))}, {round(j * BASE, 12)}, {draw(st.integers(1, j - 1))} / {j}, "
                f"{round(draw(st.integers(0, 30)) * BASE, 12)})")
    return f"Pulse({draw(_num(-1, 1))}, {draw(_num(0.05, 0.5))}, {draw(_num(0.1, 0.9))}, {draw(_num(0, 0.3))})"


def _chirp(draw, ctx):
    return f"Chirp({draw(_num(0.1, 1))}, {draw(_num(0, 2))}, {draw(_num(0, 5))}, {draw(_num(0.5, 2))})"


def _clock(draw, ctx):
    return "Clock()"


def _from_array(draw, ctx):
    """A table, linear or held; sampled (its first time is its offset) or read at every stage."""
    n, k = draw(st.integers(1, 5)), draw(st.integers(1, 2))
    clock = ctx.clock() if ctx.options.discrete and draw(st.booleans()) else None
    start = round(clock[1] / BASE) if clock else draw(st.integers(0, 10))
    steps = draw(st.lists(st.integers(1, 30), min_size=n - 1, max_size=n - 1))
    times = [round((start + s) * BASE, 12) for s in [0] + list(itertools.accumulate(steps))]
    values = [[draw(_num(-1, 1)) for _ in range(k)] for _ in times]
    hold = clock is not None or (ctx.options.chattering and draw(st.booleans()))
    timing = f", sample_time={clock[0]}" if clock else ""
    return f"FromArray({times}, {values}, {'hold' if hold else 'linear'!r}{timing})"


def _noise(draw, ctx):
    ts, off = ctx.clock()
    s, seed = draw(_SIZES), draw(st.integers(0, 2**40))
    if draw(st.booleans()):
        return f"WhiteNoise({draw(_num(1e-4, 1e-2, 5))}, {ts}, seed={seed}, size={s}, offset={off})"
    return f"UniformNoise(-0.5, 0.5, size={s}, seed={seed}, sample_time={ts}, offset={off})"


def _gain(draw, ctx):
    if ctx.options.python_blocks and not ctx.options.equations_only and draw(st.integers(0, 4)) == 0:
        p, m = draw(st.integers(1, 3)), draw(st.integers(1, 3))
        return f"Gain({[[draw(_num(-1, 1)) for _ in range(m)] for _ in range(p)]})"  # a matrix: Python only
    return f"Gain({draw(_num(-2, 2))}, size={draw(_SIZES)})"


def _offset(draw, ctx):
    s = draw(_SIZES)
    return f"Offset({_vec(draw, s, -1, 1)}, size={s})"


def _sum(draw, ctx):
    return f"Sum({draw(st.sampled_from(['++', '+-', '-+-', '+', '+++']))!r}, size={draw(_SIZES)})"


def _product(draw, ctx):
    s = draw(_SIZES)
    ops = draw(st.sampled_from(["**", "*/", "***", "/"]))
    pins = {f"u{i + 1}": f"Constant({_vec(draw, s, 0.5, 2.0)})" for i, op in enumerate(ops) if op == "/"}
    return f"Product({ops!r}, size={s})", pins


def _saturation(draw, ctx):
    lo = draw(_num(-1, 0))
    return f"Saturation({lo}, {round(lo + draw(_num(0.1, 2)), 3)}, size={draw(_SIZES)})"


def _dead_zone(draw, ctx):
    lo = draw(_num(-0.5, 0))
    return f"DeadZone({lo}, {round(lo + draw(_num(0, 0.5)), 3)}, size={draw(_SIZES)})"


def _abs(draw, ctx):
    return f"Abs(size={draw(_SIZES)})"


def _minmax(draw, ctx):
    return f"MinMax({draw(st.sampled_from(['min', 'max']))!r}, {draw(st.integers(1, 3))}, size={draw(_SIZES)})"


def _quantizer(draw, ctx):
    return f"Quantizer({draw(_num(0.05, 0.5))}, size={draw(_SIZES)})"


def _sign(draw, ctx):
    return f"Sign(size={draw(_SIZES)})"


def _switch(draw, ctx):
    crit = draw(st.sampled_from([">=", ">", "!=0"]))
    return f"Switch({draw(_num(-0.5, 0.5))}, {crit!r}, size={draw(_SIZES)})"


def _mux(draw, ctx):
    return f"Mux({draw(st.lists(st.integers(1, 2), min_size=1, max_size=3))})"


def _demux(draw, ctx):
    return f"Demux({draw(st.lists(st.integers(1, 2), min_size=1, max_size=3))})"


def _lookup1d(draw, ctx):
    n, k = draw(st.integers(2, 5)), draw(st.integers(1, 2))
    bps = sorted({draw(_num(-2, 2, 2)) for _ in range(n)})
    assume(len(bps) >= 2)
    table = [draw(_num(-1, 1)) for _ in bps] if k == 1 else [[draw(_num(-1, 1)) for _ in range(k)] for _ in bps]
    method = draw(st.sampled_from(["linear", "nearest", "hold"])) if ctx.options.chattering else "linear"
    extrap = draw(st.sampled_from(["clip", "linear"])) if method == "linear" else "clip"
    return f"Lookup1D({bps}, {table}, {method!r}, {extrap!r})"


def _lookup2d(draw, ctx):
    rows = sorted({draw(_num(-2, 2, 2)) for _ in range(3)})
    cols = sorted({draw(_num(-2, 2, 2)) for _ in range(2)})
    assume(len(rows) >= 2 and len(cols) >= 2)
    table = [[draw(_num(-1, 1)) for _ in cols] for _ in rows]
    return f"Lookup2D({rows}, {cols}, {table})"


def _function(draw, ctx):
    """A Function of scalar ports whose outputs depend on drawn inputs (at least one on one: a Function
    without direct feedthrough is called with no arguments)."""
    m, p = draw(st.integers(1, 3)), draw(st.integers(1, 2))
    outs = []
    for j in range(p):
        deps = sorted(draw(st.sets(st.integers(0, m - 1), min_size=1 if j == 0 else 0)))
        terms = " + ".join(f"{draw(_num(-1, 1))} * math.tanh(u{i}[0])" for i in deps) or "0.0"
        outs.append((f"y{j}", deps, f"[{draw(_num(-1, 1))} + {terms}]"))
    args = ", ".join(f"u{i}" for i in range(m))
    body = outs[0][2] if p == 1 else "(" + ", ".join(o[2] for o in outs) + ")"
    ports = ", ".join(f"Port('y{j}', depends_on={tuple(f'u{i}' for i in deps)!r})" for j, (_, deps, _) in
                      enumerate(outs))
    inputs = tuple(f"u{i}" for i in range(m))
    return f"Function(lambda {args}: {body}, inputs={inputs!r}, outputs=[{ports}])"


def _integrator(draw, ctx):
    return f"Integrator({_vec(draw, draw(_SIZES), -0.5, 0.5)})"


def _wide(draw, ctx):
    """An integrator of 25 states: with it the master keeps its state as a numpy array."""
    return f"Integrator([{draw(_num(-0.5, 0.5))}] * 25)"


def _stable_matrix(draw, n: int, discrete: bool) -> list:
    """A matrix whose eigenvalues are inside the unit circle (discrete) or left of -0.2 (continuous): a
    diagonal dominated one."""
    a = [[draw(_num(-0.3, 0.3)) for _ in range(n)] for _ in range(n)]
    for i in range(n):
        a[i][i] = draw(_num(-0.4, 0.2)) if discrete else draw(_num(-3.0, -0.3 * n))
    if discrete:
        a = [[round(v / n, 3) for v in row] for row in a]
    return a


def _state_space(draw, ctx):
    n, m, p = draw(st.integers(1, 3)), draw(st.integers(1, 2)), draw(st.integers(1, 2))
    clock = ctx.clock(with_offset=False) if ctx.options.discrete and draw(st.booleans()) else None
    a = _stable_matrix(draw, n, clock is not None)
    b = [[draw(_num(-1, 1)) for _ in range(m)] for _ in range(n)]
    c = [[draw(_num(-1, 1)) for _ in range(n)] for _ in range(p)]
    dd = [[draw(_num(-1, 1)) if draw(st.booleans()) else 0.0 for _ in range(m)] for _ in range(p)]
    x0 = _vec(draw, n, -0.5, 0.5)
    dt = f", {clock[0]}" if clock else ""
    return f"StateSpace(control.ss({a}, {b}, {c}, {dd}{dt}), x0={x0})"


def _transfer_function(draw, ctx):
    roots = [draw(_num(0.5, 4)) for _ in range(draw(st.integers(1, 3)))]
    den = [1.0]
    for r in roots:
        den = [round(a + r * b, 6) for a, b in zip(den + [0.0], [0.0] + den)]
    num = [draw(_num(-2, 2)) for _ in range(draw(st.integers(1, len(den))))]
    assume(any(num))
    return f"TransferFunction(control.tf({num}, {den}))"


def _pid(draw, ctx):
    kp, ki, kd = draw(_num(0, 2)), draw(_num(0, 2)), draw(_num(0, 0.2))
    args = [f"{kp}", f"{ki}", f"{kd}", f"{draw(_num(0.02, 0.2))}"]
    if not ctx.options.smooth and draw(st.booleans()):
        lim = draw(_num(0.2, 2))
        windup = draw(st.sampled_from(["none", "back-calculation", "clamping"]))
        args += [f"u_min={-lim}", f"u_max={lim}", f"anti_windup={windup!r}"]
    clock = ctx.clock(with_offset=False) if ctx.options.discrete and draw(st.booleans()) else None
    if clock:
        args += [f"sample_time={clock[0]}", f"method={draw(st.sampled_from(['forward', 'backward', 'tustin']))!r}"]
    return f"PID({', '.join(args)})"


def _rate_limiter(draw, ctx):
    rising, falling = draw(_num(0.2, 5)), -draw(_num(0.2, 5))
    clock = ctx.clock(with_offset=False) if ctx.options.discrete and draw(st.booleans()) else None
    timing = f"sample_time={clock[0]}" if clock else f"tau={draw(_num(0.05, 0.5))}"
    return f"RateLimiter({rising}, {falling}, {timing}, y0={draw(_num(-0.5, 0.5))}, size={draw(_SIZES)})"


def _delay(draw, ctx):
    clock = ctx.clock(with_offset=False)
    if clock is None:
        return _zoh(draw, ctx)
    s = draw(_SIZES)
    return f"Delay({clock[0]}, n={draw(st.integers(1, 3))}, x0={_vec(draw, s, -0.5, 0.5)}, size={s})"


def _zoh(draw, ctx):
    ts, off = ctx.clock()
    return f"ZeroOrderHold({ts}, size={draw(_SIZES)}, offset={off})"


def _relay(draw, ctx):
    off = draw(_num(-0.5, 0.3))
    return (f"Relay({round(off + draw(_num(0.05, 0.5)), 3)}, {off}, {draw(_num(-1, 1))}, {draw(_num(-1, 1))}, "
            f"initially_on={draw(st.booleans())})")


def _transport_delay(draw, ctx):
    return f"TransportDelay({draw(_num(0.005, 0.2))}, {draw(_num(-0.5, 0.5))})"


def _sawtooth(draw, ctx):
    return f"Sawtooth({draw(_num(0.5, 3))}, {draw(_num(-0.5, 0.5))}, {draw(_num(0.2, 0.6))}, {draw(_num(0, 0.1))})"


def _toggle(draw, ctx):
    return f"Toggle({draw(_num(0.013, 0.3))}, {draw(_num(0.001, 0.2))})"


def _drawn_args(draw, ctx) -> str:
    """The arguments of a DrawnBlock or drawn_equations: sizes, dependencies, states, forms, timing. Some
    inputs (``unread``) may be read by the states only: no output depends on them."""
    m = draw(st.integers(1, 3)) if draw(st.integers(0, 5)) else 0
    inputs = tuple(draw(st.sampled_from([1, 1, 2])) for _ in range(m))
    unread = draw(st.sets(st.integers(0, m - 1), max_size=m - 1)) if m > 1 else set()
    read = st.sets(st.sampled_from(sorted(set(range(m)) - unread))) if m else st.just(set())
    p = draw(st.integers(1, 3))
    outputs = tuple((draw(st.sampled_from([1, 1, 2])), tuple(sorted(draw(read)))) for _ in range(p))
    n = draw(st.integers(0, 2))
    letters = SMOOTH_FORMS if ctx.options.smooth else "".join(FORMS)
    forms = "".join(draw(st.sampled_from(letters)) for _ in range(p + n))
    args = [f"inputs={inputs}", f"outputs={outputs}", f"n_states={n}", f"seed={next(ctx.seeds)}", f"forms={forms!r}"]
    if ctx.options.discrete and draw(st.integers(0, 2)) == 0:  # a third of them sampled
        clock = ctx.clock()
        args += [f"sample_time={clock[0]}", f"offset={clock[1]}"]
    return ", ".join(args)


def _drawn_python(draw, ctx):
    return f"DrawnBlock({_drawn_args(draw, ctx)})"


def _drawn_equations(draw, ctx):
    return f"drawn_equations({_drawn_args(draw, ctx)})"


#: kind -> (its draw, what it needs: kinks, chattering, discrete, hybrid, python, time_events; see _allowed)
KINDS = {
    "constant": (_constant, set()), "gain": (_gain, set()), "sum": (_sum, set()), "integrator": (_integrator, set()),
    "step": (_step, set()), "sine": (_sine, set()), "ramp": (_ramp, set()), "pulse": (_pulse, set()),
    "chirp": (_chirp, set()), "clock": (_clock, set()), "from_array": (_from_array, set()),
    "offset": (_offset, set()), "product": (_product, set()), "mux": (_mux, set()), "demux": (_demux, set()),
    "lookup1d": (_lookup1d, {"kinks"}), "lookup2d": (_lookup2d, {"kinks"}), "state_space": (_state_space, set()),
    "transfer_function": (_transfer_function, set()), "pid": (_pid, set()), "wide": (_wide, set()),
    "drawn_equations": (_drawn_equations, set()),
    "saturation": (_saturation, {"kinks"}), "dead_zone": (_dead_zone, {"kinks"}), "abs": (_abs, {"kinks"}),
    "minmax": (_minmax, {"kinks"}), "rate_limiter": (_rate_limiter, {"kinks"}),
    "quantizer": (_quantizer, {"chattering"}), "sign": (_sign, {"chattering"}), "switch": (_switch, {"chattering"}),
    "noise": (_noise, {"discrete"}), "delay": (_delay, {"discrete"}), "zoh": (_zoh, {"discrete"}),
    "relay": (_relay, {"hybrid", "python"}), "sawtooth": (_sawtooth, {"hybrid", "python"}),
    "toggle": (_toggle, {"hybrid", "python", "time_events"}),
    "transport_delay": (_transport_delay, {"hybrid", "python", "records"}),
    "function": (_function, {"python"}), "drawn_python": (_drawn_python, {"python"}),
}

#: How often each kind is drawn, relative to the others (the generated blocks most: they carry the
#: per-output dependencies).
WEIGHTS = {"drawn_equations": 8, "drawn_python": 7, "function": 2, "gain": 3, "sum": 2, "integrator": 2, "constant": 2,
           "state_space": 2, "wide": 0.3, "loop": 1.5, "subsystem": 1.5}


def _allowed(options: Options, needs: set) -> bool:
    have = {"kinks": not options.smooth, "chattering": options.chattering and not options.smooth,
            "discrete": options.discrete, "hybrid": options.hybrid and not options.equations_only,
            "python": options.python_blocks and not options.equations_only, "time_events": options.time_events,
            "records": options.records}
    return all(have[n] for n in needs)


def _kinds(options: Options, depth: int) -> list[str]:
    names = [k for k, (_, needs) in KINDS.items() if _allowed(options, needs)]
    if options.loops:
        names.append("loop")
    if options.subsystems and depth < options.depth:
        names.append("subsystem")
    table = []
    for name in names:  # a list to sample from, each kind as often as its weight (in tenths)
        table += [name] * max(1, round(10 * WEIGHTS.get(name, 1)))
    order = {name: i for i, name in enumerate(["constant", "gain", "integrator", "sum", "drawn_equations",
                                               "drawn_python"])}
    return sorted(table, key=lambda n: order.get(n, len(order)))  # shrinks towards the first kinds


# -- the diagram ---------------------------------------------------------------------------------------------
def _free_outputs_of_spec(spec: DiagramSpec, frees: dict) -> dict:
    """{exposed output: free?} of a drawn subsystem (``frees``: its blocks' {(block, port): free})."""
    return {name: frees[tuple(src.split(".", 1))] for name, src in spec.outputs}


@st.composite
def _subdiagram(draw, ctx: _Context, name: str, depth: int, top: bool):
    """``(spec, inputs, outputs)`` of one (sub)diagram: its exposed ports as a block sees them."""
    options = ctx.options
    kinds = _kinds(options, depth)
    n = draw(st.integers(options.min_blocks, options.max_blocks) if top else
             st.integers(1, max(1, options.max_blocks // 2)))
    parts: list[_Part] = []
    sub_inputs = []  # a subsystem's exposed inputs: [(name, size)]
    if not top:
        sub_inputs = [(f"in{i}", draw(st.sampled_from([1, 1, 2]))) for i in range(draw(st.integers(0, 2)))]
    for _ in range(n):
        kind = draw(st.sampled_from(kinds))
        bname = f"b{len(parts)}"
        if kind == "loop":
            s, k = draw(_SIZES), draw(_num(-0.9, 0.9))
            total, loop_gain = f"{bname}", f"{bname}k"
            parts.append(_Part(total, f"Sum('++', size={s})", [("u1", s), ("u2", s)], [("y", s, False)],
                               {"u2": ("wire", f"{loop_gain}.y")}))
            parts.append(_Part(loop_gain, f"Gain({k}, size={s})", [("u", s)], [("y", s, False)],
                               {"u": ("wire", f"{total}.y")}))
            continue
        if kind == "subsystem":
            spec, ins, outs = draw(_subdiagram(ctx, bname, depth + 1, False))
            parts.append(_Part(bname, spec, ins, outs))
            continue
        made = KINDS[kind][0](draw, ctx)
        line, pins = made if isinstance(made, tuple) else (made, {})
        ins, outs = _ports_of(line)
        parts.append(_Part(bname, line, ins, outs, {p: ("line", v) for p, v in pins.items()}))

    wires, exposed, extra = [], {}, []
    for i, part in enumerate(parts):
        for pname, size in part.inputs:
            pin = part.pins.get(pname)
            if pin is not None and pin[0] == "wire":
                wires.append((pin[1], f"{part.name}.{pname}"))
                continue
            if pin is not None:  # a Constant of its own (a divisor)
                cname = f"c{len(extra)}"
                extra.append((cname, pin[1]))
                wires.append((f"{cname}.y", f"{part.name}.{pname}"))
                continue
            forward = [f"{q.name}.{o}" for q in reversed(parts[:i]) for o, s, _ in q.outputs if s == size]
            forward += [f"@{e}" for e, s in sub_inputs if s == size]
            free = [f"{q.name}.{o}" for q in parts[i:] for o, s, f in q.outputs if f and s == size]
            if top and options.expose_inputs and draw(st.integers(0, 3)) == 0:
                src = "@expose"
            elif forward or free:
                src = draw(st.sampled_from(forward + free))
            else:  # no output of this size: a Constant of its own
                cname = f"c{len(extra)}"
                extra.append((cname, f"Constant({_vec(draw, size, -1, 1)})"))
                src = f"{cname}.y"
            if src == "@expose":
                exposed[f"in{len(exposed)}"] = [f"{part.name}.{pname}"]
            elif src.startswith("@"):
                exposed.setdefault(src[1:], []).append(f"{part.name}.{pname}")
            else:
                wires.append((src, f"{part.name}.{pname}"))
    block_list = tuple((p.name, p.what) for p in parts) + tuple(extra)
    block_list = tuple(draw(st.permutations(block_list)))  # the order blocks are added in: the master's must not matter
    frees = {(p.name, o): f for p in parts for o, _, f in p.outputs}
    frees.update({(c, "y"): True for c, _ in extra})
    if top:
        outputs = ()
        if options.expose_outputs:
            outputs = tuple((f"{p.name}_{o}", f"{p.name}.{o}") for p in parts for o, _, _ in p.outputs)
        spec = DiagramSpec(name, block_list, tuple(wires), tuple((k, tuple(v)) for k, v in exposed.items()), outputs)
        return spec, [], []
    chosen = [(p.name, o, s) for p in parts for o, s, _ in p.outputs]
    keep = draw(st.lists(st.sampled_from(chosen), min_size=1, max_size=3, unique=True))
    outputs = tuple((f"out{j}", f"{b}.{o}") for j, (b, o, _) in enumerate(keep))
    inputs = tuple((k, tuple(exposed[k])) for k, _ in sub_inputs if k in exposed)
    spec = DiagramSpec(name, block_list, tuple(wires), inputs, outputs)
    free = _free_outputs_of_spec(spec, frees)
    sizes = dict(sub_inputs)
    return (spec, [(k, sizes[k]) for k, _ in inputs],
            [(f"out{j}", s, free[f"out{j}"]) for j, (_, _, s) in enumerate(keep)])


@st.composite
def diagrams(draw, options: Options = Options()) -> DiagramSpec:
    """A random legal diagram (module docstring) of what ``options`` allow."""
    ctx = _Context(draw, options)
    spec, _, _ = draw(_subdiagram(ctx, "drawn", 0, True))
    return spec


def with_inputs(spec: DiagramSpec) -> bool:
    """Has the diagram a block with inputs (more than sources alone)?"""
    return any(eval(line, dict(NAMESPACE)).inputs for _, line in spec.leaves())  # noqa: S307


def with_options(**changes) -> Options:
    """:class:`Options` with ``changes``."""
    return dataclasses.replace(Options(), **changes)
