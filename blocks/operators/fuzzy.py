"""Fuzzy gain scheduler for the FFOISM switching gain (thesis 2.4.4, Table 2.1, Fig. 2.3).

The switching law (2.27)/(2.31) uses ``K sgn(S_j)``; FFOISM replaces the
constant ``K`` with ``K_f = gain(S_j)``, one single-input fuzzy system per
channel of ``S_j`` (2.21)-(2.22).

Input ``S``: seven triangular sets NB NM NS ZO PS PM PB with peaks
``p_0 < ... < p_6``. Set ``i`` rises linearly from 0 at ``p_{i-1}`` to 1 at ``p_i`` and
falls to 0 at ``p_{i+1}``. NB and PB are shoulders (membership 1 for
``S <= p_0`` and ``S >= p_6``), so inputs beyond the outer peaks saturate.

Output ``K``: four sets Z S M B. Centre-average defuzzification only uses
their centres ``c_Z, c_S, c_M, c_B`` (the output peaks), not their shapes.

Rule ``i`` (Table 2.1): IF S is A_i THEN K is B_r(i). Its firing strength is
``mu_i(S)``, and

    K(S) = sum_i mu_i(S) c_r(i) / sum_i mu_i(S).

Each neighbouring pair of sets crosses over linearly, so ``sum_i mu_i = 1``
and at most two neighbouring sets fire. For ``p_i <= S <= p_(i+1)`` this gives

    K(S) = c_r(i) + (S - p_i) / (p_(i+1) - p_i) * (c_r(i+1) - c_r(i)),

which is piecewise-linear interpolation of the peak gains ``c_r(i)``. It is
evaluated as such: a single ``np.interp`` call.

Table 2.1 in the text reads NB->B NM->M NS->S ZO->Z PS->S PM->M PB->B, which
is symmetric. With evenly spaced input peaks (``p_i = (i - 3) s_max / 3``) and
evenly spaced output peaks (``c_k = c_Z + k (c_B - c_Z) / 3``) this is a
saturation:

    K(S) = c_Z + (c_B - c_Z) * min(|S| / s_max, 1).

The thesis does not give the membership ranges or the output gains. The
defaults are ``s_max = 1`` and ``c = (0, 1/3, 2/3, 1)``, so by default
``K(S) = min(|S|, 1)``, a normalised gain. Scale ``output_peaks`` to physical
gains: (2.39) requires ``K > delta + eta`` wherever the switching law has to
dominate.
"""

from collections.abc import Mapping

import numpy as np

INPUT_LABELS = ("NB", "NM", "NS", "ZO", "PS", "PM", "PB")
OUTPUT_LABELS = ("Z", "S", "M", "B")

#: Table 2.1 as printed: consequent label of each input set.
TABLE_2_1 = {"NB": "B", "NM": "M", "NS": "S", "ZO": "Z", "PS": "S", "PM": "M", "PB": "B"}

DEFAULT_S_MAX = 1.0
DEFAULT_OUTPUT_PEAKS = (0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0)


def _vector(name, value, labels):
    """``value`` as a read-only float vector with one finite entry per label, or ValueError."""
    if isinstance(value, Mapping):
        if set(value) != set(labels):
            raise ValueError(f"{name} keys must be {', '.join(labels)}, got {list(value)!r}")
        value = [value[k] for k in labels]
    try:
        vec = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be {len(labels)} numbers, got {value!r}") from None
    if vec.ndim != 1 or vec.size != len(labels):
        raise ValueError(
            f"{name} must have {len(labels)} entries ({', '.join(labels)}), "
            f"got {vec.size} with shape {vec.shape}: {value!r}"
        )
    if not np.all(np.isfinite(vec)):
        raise ValueError(f"{name} must be finite, got {vec.tolist()!r}")
    vec.flags.writeable = False
    return vec


def _rule_table(rules):
    """Table 2.1-style rules (mapping input label -> output label, or 7 output labels) as a tuple."""
    if isinstance(rules, Mapping):
        if set(rules) != set(INPUT_LABELS):
            raise ValueError(
                f"rules keys must be {', '.join(INPUT_LABELS)}, got {list(rules)!r}"
            )
        table = tuple(rules[k] for k in INPUT_LABELS)
    else:
        if isinstance(rules, str):
            raise ValueError(f"rules must be a mapping or a sequence of 7 labels, got {rules!r}")
        table = tuple(rules)
        if len(table) != len(INPUT_LABELS):
            raise ValueError(
                f"rules must have {len(INPUT_LABELS)} entries ({', '.join(INPUT_LABELS)}), "
                f"got {len(table)}: {rules!r}"
            )
    for label, out in zip(INPUT_LABELS, table):
        if out not in OUTPUT_LABELS:
            raise ValueError(
                f"rules[{label!r}] must be one of {', '.join(OUTPUT_LABELS)}, got {out!r}"
            )
    return table


