"""The Horner polynomial of the fitted curves gives numpy's result, bit for bit, on finite x."""

from __future__ import annotations

import numpy as np
import pytest

from egress_vehicle.polynomial import polyval


@pytest.mark.parametrize("degree", range(7))
def test_polyval_equals_numpy_bit_for_bit(degree):
    rng = np.random.default_rng(degree)
    coeffs = rng.normal(size=degree + 1) * 10.0 ** rng.uniform(-3, 6, size=degree + 1)
    x = np.concatenate([rng.normal(size=50) * 10.0 ** rng.uniform(-4, 1, size=50), [0.0, -0.0, 1.0]])
    assert polyval(x, coeffs).tobytes() == np.polynomial.polynomial.polyval(x, coeffs).tobytes()
    assert polyval(0.3, coeffs) == np.polynomial.polynomial.polyval(0.3, coeffs)


def test_polyval_refuses_no_coefficients():
    with pytest.raises(ValueError, match="0 coefficients"):
        polyval(1.0, [])
