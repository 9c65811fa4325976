"""``Offset``: y = u + b, by hand, its contract (check_block) and its refusals."""

import pytest

from blocks import BlockError, Gain, Offset
from blocks.testing import check_block


def test_offset_by_hand_and_with_a_gain_a_unit_conversion():
    assert Offset(2.5).evaluate(u=[1.0])["y"].tolist() == [3.5]
    assert Offset([1.0, -1.0], size=2).evaluate(u=[1.0, 2.0])["y"].tolist() == [2.0, 1.0]
    # degF -> degC: (u - 32) * 5/9, as a gain after an offset
    f = 212.0
    assert Gain(5 / 9).evaluate(u=Offset(-32.0).evaluate(u=[f])["y"])["y"][0] == pytest.approx(100.0, abs=1e-12)


def test_offset_passes_check_block():
    check_block(Offset([0.5, 2.0], size=2))


@pytest.mark.parametrize("make, message", [
    (lambda: Offset([1.0, 2.0, 3.0], size=2), "Offset: b: expected 2 values, got 3"),
    (lambda: Offset(float("nan")), "Offset: parameter b = nan must be finite"),
    (lambda: Offset(1.0, size=0), "Offset: parameter size = 0 must be >= 1"),
])
def test_offset_refusals(make, message):
    with pytest.raises(BlockError, match=message):
        make()
