"""Powertrain of the egress paper (section 3.6): available torque, locked distribution, limits, slip rules."""

from __future__ import annotations

import numpy as np
import pytest

from egress_msgs_py import telemetry as tm
from egress_msgs_py.params import SCHEMA
from egress_vehicle.derived_defaults import tractive_effort
from egress_vehicle.powertrain import RPM, Powertrain, PowertrainConfig
from egress_vehicle.wong_vehicle import WongConfig, WongVehicle

P = SCHEMA.defaults()
C = P["powertrain.c_apf"]
R = 0.672
D_EQ = 0.2 * 0.33575


def test_available_torque_by_hand_with_the_fit_range_clip():
    pt = Powertrain(PowertrainConfig.from_params(P), 8, D_EQ)
    t = pt.available_torque(np.array([2.0, 7.0, -1.0]))
    f2 = C[0] + 2 * C[1] + 4 * C[2] + 8 * C[3]
    f6 = C[0] + 6 * C[1] + 36 * C[2] + 216 * C[3]
    np.testing.assert_allclose(t, np.array([f2, f6, C[0]]) / 8 * (R - D_EQ), rtol=1e-12)
    half = Powertrain(PowertrainConfig.from_params({**P, "powertrain.torque_scale": 0.5}), 8, D_EQ)
    np.testing.assert_allclose(half.available_torque(np.array([2.0])), 0.5 * t[:1], rtol=1e-12)


def test_tractive_effort_fit_against_its_reference():
    v = np.linspace(0.0, 6.0, 61)
    fit = np.polynomial.polynomial.polyval(v, C)
    assert fit[0] == pytest.approx(0.6 * 30000 * 9.81, rel=1e-12)   # low-speed limit 0.6 m g
    np.testing.assert_allclose(fit, tractive_effort(v, 30000.0, 9.81), rtol=0.09)
    # Headline physics the curve must allow: full torque beats m g sin 25° (with rolling resistance), half does not.
    weight_25 = 30000 * 9.81 * np.sin(np.radians(25.0))
    assert fit[v <= 3.0].min() > 1.05 * weight_25
    assert 0.5 * fit.max() < 0.9 * weight_25


def test_total_available_torque_sums_eight_wheels(flat_params, level):
    """Errata: T_AP = Σ over the n = 8 wheels (the printed Σ_{i=0}^{8} has nine terms)."""
    p = flat_params()
    veh = WongVehicle(WongConfig.from_params(p))
    _, tel = veh.step(level(p, 2.0), 0.002)
    powertrain = Powertrain(PowertrainConfig.from_params(p), 8, veh.tire.delta_eq)
    per_wheel = powertrain.available_torque(veh.initial_spin_rates() * (R - D_EQ))
    assert tel[tm.AVAILABLE_TORQUE][0] == pytest.approx(8 * per_wheel[0], rel=1e-9)


def _spin(p, level, speed, omega0, steps, **state_kw):
    veh = WongVehicle(WongConfig.from_params(p))
    veh.omega = np.full(8, omega0, dtype=float)
    states = level(p, speed, **state_kw)
    for _ in range(steps):
        loads, tel = veh.step(states, 0.002)
    return veh, loads, tel


def test_locked_wheels_share_one_spin_rate_with_torque_as_required(flat_params, level):
    p = flat_params()
    states = level(p, 2.0)
    states.wheel_position[::2, 2] -= 0.02   # left wheels deflect more: larger load, larger tractive torque
    veh = WongVehicle(WongConfig.from_params(p))
    _, tel = veh.step(states, 0.002)
    omega, torque = tel[tm.SPIN_RATE], tel[tm.POWERTRAIN_TORQUE]
    np.testing.assert_allclose(omega, omega[0], rtol=0, atol=1e-12)
    assert np.all(torque[::2] > 1.2 * torque[1::2])
    assert torque.sum() <= tel[tm.AVAILABLE_TORQUE][0] * (1 + 1e-12)


def test_torque_distribution_ratio_limit(flat_params, level):
    p = flat_params()
    states = level(p, 2.0)
    states.wheel_position[1:, 2] += 0.5       # only wheel 0 touches the ground, deflected 0.30 m (F_N 154 kN)
    states.wheel_position[0, 2] -= 0.30 - D_EQ
    veh = WongVehicle(WongConfig.from_params(p))
    _, tel = veh.step(states, 0.002)
    torque, total = tel[tm.POWERTRAIN_TORQUE], tel[tm.AVAILABLE_TORQUE][0]
    assert torque[0] == pytest.approx(0.375 * total, rel=1e-9)   # the loaded wheel would need all of it
    assert np.all(np.abs(torque) <= 0.375 * total * (1 + 1e-12))
    assert tel[tm.SPIN_RATE][0] < tel[tm.SPIN_RATE][1]           # it no longer turns with the others


