"""The one comparison of two simulation results the tests share (not part of the library)."""

import numpy as np


def same(r1, r2, rel=0.0):
    """``r1`` and ``r2`` have the same times and signals: to the bit (``rel`` 0), else within ``rel``
    (relative and absolute)."""
    assert np.array_equal(r1.time, r2.time) and r1.names == r2.names
    for name in r1.names:
        if rel == 0.0:
            assert np.array_equal(r1[name], r2[name]), name
        else:
            assert np.allclose(r1[name], r2[name], rtol=rel, atol=rel), name
