"""Frank's close-fit source method for a symmetric section in heave and sway (the box's validation reference)."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from egress_flow.validation import frank_close_fit as frank
from egress_flow.validation import radiation, ursell

FREQUENCIES = (0.3, 0.6, 1.0, 1.5)
"""K R of the comparison with Ursell's solution, below the semicircle's first irregular frequency (K R = 1.82 in
heave, measured as the condition number's peak)."""


def test_the_principal_value_in_closed_form():
    """The wave integral's principal value, PV int_0^inf e^{k Y} cos(k X) / (k - K) dk, by quadrature (Cauchy
    weight) equals Re[e^{K w} E_1(K w)] - pi e^{K Y} sin(K |X|), w = Y + i |X|, the form the module uses: the
    opposite sign of the sine term (the other side of the pole) is off by 2.9."""
    from scipy.special import exp1

    k, y = 1.3, -0.4
    for x in (0.7, -0.7, 2.5):
        head = quad(lambda s, x=x: math.exp(s * y) * math.cos(s * x), 0.0, 60.0, weight="cauchy", wvar=k, limit=400)[0]
        tail = quad(lambda s, x=x: math.exp(s * y) * math.cos(s * x) / (s - k), 60.0, np.inf, limit=400)[0]
        w = y + 1j * abs(x)
        closed = (np.exp(k * w) * exp1(k * w)).real - math.pi * math.exp(k * y) * math.sin(k * abs(x))
        assert head + tail == pytest.approx(closed, abs=1e-9)


@pytest.mark.parametrize("mode", ["heave", "sway"])
def test_the_semicircle_against_ursell(mode):
    """The semicircle of 32 panels on its half is within 2 % of Ursell's multipoles in A and 4 % in B over
    K R 0.3-1.5 (measured at most 1.1 % and 3.1 %, B33 at K R = 1.5), and 128 panels within 0.5 % and 1.2 %
    (measured 0.3 % and 0.8 %): a wrong Green's function, sign or normal misses by far more."""
    for k in FREQUENCIES:
        u = ursell.coefficients(k, mode)
        for panels, tol_a, tol_b in ((32, 0.02, 0.04), (128, 0.005, 0.012)):
            c = frank.coefficients(frank.semicircle(1.0, panels), k, mode)
            assert c["added_mass"] == pytest.approx(u["added_mass"], rel=tol_a)
            assert c["damping"] == pytest.approx(u["damping"], rel=tol_b)
            assert c["area_m2"] == pytest.approx(0.5 * math.pi, rel=1e-3)


def test_panel_convergence():
    """The semicircle's added-mass error against Ursell's halves with each doubling of the panels (first order:
    measured ratios 0.503 and 0.500 from 16 to 64 panels at K R = 1), its damping error falls too (ratios 0.73,
    0.59), and the extrapolation 2 c(64) - c(32) is within 2e-4 of Ursell's A33 (measured 1e-6) and 1e-3 of
    B33 (3e-4); the box, its panels finer towards the corners, changes from 64 to 128 panels over the case's
    K L 0.3-2 in both modes by less than 0.15 % in A (measured 0.08 %) and 0.25 % in B (measured 0.15 %,
    B33 = 0.0075 at K L = 2)."""
    u = ursell.coefficients(1.0)
    c = {n: frank.coefficients(frank.semicircle(1.0, n), 1.0) for n in (16, 32, 64)}
    e = [c[n]["added_mass"] - u["added_mass"] for n in (16, 32, 64)]
    assert 0.45 < e[1] / e[0] < 0.55 and 0.45 < e[2] / e[1] < 0.55
    e = [abs(c[n]["damping"] - u["damping"]) for n in (16, 32, 64)]
    assert e[1] / e[0] < 0.8 and e[2] / e[1] < 0.7
    assert 2.0 * c[64]["added_mass"] - c[32]["added_mass"] == pytest.approx(u["added_mass"], abs=2e-4)
    assert 2.0 * c[64]["damping"] - c[32]["damping"] == pytest.approx(u["damping"], abs=1e-3)
    for mode in ("heave", "sway"):
        for k in radiation.FREQUENCIES:
            coarse = frank.coefficients(frank.box(2.0, 1.0, 64), k, mode)
            fine = frank.coefficients(frank.box(2.0, 1.0, 128), k, mode)
            assert coarse["added_mass"] == pytest.approx(fine["added_mass"], rel=1.5e-3)
            assert coarse["damping"] == pytest.approx(fine["damping"], rel=2.5e-3)


@pytest.mark.parametrize("mode", ["heave", "sway"])
def test_damping_from_the_force_is_the_radiated_energy(mode):
    """B from the pressure on the box and from the far field's wave trains agree within 1.5 % at 64 panels over
    the case's K L 0.3-2 (measured at most 0.95 %, heave at K L = 2 where B33 is 0.0075), the semicircle's
    within 0.5 % over K R 0.3-1.5 (measured 0.31 %), and its waves are Ursell's within 1.2 % (measured 0.67 %):
    the far field's amplitude and the force come from the same sources."""
    for k in radiation.FREQUENCIES:
        c = frank.coefficients(frank.box(2.0, 1.0, 64), k, mode)
        assert c["damping"] > 0.0
        assert c["damping_from_waves"] == pytest.approx(c["damping"], rel=0.015)
    for k in FREQUENCIES:
        s = frank.coefficients(frank.semicircle(1.0, 64), k, mode)
        assert s["damping_from_waves"] == pytest.approx(s["damping"], rel=0.005)
        assert s["wave_amplitude_ratio"] == pytest.approx(ursell.coefficients(k, mode)["wave_amplitude_ratio"], rel=0.012)


def test_high_and_low_frequency_limits():
    """K -> infinity (phi = 0 on the surface): the semicircle's A33 -> rho pi R^2 / 2 (1) and A22 -> 2 rho R^2 / pi
    (4 / pi^2, Ursell's module); the box of beam 2d and its image make a square of side 2d, whose added mass
    is 1.51 rho pi d^2 (DNV-RP-C205, 2010, Table A-1, a/b = 1), half of it per S = 2 d^2: 1.186, approached
    as 1 / K.  K -> 0 (a rigid lid): in sway the box and its image make the same square (1.186, B22 -> 0),
    and in heave the source carries the body's volume flux b V, so B33 / (rho omega S) -> b^2 / S (8 / pi for
    the semicircle, 2 for the box), approached logarithmically."""
    semi, square = frank.semicircle(1.0, 128), frank.box(2.0, 1.0, 128)
    assert frank.coefficients(semi, 100.0)["added_mass"] == pytest.approx(1.0, abs=0.006)
    assert frank.coefficients(semi, 300.0, "sway")["added_mass"] == pytest.approx(4.0 / math.pi**2, rel=0.01)
    high = frank.coefficients(square, 300.0)
    assert high["added_mass"] == pytest.approx(0.755 * math.pi / 2.0, rel=0.005) and high["damping"] < 1e-4
    low = frank.coefficients(square, 1e-3, "sway")
    assert low["added_mass"] == pytest.approx(0.755 * math.pi / 2.0, rel=0.006) and low["damping"] < 1e-4
    assert frank.coefficients(square, 1e-4)["damping"] == pytest.approx(2.0, rel=0.003)
    assert frank.coefficients(semi, 1e-4)["damping"] == pytest.approx(8.0 / math.pi, rel=0.003)
    assert frank.coefficients(square, 1e-3)["added_mass"] > 3.0  # heave added mass grows without bound (as -log K)


@pytest.mark.parametrize("mode", ["heave", "sway"])
def test_irregular_frequencies_of_the_box(mode):
    """The system's condition number (the box of beam 2 and draft 1, 32 panels) peaks at the interior problem's
    eigenvalues K_m = (m pi / b) coth(m pi d / b) (heave: 1.713 and 4.713; sway: 3.153): at each, and within
    0.5 % of it, it is more than seven times its median over K 0.2-5 (measured 7.4-250 times); at the
    case's frequencies, more than 10 % away from them, it is within 1.5 times the median (measured 0.9-1.3)."""
    irregular = frank.irregular_wavenumbers(2.0, 1.0, mode, 2)
    assert irregular == pytest.approx([1.7127, 4.7131] if mode == "heave" else [3.1533, 6.2832], abs=1e-3)
    section = frank.box(2.0, 1.0, 32)
    median = np.median([frank.coefficients(section, float(k), mode)["condition"] for k in np.linspace(0.2, 5.0, 25)])
    for k_i in irregular[irregular < 5.0]:
        for k in (0.995 * k_i, k_i, 1.005 * k_i):
            assert frank.coefficients(section, float(k), mode)["condition"] > 7.0 * median
    for k in radiation.FREQUENCIES:
        assert np.min(np.abs(k / irregular - 1.0)) > 0.1
        assert frank.coefficients(section, k, mode)["condition"] < 1.5 * median


def test_bad_input():
    section = frank.box(2.0, 1.0, 8)
    with pytest.raises(ValueError, match="mode 'roll' is not allowed: expected one of heave, sway"):
        frank.coefficients(section, 1.0, "roll")
    with pytest.raises(ValueError, match="K = 0.0 is not allowed"):
        frank.coefficients(section, 0.0)
    with pytest.raises(ValueError, match="section is not allowed to start off the waterline"):
        frank.coefficients(section[::-1], 1.0)
    with pytest.raises(ValueError, match="outside x >= 0, z <= 0"):
        frank.coefficients(section * np.array([1.0, -1.0]), 1.0)
    with pytest.raises(ValueError, match="section of shape"):
        frank.coefficients(section[:2], 1.0)
    with pytest.raises(ValueError, match="zero length"):
        frank.coefficients(np.vstack([section[:1], section]), 1.0)
