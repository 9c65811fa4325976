"""Seeded random sources whose values depend on the seed and the sample index only."""

from __future__ import annotations

import math

import numpy as np

from ..core import Block, BlockError, Parameter, Port, as_vector, check_parameter

__all__ = ["UniformNoise", "WhiteNoise"]


class UniformNoise(Block):
    """Bounded uniform noise in ``[low, high]`` per component, a new value every ``sample_time``.

    Output ``y`` (``size``, ``unit``), held (zero-order hold) between hits ``t = offset + k Ts``.
    The value at hit ``k`` is the ``k``-th draw of ``size`` doubles of numpy's PCG64 stream
    seeded with ``seed`` (the generator is advanced to draw ``k * size``), scaled as
    ``low + (high - low) r`` exactly as ``Generator.uniform`` does: it depends on ``(seed, k)``
    only, so the same seed gives the same bits whatever the call order, restarts or step size
    of the master, and a run that samples every hit in order sees numpy's plain stream.
    """

    def __init__(self, low=-1.0, high=1.0, size: int = 1, seed: int = 0, sample_time: float = 1e-2,
                 offset: float = 0.0, unit: str | None = None):
        if isinstance(size, bool) or not isinstance(size, (int, np.integer)) or size < 1:
            raise BlockError(f"UniformNoise: size {size!r} must be an integer >= 1")
        self.size = int(size)
        for name, v in (("low", low), ("high", high)):
            check_parameter(self, name, v, shape=None)
        self.low = as_vector(low, self.size, "UniformNoise: low")
        self.high = as_vector(high, self.size, "UniformNoise: high")
        if np.any(self.high < self.low):
            raise BlockError(f"UniformNoise: high {self.high.tolist()} must be >= low {self.low.tolist()}")
        check_parameter(self, "seed", seed, integer=True, low=0)
        self.seed = int(seed)
        self.sample_time = check_parameter(self, "sample_time", sample_time, unit="s", low=0.0, low_open=True)
        self.offset = check_parameter(self, "offset", offset, unit="s")
        self._range = self.high - self.low
        self._bits = np.random.PCG64(self.seed)
        self._state0 = self._bits.state
        self._gen = np.random.Generator(self._bits)
        self._next = 0
        self.set_ports(outputs=[Port("y", self.size, unit, "bounded uniform noise", depends_on=())])

    def value(self, k: int) -> np.ndarray:
        """The output at hit ``k`` (the hit after the last one drawn is read on, not sought)."""
        k = int(k)
        if k != self._next:
            self._bits.state = self._state0
            self._bits.advance(k * self.size)
        self._next = k + 1
        return self.low + self._range * self._gen.random(self.size)

    def compute_outputs(self, t, x, u):
        return (self.value(max(0, round((t - self.offset) / self.sample_time))),)

    def as_symbolic(self):
        """Its equations (:func:`blocks.symbolic.noise.uniform_noise`: the same draws by index), so the
        master fuses it into C and it leaves as an FMU; this block stays the fast path in Python."""
        from ..symbolic.noise import uniform_noise

        return uniform_noise(self.size, self.sample_time, self.offset, self.outputs[0].unit,
                             self.low.tolist(), self.high.tolist(), self.seed)


class WhiteNoise(Block):
    """Band-limited white noise (Simulink's Band-Limited White Noise): Gaussian values of variance
    ``power / sample_time``, a new one every ``sample_time`` (the correlation time), held between hits.

    Output ``y`` (``size``, ``unit``); no inputs, no states. ``power`` is the height of the noise's
    power spectral density (unit² / Hz; Simulink's "noise power"): over frequencies well below
    1/``sample_time``, a continuous system driven by this output sees white noise of that density.
    The value at hit ``k = round((t - offset) / Ts)`` depends on ``(seed, k)`` only: numpy's PCG64
    stream seeded with ``seed`` and advanced to draw ``2 k size`` gives ``2 size`` doubles r, s, and
    each component is ``sqrt(-2 ln(1 - r)) cos(2 pi s)`` (Box-Muller) times ``sqrt(power / Ts)``, so
    the same seed gives the same bits whatever the call order, restarts or master step.
    """

    power = Parameter(0.1, None, low=0.0, doc="noise power: the power spectral density's height (unit^2/Hz)")

    def __init__(self, power=0.1, sample_time: float = 0.1, seed: int = 0, size: int = 1, offset: float = 0.0,
                 unit: str | None = None):
        self.power = power
        self.size = check_parameter(self, "size", size, integer=True, low=1)
        self.seed = check_parameter(self, "seed", seed, integer=True, low=0)
        self.sample_time = check_parameter(self, "sample_time", sample_time, unit="s", low=0.0, low_open=True)
        self.offset = check_parameter(self, "offset", offset, unit="s")
        self._bits = np.random.PCG64(self.seed)
        self._state0 = self._bits.state
        self._gen = np.random.Generator(self._bits)
        self._next = 0
        self.set_ports(outputs=[Port("y", self.size, unit, "band-limited white noise", depends_on=())])

    def value(self, k: int) -> np.ndarray:
        """The output at hit ``k``."""
        k = int(k)
        if k != self._next:
            self._bits.state = self._state0
            self._bits.advance(2 * k * self.size)
        self._next = k + 1
        r, n = self._gen.random(2 * self.size).tolist(), self.size
        s = math.sqrt(self.power / self.sample_time)
        return [s * math.sqrt(-2.0 * math.log1p(-r[i])) * math.cos(2.0 * math.pi * r[n + i]) for i in range(n)]

    def compute_outputs(self, t, x, u):
        return (self.value(max(0, round((t - self.offset) / self.sample_time))),)

    def as_symbolic(self):
        """Its equations (:func:`blocks.symbolic.noise.white_noise`: the same draws and Box-Muller
        arithmetic, log1p in C too); this block stays the fast path in Python."""
        from ..symbolic.noise import white_noise

        return white_noise(self.size, self.sample_time, self.offset, self.outputs[0].unit, self.power, self.seed)
