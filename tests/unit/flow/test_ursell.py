"""Ursell's multipole solution for the half-immersed circular cylinder in heave and sway (validation reference)."""

import math

import numpy as np
import pytest

from egress_flow.validation.radiation import faltinsen
from egress_flow.validation.ursell import coefficients

FREQUENCIES = np.linspace(0.2, 3.0, 15)


@pytest.mark.parametrize("mode", ["heave", "sway"])
def test_damping_from_the_force_is_the_radiated_energy(mode):
    """The damping from the pressure on the body and from the far field's two wave trains are one figure
    (measured within 4e-4): a wrong sign of the outgoing combination or a wrong force integral breaks it."""
    for k in FREQUENCIES:
        c = coefficients(float(k), mode)
        assert c["damping"] > 0.0
        assert c["damping"] == pytest.approx(c["damping_from_waves"], rel=1e-3)


@pytest.mark.parametrize("mode", ["heave", "sway"])
def test_the_series_has_converged(mode):
    """Twice the multipoles change the coefficients by less than 1e-4 (measured 7e-5) for K R <= 3."""
    for k in FREQUENCIES:
        a, b = coefficients(float(k), mode), coefficients(float(k), mode, multipoles=24)
        assert abs(a["added_mass"] - b["added_mass"]) < 2e-4 and abs(a["damping"] - b["damping"]) < 2e-4


def test_high_and_low_frequency_limits():
    """K R -> infinity: the half cylinder and its image in phi = 0 make a whole circle, A33 -> rho pi R^2 / 2
    (1 here) and A22 -> 2 rho R^2 / pi (4 / pi^2), both approached as 1 / (K R); K R -> 0: a rigid lid in
    sway (A22 -> 1, B22 -> 0) and, in heave, the source of the body's volume flux, B33 -> 8 / pi (approached
    logarithmically: 0.13 % short at K R = 1e-4)."""
    assert coefficients(100.0)["added_mass"] == pytest.approx(1.0, abs=0.006)
    assert coefficients(100.0)["damping"] < 1e-4
    assert coefficients(300.0, "sway")["added_mass"] == pytest.approx(4.0 / math.pi**2, rel=0.01)
    low = coefficients(1e-3, "sway")
    assert low["added_mass"] == pytest.approx(1.0, abs=0.002) and low["damping"] < 1e-4
    assert coefficients(1e-4)["damping"] == pytest.approx(8.0 / math.pi, rel=0.003)
    assert coefficients(1e-3)["added_mass"] > 5.0  # heave added mass grows without bound (as -log K R)


def test_against_faltinsens_graph():
    """The fit of Faltinsen's (1990) graph (heave_decay's data file): added mass within 7 % over K R 0.3-2
    (measured 1.6-6.1 %), damping within 10 % up to K R = 1 (measured 2.4-8.3 %; the fit falls off faster
    beyond: 12 % below at 1.5, 17 % at 2, where B33 is a tenth of its long-wave value and hard to read)."""
    ks = np.array([0.3, 0.6, 1.0, 1.5, 2.0])
    fa, fb = faltinsen(ks)
    a = np.array([coefficients(float(k))["added_mass"] for k in ks])
    b = np.array([coefficients(float(k))["damping"] for k in ks])
    assert np.all(np.abs(fa - a) / a < 0.07)
    assert np.all(np.abs(fb - b)[:3] / b[:3] < 0.10)


def test_shape_of_the_curves():
    """Heave: the added mass has its minimum near K R = 0.8 and the damping falls monotonically; sway: the
    added mass peaks near K R = 0.3 above the rigid-lid 1, the damping peaks near 0.6."""
    ks = np.linspace(0.1, 2.5, 49)
    heave = [coefficients(float(k)) for k in ks]
    sway = [coefficients(float(k), "sway") for k in ks]
    a33 = np.array([c["added_mass"] for c in heave])
    assert 0.6 < ks[np.argmin(a33)] < 1.0 and np.all(np.diff([c["damping"] for c in heave]) < 0)
    a22, b22 = np.array([c["added_mass"] for c in sway]), np.array([c["damping"] for c in sway])
    assert 0.2 < ks[np.argmax(a22)] < 0.45 and a22.max() > 1.2 and 0.45 < ks[np.argmax(b22)] < 0.8


def test_bad_input():
    with pytest.raises(ValueError, match="mode 'roll' is not allowed"):
        coefficients(1.0, "roll")
    with pytest.raises(ValueError, match="K R = -1.0 is not allowed"):
        coefficients(-1.0)
