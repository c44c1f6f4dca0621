"""Power-series polynomials of the fitted tyre, suspension and powertrain curves, evaluated cheaply.

The fits are short (2 to 7 coefficients) and are evaluated on a handful of wheels each step, where
``numpy.polynomial.polynomial.polyval`` spends most of its time converting and checking its
arguments; this is the same Horner scheme (Knuth, *The Art of Computer Programming* vol. 2, 4.6.4)
without that cost, with the same arithmetic and so the same result for finite x. :func:`horner` is the
compiled scheme (``egress_msgs_py.compiled.jit``) that the vehicle's kernels call; :func:`polyval` is its
entry from Python.
"""

from __future__ import annotations

import numpy as np

from egress_msgs_py.compiled import jit

Array = np.ndarray


@jit
def horner(x: Array | float, c: Array) -> Array | float:
    """Σ_i c_i x^i by Horner's rule (c_0 first, a float array of at least one coefficient), elementwise over ``x``.

    The first step is c_n x + c_{n-1}; numpy starts one step earlier from c_n + 0 x, the same
    number for finite x, at the cost of two more array operations.
    """
    if c.size == 1:
        return c[0] + x * 0.0
    value = c[-1] * x + c[-2]
    for k in range(c.size - 3, -1, -1):
        value = value * x + c[k]
    return value


def polyval(x: Array | float, coeffs: Array) -> Array:
    """Σ_i c_i x^i (:func:`horner`) for any array-like ``x`` and coefficients.

    Raises:
        ValueError: no coefficients.
    """
    c = np.asarray(coeffs, dtype=float).ravel()
    if not c.size:
        raise ValueError("polynomial with 0 coefficients is not allowed: expected at least 1")
    return horner(np.asarray(x, dtype=float), c)
