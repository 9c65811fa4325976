"""Fractional integrals and derivatives of order alpha in (-1, 1), as streaming operators.

The operator.  For 0 < beta < 1 the Riemann-Liouville (RL) integral is

    I^beta f(t) = 1/Gamma(beta) * int_0^t (t - s)^(beta - 1) f(s) ds,

and D^alpha, alpha in (-1, 1), means

    alpha < 0:  D^alpha f = I^(-alpha) f                         (both definitions)
    alpha = 0:  D^0 f = f
    alpha > 0:  RL      D^alpha f = d/dt I^(1 - alpha) f          thesis (2.16), n = 1
                Caputo  D^alpha f = I^(1 - alpha) f'              thesis (1.3)
                                  = RL D^alpha f - f(0) t^-alpha / Gamma(1 - alpha).

The FOISM surface (2.22), S = e + lambda D^-alpha e, is the alpha < 0 case; its derivative
(2.23) carries d/dt D^-alpha e, which is the RL D^(1 - alpha) e, hence the default "rl".
Chapter 3's surface (3.18) uses D^alpha e with alpha = 0.78.

Streaming on a fixed step h.  ``y_k = op.step(f_k)`` approximates D^alpha f(t_k), t_k = k h,
from the samples f_0..f_k; f_k is a float or an array of independent channels (shape fixed
by f_0, output of the same shape); ``op.reset()`` forgets the past.  At k = 0 every method
except the Oustaloup filter returns 0 for integrals and Caputo derivatives, f_0 for
alpha = 0, and the Grunwald-Letnikov value h^-alpha f_0 for RL derivatives (the exact value
is infinite unless f_0 = 0).

Methods (error at a fixed t > 0 for smooth f), cost per step:

    GrunwaldLetnikov  O(h)                                   full memory, O(k)   thesis (1.4)
    LubichBDF2        O(h^2), convolution quadrature         full memory, O(k)
    ProductRule       exact D^alpha of the piecewise-linear interpolant of the samples:
                      trapezoidal product rule O(h^2) for integrals, L1 O(h^(2 - alpha)) for
                      derivatives                            full memory, O(k)
    FastProductRule   ProductRule with the kernel beyond the last step replaced by a sum of
                      exponentials (SOE); agrees with it to ~1e-10     O(number of exponentials)
    OustaloupFilter   Tustin discretisation of Oustaloup's rational approximation of s^alpha
                      on [wb, wh]; accurate for times 1/wh << t << 1/wb     O(number of poles)

The SOE of the kernel is also available as a continuous-time linear system
(:class:`SOERealization`), and Oustaloup's approximation as python-control systems
(:func:`oustaloup_tf`, :func:`oustaloup_ss`, :func:`oustaloup_discrete`).
Closed forms for tests: :func:`power_reference` (t^p) and :func:`harmonic_reference` (sin).

One method a module: :mod:`.grunwald_letnikov`, :mod:`.lubich`, :mod:`.product_rule`,
:mod:`.fast_product_rule` (with :mod:`.soe`), :mod:`.oustaloup`, over :mod:`.base`; their weights in
:mod:`.weights`, the closed forms in :mod:`.references`.
"""

from __future__ import annotations

from .base import FractionalOperator
from .fast_product_rule import FastProductRule
from .grunwald_letnikov import GrunwaldLetnikov
from .lubich import LubichBDF2
from .oustaloup import OustaloupFilter, oustaloup_discrete, oustaloup_ss, oustaloup_tf, oustaloup_zpk
from .product_rule import ProductRule
from .references import harmonic_reference, power_reference
from .soe import SOERealization, SumOfExponentials, soe_kernel
from .weights import _l1_weights  # noqa: F401 - tests check the L1 weights

__all__ = [
    "FractionalOperator", "GrunwaldLetnikov", "LubichBDF2", "ProductRule", "FastProductRule",
    "OustaloupFilter", "fractional_operator", "METHODS",
    "SumOfExponentials", "soe_kernel", "SOERealization",
    "oustaloup_zpk", "oustaloup_tf", "oustaloup_ss", "oustaloup_discrete",
    "power_reference", "harmonic_reference",
]

METHODS = {cls.method: cls for cls in
           (GrunwaldLetnikov, LubichBDF2, ProductRule, FastProductRule, OustaloupFilter)}


def fractional_operator(alpha, h, method="soe", definition="rl", **options) -> FractionalOperator:
    """``METHODS[method](alpha, h, definition, **options)``; method in gl, cq2, l1, soe, oustaloup."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(map(repr, METHODS))}, got {method!r}")
    return METHODS[method](alpha, h, definition, **options)
