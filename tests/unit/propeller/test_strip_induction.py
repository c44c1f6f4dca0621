"""The actuator strip's own induction and the effective advance speed, against closed forms and a direct
Biot-Savart integration of the strip's edge vortex sheets."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from egress_flow.strip_induction import axial_induction_factor, effective_advance_speed, induced_speed_at_strip

R = 0.225
RHO = 1000.0


def sheet_induction(x: float, s: float, r: float) -> float:
    """u / u_d at (x, s) from the two edge sheets (strength 2 u_d, from the strip at x' = 0 to x' = inf),
    each a row of 2-D point vortices u = Gamma (z0 - s) / (2 pi rho^2) integrated numerically."""
    def one(z0: float, sign: float) -> float:
        f = lambda xp: (z0 - s) / ((xp - x) ** 2 + (z0 - s) ** 2)  # noqa: E731
        return sign * quad(f, 0.0, np.inf, limit=200)[0] / (2 * math.pi)
    return 2.0 * (one(r, 1.0) + one(-r, -1.0))


def test_on_the_axis_the_induction_is_glauert_s_strip_law():
    # u(x) = u_d (1 + (2/pi) arctan(x/R)) on the axis, x < 0 upstream: 30 % of u_d one diameter ahead
    for d in (0.1, 2 * R, 3 * 2 * R):
        g = axial_induction_factor(d, np.array([0.0]), np.array([1.0]), R)
        assert g == pytest.approx(1.0 - 2.0 / math.pi * math.atan(d / R), rel=1e-12)
    assert axial_induction_factor(2 * R, np.array([0.0]), np.array([1.0]), R) == pytest.approx(0.2952, abs=1e-4)


@pytest.mark.parametrize("s", [0.0, 0.1, -0.2, 0.3, -0.5])
def test_off_the_axis_the_induction_is_that_of_the_edge_vortex_sheets(s):
    for d in (0.2, 0.45, 1.0):
        g = axial_induction_factor(d, np.array([s]), np.array([1.0]), R)
        assert g == pytest.approx(sheet_induction(-d, s, R), rel=1e-6, abs=1e-9)


def test_the_factor_is_the_weighted_mean_over_the_points():
    s, w = np.array([-0.1, 0.0, 0.2]), np.array([1.0, 2.0, 3.0])
    each = [axial_induction_factor(0.45, np.array([si]), np.array([1.0]), R) for si in s]
    assert axial_induction_factor(0.45, s, w, R) == pytest.approx(float(np.dot(w, each) / w.sum()), rel=1e-12)


def test_induced_speed_satisfies_the_strip_momentum_balance():
    f = 20e3  # N/m
    assert induced_speed_at_strip(0.0, f, RHO, R) == pytest.approx(math.sqrt(f / (4 * RHO * R)), rel=1e-12)
    for v in (0.5, 2.0, 6.0):
        u = induced_speed_at_strip(v, f, RHO, R)
        assert RHO * 2 * R * (v + u) * 2 * u == pytest.approx(f, rel=1e-10)
    assert induced_speed_at_strip(-1.0, f, RHO, R) == induced_speed_at_strip(0.0, f, RHO, R)
    assert induced_speed_at_strip(2.0, 0.0, RHO, R) == 0.0 and induced_speed_at_strip(2.0, -5.0, RHO, R) == 0.0


@pytest.mark.parametrize("v", [0.0, 0.3, 1.5, 4.0])
def test_effective_advance_speed_inverts_the_sampled_one(v):
    f, g = 15e3, 0.3
    sampled = v + g * induced_speed_at_strip(v, f, RHO, R)
    assert effective_advance_speed(sampled, f, RHO, R, g) == pytest.approx(v, abs=1e-9)


def test_a_sampled_speed_below_the_bollard_induction_is_a_stream_from_astern():
    f, g = 15e3, 0.3
    u0 = induced_speed_at_strip(0.0, f, RHO, R)
    assert effective_advance_speed(0.5 * g * u0, f, RHO, R, g) == pytest.approx(-0.5 * g * u0, rel=1e-12)
    assert effective_advance_speed(1.2, 0.0, RHO, R, g) == 1.2  # no thrust, no induction
