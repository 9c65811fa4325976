"""Checks FuzzyGainScheduler (thesis 2.4.4, Table 2.1) against simpful, the closed form, and properties."""

import numpy as np
import pytest
import simpful as sf
from hypothesis import given, settings, strategies as st

from blocks.operators.fuzzy import (
    DEFAULT_OUTPUT_PEAKS, INPUT_LABELS, OUTPUT_LABELS, TABLE_2_1, FuzzyGainScheduler,
)

PARAM_SETS = [
    dict(),
    dict(s_max=2.5, output_peaks=(0.0, 1.0, 4.0, 10.0)),
    dict(s_max=0.05, output_peaks={"Z": 0.2, "S": 0.5, "M": 0.6, "B": 3.0}),
    dict(input_peaks=(-3.0, -1.2, -0.4, 0.0, 0.3, 1.5, 2.0), output_peaks=(0.5, 1.0, 2.0, 3.0)),
    dict(s_max=1.0, output_peaks=(2.0, 0.0, 5.0, 1.0)),  # non-monotone output peaks
    dict(input_peaks=(-1, 0, 1, 2, 3, 4, 5), rules=("Z", "S", "M", "B", "B", "M", "S")),
]


def simpful_reference(sched):
    """Sugeno system, crisp consequents = centre average, built independently with simpful."""
    p = [float(v) for v in sched.input_peaks]
    sets = [sf.FuzzySet(function=sf.Trapezoidal_MF(p[0], p[0], p[0], p[1]), term="NB")]
    for i in range(1, 6):
        sets.append(sf.FuzzySet(function=sf.Triangular_MF(p[i - 1], p[i], p[i + 1]),
                                term=INPUT_LABELS[i]))
    sets.append(sf.FuzzySet(function=sf.Trapezoidal_MF(p[5], p[6], p[6], p[6]), term="PB"))
    fs = sf.FuzzySystem(show_banner=False, verbose=False)
    fs.add_linguistic_variable("Sj", sf.LinguisticVariable(sets))
    for label, c in zip(OUTPUT_LABELS, sched.output_peaks):
        fs.set_crisp_output_value(label, float(c))
    fs.add_rules([f"IF (Sj IS {a}) THEN (Kf IS {b})" for a, b in sched.rules.items()])

    def k(s):
        fs.set_variable("Sj", float(s), verbose=False)
        return fs.Sugeno_inference(["Kf"])["Kf"]

    return k


def grid(sched, n=1001):
    """Dense grid over 1.5x the peak span, plus the peaks themselves and far-out points."""
    p = sched.input_peaks
    mid, half = (p[0] + p[-1]) / 2, (p[-1] - p[0]) / 2
    return np.concatenate([np.linspace(mid - 1.5 * half, mid + 1.5 * half, n), p,
                           [p[0] - 1e6, p[-1] + 1e6]])


