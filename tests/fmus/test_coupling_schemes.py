"""Gauss-Seidel and Jacobi coupling of two co-simulation FMUs in a loop, each against a hand-written loop
of its scheme: two zoo Integrators, a' = -b, b' = a (a(0) = 1), the inputs held over each step.

An Integrator integrates a held input exactly, so over a step of h, with the inputs of t (Jacobi):
``a += -h b; b += h a_old``; with b stepping after a on a's output at t + h (Gauss-Seidel, a first: the
diagram's order in a loop): ``a += -h b; b += h a_new``. The two differ by O(h^2) from the second step
on, and more as they go (Jacobi's amplitude grows as (1 + h^2)^(k/2), Gauss-Seidel's stays bounded).
"""

import numpy as np
import pytest

pytest.importorskip("fmpy")

from diagrams import simulate  # noqa: E402
from tests.fmus.integrator_loop import integrator_loop  # noqa: E402

H, T_END = 0.1, 3.0


def _loop(zoo, version, coupling):
    return simulate(integrator_loop(zoo, version, H), T_END, H, coupling=coupling)


def _by_hand(n, gauss_seidel):
    a, b, out = 1.0, 0.0, [(1.0, 0.0)]
    for _ in range(n):
        a_new = a + H * -b
        b = b + H * (a_new if gauss_seidel else a)
        a = a_new
        out.append((a, b))
    return np.array(out)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("coupling", ["gauss-seidel", "jacobi"])
def test_each_coupling_is_its_hand_written_scheme(zoo, version, coupling):
    res = _loop(zoo, version, coupling)
    ref = _by_hand(len(res.time) - 1, coupling == "gauss-seidel")
    np.testing.assert_allclose(res["a.x"][:, 0], ref[:, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(res["b.x"][:, 0], ref[:, 1], rtol=0, atol=1e-12)


def test_the_two_schemes_differ(zoo):
    """From the second step on (a(h) = a(0) = 1 since b(0) = 0) the schemes part: a by 0.16, b by 0.10 within 3 s."""
    gs, jac = _loop(zoo, "2.0", "gauss-seidel"), _loop(zoo, "2.0", "jacobi")
    assert np.max(np.abs(gs["b.x"] - jac["b.x"])) > 5e-2
