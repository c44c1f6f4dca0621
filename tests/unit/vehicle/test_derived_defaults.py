"""The vehicle-solver defaults equal what egress_vehicle.derived_defaults derives, and carry their reasoning."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import polynomial

from egress_msgs_py.params import SCHEMA, wong
from egress_vehicle import derived_defaults

CYLINDER = "suspension.c_fcyl"


def test_schema_defaults_equal_the_derivation():
    """Every derived default but the cylinder force equals the derivation to 1e-9.

    The closed forms are a few roundings; the fitted ones (A_e cubic, c_b quadratic, the log-log c_A, the
    C_APF cubic) have bases of condition number 1.2e3 or less and are exact fits to 1.3e-12 (against the
    fits solved in rational arithmetic), so 1e-9 leaves a margin of 1e3 for another CPU's rounding and
    still is 1e6 below what a 1 % change of any assumed input moves them.
    """
    derived = derived_defaults.derive()
    assert CYLINDER in derived
    for name, value in derived.items():
        if name != CYLINDER:
            np.testing.assert_allclose(SCHEMA[name].default, value, rtol=1e-9, atol=0, err_msg=name)


def test_the_default_cylinder_force_is_the_derived_fit_over_the_stroke():
    """The c_Fcyl polynomial of the defaults gives the derived force to 1e-9 of the sprung weight.

    Its monomial basis over the 0.3 m stroke has condition number 6.3e6 (4.7e3 scaled and reduced by the
    constraints), which amplifies the round-off of the coefficients one by one: c_1 (5 kN/m, small by
    cancellation) of the defaults is 6e-8 off the fit solved in rational arithmetic while their force is
    within 7e-11 W of it. The force over the stroke is what the model uses and what the fit determines;
    its agreement bounds the rate's (Markov's inequality, 2 n²/L = 240/m) and the coefficients' in the
    stroke-scaled basis (by the condition number). 1e-9 W is 34 µN, nothing against the fit's own 2 %
    error; a 1 % change of the ride frequency moves the force by 0.18 W, of the polytropic exponent by
    0.034 W.
    """
    p = SCHEMA.defaults()
    stroke = np.linspace(0.0, p["suspension.rebound_stroke_m"] + p["suspension.jounce_stroke_m"], 301)
    weight = p["vehicle.hull_mass_kg"] / len(p["vehicle.wheel_x_m"]) * p["sim.gravity_mps2"]
    derived = polynomial.polyval(stroke, derived_defaults.derive()[CYLINDER])
    default = polynomial.polyval(stroke, p[CYLINDER])
    assert np.max(np.abs(default - derived)) <= 1e-9 * weight


def test_every_default_names_its_source():
    for p in wong.PARAMS:
        assert p.source.startswith("egress paper Table 1") or len(p.source) > 40, p.name


def test_a_gas_column_shorter_than_the_jounce_stroke_is_refused(monkeypatch):
    monkeypatch.setitem(derived_defaults.ASSUMED, "ride_frequency_hz", 1.6)
    with pytest.raises(ValueError, match="ride frequency 1.6 Hz is not allowed"):
        derived_defaults.derive()