@pytest.mark.parametrize("params", PARAM_SETS)
def test_matches_simpful_sugeno(params):
    sched = FuzzyGainScheduler(**params)
    ref = simpful_reference(sched)
    s = grid(sched)
    expected = np.array([ref(x) for x in s])
    np.testing.assert_allclose(sched.gain(s), expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("params", [p for p in PARAM_SETS if "input_peaks" not in p])
def test_closed_form_interpolation_in_abs_s(params):
    """Evenly spaced sets + symmetric table: K = interp(|S|, [0, h, 2h, 3h], [c_Z, c_S, c_M, c_B])."""
    sched = FuzzyGainScheduler(**params)
    s_max = params.get("s_max", 1.0)
    c = sched.output_peaks
    s = grid(sched)
    expected = np.interp(np.abs(s), [0, s_max / 3, 2 * s_max / 3, s_max], c)
    np.testing.assert_allclose(sched.gain(s), expected, rtol=0, atol=1e-12 * max(1.0, c.max()))


@pytest.mark.parametrize("s_max, c_z, c_b", [(1.0, 0.0, 1.0), (0.3, 0.0, 10.0), (4.0, 0.5, 2.0)])
def test_closed_form_saturation(s_max, c_z, c_b):
    """Evenly spaced output peaks too: K = c_Z + (c_B - c_Z) sat(|S| / s_max)."""
    c = c_z + (c_b - c_z) * np.arange(4) / 3
    sched = FuzzyGainScheduler(s_max=s_max, output_peaks=c)
    s = np.linspace(-3 * s_max, 3 * s_max, 2001)
    expected = c_z + (c_b - c_z) * np.minimum(np.abs(s) / s_max, 1.0)
    np.testing.assert_allclose(sched.gain(s), expected, rtol=0, atol=1e-12 * c_b)


def test_defaults():
    sched = FuzzyGainScheduler()
    np.testing.assert_array_equal(sched.input_peaks, np.arange(-3, 4) / 3)
    np.testing.assert_array_equal(sched.input_peaks, -sched.input_peaks[::-1])
    np.testing.assert_array_equal(sched.output_peaks, DEFAULT_OUTPUT_PEAKS)
    assert sched.rules == TABLE_2_1
    assert [sched.rules[k] for k in INPUT_LABELS] == list("BMSZSMB")
    np.testing.assert_array_equal(sched.peak_gains, [1, 2 / 3, 1 / 3, 0, 1 / 3, 2 / 3, 1])
    assert sched.gain(0.0) == 0.0 and sched.gain(5.0) == 1.0 and sched.gain(-np.inf) == 1.0
    assert sched(0.25) == sched.gain(0.25)
    assert "FuzzyGainScheduler(" in repr(sched)


@pytest.mark.parametrize("params", PARAM_SETS)
def test_centre_average_from_memberships(params):
    sched = FuzzyGainScheduler(**params)
    s = grid(sched)
    mu = sched.memberships(s)
    assert mu.shape == (7,) + s.shape
    assert np.all(mu >= 0) and np.all(mu <= 1)
    np.testing.assert_allclose(mu.sum(axis=0), 1.0, rtol=0, atol=1e-14)
    assert np.all((mu > 0).sum(axis=0) <= 2)
    k = (mu * sched.peak_gains[:, None]).sum(axis=0) / mu.sum(axis=0)
    np.testing.assert_allclose(sched.gain(s), k, rtol=0, atol=1e-12)


def test_shapes_and_channels_independent():
    sched = FuzzyGainScheduler(s_max=2.0, output_peaks=(0, 1, 2, 5))
    rng = np.random.default_rng(0)
    s = rng.normal(scale=2.0, size=(3, 4, 5))
    k = sched.gain(s)
    assert k.shape == s.shape and k.dtype == np.float64
    np.testing.assert_array_equal(k.ravel(), [sched.gain(x) for x in s.ravel()])
    assert np.ndim(sched.gain(0.3)) == 0
    np.testing.assert_array_equal(sched.gain([0.3, -1.0]), sched.gain(np.array([0.3, -1.0])))
    np.testing.assert_array_equal(sched.gain(np.array([1, -7])), sched.gain([1.0, -7.0]))
    assert np.isnan(sched.gain(np.nan))
    s2 = np.array([0.5, -0.1])
    s2_copy = s2.copy()
    sched.gain(s2)
    np.testing.assert_array_equal(s2, s2_copy)  # input not modified


@pytest.mark.parametrize("s_max, c, s", [
    (1.087, (0.0, 2.95, 7.69, 7.85), -1.087e-300),  # raw np.interp gives -4.4e-16
    (109.468, (0.0, 5.09, 5.11, 7.53), -1.09468e-298),  # raw np.interp gives -8.9e-16
    (125.0, (0.0625, 1.0, 1.0, 1.0), -2.110176804239399e-278 * 125.0),  # found by hypothesis
])
def test_rounding_is_clamped_to_peak_gains(s_max, c, s):
    sched = FuzzyGainScheduler(s_max=s_max, output_peaks=c)
    assert sched.gain(s) == c[0]
    assert sched.gain(np.array([s, -s]))[0] == c[0]


def test_parameters_are_read_only():
    sched = FuzzyGainScheduler()
    for arr in (sched.input_peaks, sched.output_peaks, sched.peak_gains):
        with pytest.raises(ValueError):
            arr[0] = 1.0


# --- hypothesis properties -------------------------------------------------

s_maxes = st.floats(1e-3, 1e3)
gains = st.floats(0.0, 1e3)
four_gains = st.lists(gains, min_size=4, max_size=4)
unit = st.one_of(st.floats(-10.0, 10.0), st.sampled_from([0.0, -np.inf, np.inf, 1.0, -1.0]))


@settings(max_examples=200, deadline=None)
@given(s_max=s_maxes, c=four_gains, u=unit)
def test_symmetric(s_max, c, u):
    sched = FuzzyGainScheduler(s_max=s_max, output_peaks=c)
    s = u * s_max
    assert sched.gain(s) == pytest.approx(sched.gain(-s), rel=1e-12, abs=1e-12 * max(c))


@settings(max_examples=200, deadline=None)
@given(s_max=s_maxes, c=four_gains, u=st.lists(unit, min_size=1, max_size=8))
def test_within_peak_gain_bounds(s_max, c, u):
    sched = FuzzyGainScheduler(s_max=s_max, output_peaks=c)
    k = sched.gain(np.array(u) * s_max)
    assert np.all(k >= min(c)) and np.all(k <= max(c))


@settings(max_examples=200, deadline=None)
@given(s_max=s_maxes, c=four_gains, u=unit, v=unit)
def test_monotone_in_abs_s(s_max, c, u, v):
    c = sorted(c)
    sched = FuzzyGainScheduler(s_max=s_max, output_peaks=c)
    a, b = sorted([abs(u), abs(v)])
    ka, kb = sched.gain(a * s_max), sched.gain(-b * s_max)
    assert ka <= kb + 1e-12 * max(c)


# --- parameter validation --------------------------------------------------

@pytest.mark.parametrize("params, message", [
    (dict(input_peaks=(0, 1, 2, 3, 4, 5)), r"input_peaks must have 7 entries .* got 6"),
    (dict(input_peaks=np.zeros((7, 1))), r"input_peaks must have 7 entries .*shape \(7, 1\)"),
    (dict(input_peaks=(-3, -2, -1, 0, 0, 2, 3)), r"input_peaks must be strictly increasing, got \[-3\.0, -2\.0, -1\.0, 0\.0, 0\.0, 2\.0, 3\.0\]"),
    (dict(input_peaks=(3, 2, 1, 0, -1, -2, -3)), r"input_peaks must be strictly increasing, got \[3\.0"),
    (dict(input_peaks=(-3, -2, -1, 0, 1, 2, np.nan)), r"input_peaks must be finite, got \[.*nan\]"),
    (dict(input_peaks=("a",) * 7), r"input_peaks must be 7 numbers, got \('a'"),
    (dict(s_max=-1.0), r"s_max must be a positive finite number, got -1\.0"),
    (dict(s_max=0), r"s_max must be a positive finite number, got 0"),
    (dict(s_max=np.inf), r"s_max must be a positive finite number, got inf"),
    (dict(s_max=True), r"s_max must be a positive finite number, got True"),
    (dict(s_max="1"), r"s_max must be a positive finite number, got '1'"),
    (dict(s_max=1.0, input_peaks=range(7)), r"give either s_max or input_peaks, not both \(got s_max=1\.0"),
    (dict(output_peaks=(0, 1, 2)), r"output_peaks must have 4 entries \(Z, S, M, B\), got 3"),
    (dict(output_peaks=(0, 1, 2, 3, 4)), r"output_peaks must have 4 entries \(Z, S, M, B\), got 5"),
    (dict(output_peaks=(0, -0.5, 2, 3)), r"output_peaks must be >= 0 \(gains\), got S=-0\.5 in \[0\.0, -0\.5, 2\.0, 3\.0\]"),
    (dict(output_peaks=(0, 1, 2, np.inf)), r"output_peaks must be finite, got \[0\.0, 1\.0, 2\.0, inf\]"),
    (dict(output_peaks={"Z": 0, "S": 1, "M": 2}), r"output_peaks keys must be Z, S, M, B, got \['Z', 'S', 'M'\]"),
    (dict(rules=("B", "M", "S", "Z", "S", "M")), r"rules must have 7 entries .* got 6"),
    (dict(rules=("B", "M", "S", "ZO", "S", "M", "B")), r"rules\['ZO'\] must be one of Z, S, M, B, got 'ZO'"),
    (dict(rules={**TABLE_2_1, "PB": "X"}), r"rules\['PB'\] must be one of Z, S, M, B, got 'X'"),
    (dict(rules={k: v for k, v in TABLE_2_1.items() if k != "NB"}), r"rules keys must be NB, NM, NS, ZO, PS, PM, PB, got \['NM'"),
    (dict(rules="BMSZSMB"), r"rules must be a mapping or a sequence of 7 labels, got 'BMSZSMB'"),
])
def test_invalid_parameters(params, message):
    with pytest.raises(ValueError, match=message):
        FuzzyGainScheduler(**params)
