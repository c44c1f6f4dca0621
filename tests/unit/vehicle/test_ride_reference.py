"""The linear 7-DOF ride model (egress_vehicle.ride_reference) against closed forms of its parts."""

from __future__ import annotations

import numpy as np
import pytest

from egress_vehicle.ride_reference import RideConfig, RideReference

PAPER = RideConfig(sprung_mass_kg=400.0, sprung_inertia_kgm2=(200.0, 1100.0, 1100.0), wheel_mass_kg=25.0,
                   wheel_inertia_kgm2=(0.6, 1.1, 0.6), wheel_x_m=(0.7, 0.7, -0.9, -0.9),
                   wheel_y_m=(0.6, -0.6, 0.6, -0.6), wheel_z_m=(-0.35,) * 4, suspension_k_Npm=2e4,
                   suspension_c_Nspm=2e3, tire_k_Npm=1.5e5, tire_c_Nspm=0.0, gravity_mps2=9.81)


def test_static_spring_forces_follow_the_lever_rule():
    ref = RideReference(PAPER)
    w = 400.0 * 9.81
    np.testing.assert_allclose(ref.spring_force_N, [w * 0.9 / 3.2] * 2 + [w * 0.7 / 3.2] * 2, rtol=1e-12)
    np.testing.assert_allclose(ref.wheel_height_m[[0, 2]], 0.35 - ref.spring_force_N[[0, 2]] / 2e4, rtol=1e-12)


def test_roll_inertia_is_the_routh_reduction_of_the_wheels_swinging_sideways():
    """Sway free: I = I_xx + 4 I_w,xx + Σ m_w h² - (Σ m_w h)² / m_total (the yaw coupling, Σ m_w h x over
    I_zz, moves it by 1e-5)."""
    ref = RideReference(PAPER)
    h = ref.wheel_height_m
    closed = 200.0 + 4 * 0.6 + 25.0 * np.sum(h ** 2) - (25.0 * np.sum(h)) ** 2 / 500.0
    assert ref.M[2, 2] == pytest.approx(closed, rel=1e-4)
    assert RideReference(PAPER, classical=True).M[2, 2] == 200.0


def test_a_roll_input_moves_neither_heave_nor_pitch_and_a_bounce_input_no_roll():
    ref = RideReference(PAPER, road_speed_mps=19.4)
    f = np.array([0.7, 1.9, 6.0, 12.0])
    roll = ref.response(f, ref.track_inputs(f, 19.4, anti_phase=True))
    bounce = ref.response(f, ref.track_inputs(f, 19.4, anti_phase=False))
    assert np.max(np.abs(roll[:2])) < 1e-12 * np.max(np.abs(roll[2]))
    assert np.max(np.abs(bounce[2])) < 1e-12 * np.max(np.abs(bounce[:2]))


def test_quasi_static_transmissibility_is_one_and_wheel_hop_is_near_the_quarter_car():
    """At 0.01 Hz the body follows the road; a wheel hops near sqrt((k_s + k_t) / m_w) (13.1 Hz), the
    body nearly still."""
    ref = RideReference(PAPER)
    slow = ref.response([0.01], np.ones(4))
    assert abs(slow[0, 0]) == pytest.approx(1.0, abs=1e-3)
    modes = ref.modes()
    quarter_car = np.sqrt((2e4 + 1.5e5) / 25.0) / (2 * np.pi)
    for name in ("front hop", "front tramp", "rear hop", "rear tramp"):
        assert modes[name].natural_hz == pytest.approx(quarter_car, rel=0.15)
    assert modes["pitch"].natural_hz < modes["roll"].natural_hz < modes["bounce"].natural_hz < 3.0


def test_the_textbook_model_would_miss_roll_by_five_percent():
    """The effective inertia and the preload's tipping moment, which the classical 7-DOF drops, lower the
    roll frequency by 5 % and pitch by 2 % on this vehicle: why the node check uses the full model."""
    full, textbook = RideReference(PAPER).modes(), RideReference(PAPER, classical=True).modes()
    assert textbook["roll"].natural_hz / full["roll"].natural_hz - 1 == pytest.approx(0.054, abs=0.005)
    assert textbook["pitch"].natural_hz / full["pitch"].natural_hz - 1 == pytest.approx(0.019, abs=0.003)
