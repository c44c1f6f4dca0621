"""Power-series polynomials of the fitted tyre, suspension and powertrain curves, evaluated cheaply.

The fits are short (2 to 7 coefficients) and are evaluated on a handful of wheels each step, where
``numpy.polynomial.polynomial.polyval`` spends most of its time converting and checking its
arguments; this is the same Horner scheme (Knuth, *The Art of Computer Programming* vol. 2, 4.6.4)
without that cost, with the same arithmetic and so the same result for finite x.
"""

from __future__ import annotations

import numpy as np

Array = np.ndarray


def polyval(x: Array | float, coeffs: Array) -> Array:
    """Σ_i c_i x^i by Horner's rule (c_0 first), elementwise over ``x``.

    The first step is c_n x + c_{n-1}; numpy starts one step earlier from c_n + 0 x, the same
    number for finite x, at the cost of two more array operations.

    Raises:
        ValueError: no coefficients.
    """
    c = np.asarray(coeffs, dtype=float).ravel().tolist()
    if not c:
        raise ValueError("polynomial with 0 coefficients is not allowed: expected at least 1")
    x = np.asarray(x, dtype=float)
    if len(c) == 1:
        return c[0] + x * 0.0
    value = c[-1] * x + c[-2]
    for c_i in reversed(c[:-2]):
        value = value * x + c_i
    return value