def test_no_torque_above_the_spin_limit(flat_params, level):
    p = flat_params(powertrain__omega_lim_rpm=40.0)
    veh, _, tel = _spin(p, level, 2.0, 45.0 * RPM, 1)
    assert np.all(tel[tm.POWERTRAIN_TORQUE] == 0.0)


def test_limit_rule_holds_slip_at_the_target(flat_params, level):
    """The default rule ('limit'): torque is withheld beyond the target slip, from either side."""
    p = flat_params()
    for omega0 in (1.0 / R, 1.0 / (R * 0.6)):  # from free rolling, and from beyond the target slip
        _, loads, tel = _spin(p, level, 1.0, omega0, 300)
        np.testing.assert_allclose(tel[tm.SLIP], 0.25, atol=1e-9)
        assert tel[tm.POWERTRAIN_TORQUE].sum() < tel[tm.AVAILABLE_TORQUE][0]
        assert np.all(tel[tm.TRACTIVE_FORCE] > 0.5 * tel[tm.NORMAL_FORCE])


def _spin_powertrain(u, loaded, steps=300, dt=0.002):
    """The default powertrain driving eight wheels whose loaded ones have a linear tyre,
    T_T = R k i with i = 1 - u / (R ω), from free rolling; the spin rates after ``steps``."""
    pt = Powertrain(PowertrainConfig.from_params(P), 8, D_EQ)
    stiffness = 2.0e4  # N per unit slip: the torque to hold i_tar is well inside the available torque

    def tractive(w):
        w = np.broadcast_to(np.asarray(w, dtype=float), u.shape)
        return np.where(loaded, R * stiffness * (1.0 - u / (R * w)), 0.0)

    omega = u / R
    for _ in range(steps):
        omega = pt.step(omega, u, np.zeros(8), np.zeros(8), dt, tractive, np.full(8, 1e6), loaded).omega
    return omega


def test_a_wheel_in_the_air_does_not_set_the_limit_rules_cap():
    """Over a crest the front axle leaves the ground moving slower along its tangent (the horizontal top)
    than the loaded wheels on the slope: the loaded wheels' slip stays at the target instead of being held
    at the airborne axle's, near zero."""
    u = np.array([0.8, 0.8, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    loaded = np.array([False, False, True, True, True, True, True, True])
    omega = _spin_powertrain(u, loaded)
    np.testing.assert_allclose(omega, 1.0 / (0.75 * R), rtol=1e-9)      # slip 0.25 on the loaded wheels


def test_with_no_wheel_loaded_every_wheel_sets_the_cap():
    """Swimming: the locked wheels spin at the target slip of the slowest, not up to ω_lim."""
    u = np.array([0.8, 0.8, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    omega = _spin_powertrain(u, np.zeros(8, dtype=bool))
    np.testing.assert_allclose(omega, 0.8 / (0.75 * R), rtol=1e-9)


def test_printed_rule_starves_low_slip_wheels_and_runs_slipping_wheels_away(flat_params, level):
    """Errata: as printed ('no torque if slip is less than the target') the rule is unstable."""
    p = flat_params(powertrain__slip_rule="printed")
    _, _, tel = _spin(p, level, 2.0, 2.0 / R, 300)               # starts below the target: never powered
    assert np.all(tel[tm.POWERTRAIN_TORQUE] == 0.0)
    assert np.all(np.abs(tel[tm.SLIP]) < 0.01)
    _, _, tel = _spin(p, level, 2.0, 2.0 / (R * 0.74), 300)      # past the target, torque below traction:
    assert np.all(tel[tm.POWERTRAIN_TORQUE] == 0.0)              # the slip falls under the target, starved
    _, _, tel = _spin(p, level, 1.0, 1.0 / (R * 0.74), 300)      # past the target, torque above traction:
    assert np.all(tel[tm.SLIP] > 0.5)                            # runs away
    assert np.all(tel[tm.POWERTRAIN_TORQUE] > 0.0)