class FuzzyGainScheduler:
    """Gain ``K_f(S)`` of the FFOISM switching law (thesis 2.4.4, Table 2.1).

    Parameters (keyword-only):
    s_max: distance from ZO to the outer peaks NB/PB when ``input_peaks`` is
        not given. The peaks are ``(i - 3) * s_max / 3`` for ``i = 0..6``
        (exactly symmetric). Default 1.0. Do not pass both ``s_max`` and ``input_peaks``.
    input_peaks: 7 strictly increasing peaks of NB..PB.
    output_peaks: 4 non-negative centres of Z, S, M, B, as a sequence or a
        mapping by label. Default ``(0, 1/3, 2/3, 1)``. Their order is not
        enforced. K is monotone in |S| only when they increase.
    rules: Table 2.1 as a mapping input label -> output label, or as 7
        output labels for NB..PB. Default ``TABLE_2_1``.

    All channels share the parameters. ``gain`` works elementwise on any
    shape.
    """

    def __init__(self, *, s_max=None, input_peaks=None,
                 output_peaks=DEFAULT_OUTPUT_PEAKS, rules=TABLE_2_1):
        if input_peaks is not None and s_max is not None:
            raise ValueError(
                f"give either s_max or input_peaks, not both "
                f"(got s_max={s_max!r}, input_peaks={input_peaks!r})"
            )
        if input_peaks is None:
            s_max = DEFAULT_S_MAX if s_max is None else s_max
            if isinstance(s_max, bool) or not (
                    isinstance(s_max, (int, float, np.integer, np.floating))
                    and np.isfinite(s_max) and s_max > 0):
                raise ValueError(f"s_max must be a positive finite number, got {s_max!r}")
            input_peaks = np.arange(-3, 4) * (float(s_max) / 3.0)
        peaks = _vector("input_peaks", input_peaks, INPUT_LABELS)
        if not np.all(np.diff(peaks) > 0):
            raise ValueError(f"input_peaks must be strictly increasing, got {peaks.tolist()!r}")
        gains = _vector("output_peaks", output_peaks, OUTPUT_LABELS)
        for label, c in zip(OUTPUT_LABELS, gains):
            if c < 0:
                raise ValueError(
                    f"output_peaks must be >= 0 (gains), got {label}={float(c)!r} in {gains.tolist()!r}"
                )
        self._table = _rule_table(rules)
        self._input_peaks = peaks
        self._output_peaks = gains
        # Consequent centre c_r(i) of each input set, i.e. K at the input peaks.
        peak_gains = np.array([gains[OUTPUT_LABELS.index(o)] for o in self._table])
        peak_gains.flags.writeable = False
        self._peak_gains = peak_gains
        self._k_min, self._k_max = peak_gains.min(), peak_gains.max()

    @property
    def input_peaks(self):
        """Peaks p_0..p_6 of NB..PB (read-only array)."""
        return self._input_peaks

    @property
    def output_peaks(self):
        """Centres c_Z, c_S, c_M, c_B (read-only array)."""
        return self._output_peaks

    @property
    def rules(self):
        """Table 2.1 as a dict input label -> output label."""
        return dict(zip(INPUT_LABELS, self._table))

    @property
    def peak_gains(self):
        """K at each input peak, c_r(i) for NB..PB (read-only array)."""
        return self._peak_gains

    def gain(self, s):
        """Centre-average K(S), elementwise. Returns a float64 array shaped like ``s``, or a scalar.

        Outside [p_0, p_6] the shoulders hold K at the outer peak gains, and NaN
        gives NaN. Just inside the end of a segment, ``np.interp`` can round
        to 1 ulp outside [min c, max c]. For example, with s_max = 1.087 and
        c = (0, 2.95, 7.69, 7.85) it returns -4.4e-16 just left of ZO. The
        result is therefore clamped in place. The cost is one ``np.interp``
        call, with one output allocation.
        """
        k = np.interp(s, self._input_peaks, self._peak_gains)
        if type(k) is np.ndarray:
            np.maximum(k, self._k_min, out=k)
            return np.minimum(k, self._k_max, out=k)
        return min(max(k, self._k_min), self._k_max)

    __call__ = gain

    def memberships(self, s):
        """Firing strengths mu_i(S) of NB..PB, with shape ``(7,) + shape(s)`` (Fig. 2.3a).

        These are the triangles and shoulders described in the module
        docstring. For finite S they are non-negative and sum to 1.
        """
        s = np.asarray(s, dtype=float)
        unit = np.eye(len(INPUT_LABELS))
        return np.stack([np.interp(s, self._input_peaks, e) for e in unit])

    def __repr__(self):
        return (f"FuzzyGainScheduler(input_peaks={self._input_peaks.tolist()}, "
                f"output_peaks={self._output_peaks.tolist()}, rules={self.rules})")
