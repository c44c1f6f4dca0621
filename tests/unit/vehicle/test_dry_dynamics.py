"""Dry dynamics: WongVehicle driving the lead's rigid-body core (no ROS, no water).

A pure-python loop ``states -> WongVehicle.step -> VehicleBodies.step`` at the
2 ms coupling step of Table 1. Numbers the cases produce are printed (run
with ``-s`` to see them) and quoted in docs/vehicle.md.
"""

from __future__ import annotations

import numpy as np
import pytest

from egress_flow.rigid_body import BodiesConfig, VehicleBodies
from egress_msgs_py import telemetry as tm
from egress_msgs_py.params import SCHEMA
from egress_vehicle.powertrain import Powertrain, PowertrainConfig, SpinUpdate
from egress_vehicle.wong_vehicle import WongConfig, WongVehicle

G = 9.81
M = 30000.0
R = 0.672
DT = 0.002
DELTA_EQ = 0.2 * 0.33575
CG_ABOVE_AXLE = 1.1808 - 0.150        # hull CG above the wheel centres at Δz = Δz_r (core parameters)
CG_HEIGHT = R - DELTA_EQ + CG_ABOVE_AXLE
MPH = 0.44704


class LockedBrakes(Powertrain):
    """A brake that holds every wheel at ω = 0: the spin equation with dω/dt = 0 gives the torque it takes."""

    def step(self, omega0, u, slip0, flow_torque, dt, tractive_torque_of, bound, loaded) -> SpinUpdate:
        omega = np.zeros(self.n)
        torque = tractive_torque_of(omega) - flow_torque
        return SpinUpdate(omega=omega, torque=torque, available=0.0)


def _pitch_up_deg(q: np.ndarray) -> float:
    return float(-np.degrees(2.0 * np.arcsin(q[2])))


def _simulate(overrides: dict, t_end: float, locked: bool = False, stop=None):
    p = SCHEMA.validate({"vehicle.model": "wong", **overrides})
    veh = WongVehicle(WongConfig.from_params(p))
    if locked:
        veh.powertrain = LockedBrakes(PowertrainConfig.from_params(p), veh.n, veh.tire.delta_eq)
        veh.omega[:] = 0.0
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(p))
    pitch_rate = []
    for k in range(int(round(t_end / DT))):
        states = bodies.body_states(int(k * DT * 1e9), k)
        loads, tel = veh.step(states, DT)
        bodies.step(DT, loads)
        pitch_rate.append(float(bodies.omega_world[1]))
        if stop is not None and stop(veh, bodies):
            break
    return veh, bodies, tel, np.array(pitch_rate)


def _on_slope(theta_deg: float) -> dict:
    """A long slope under the whole vehicle, the vehicle at rest on it at the designed equilibrium."""
    th = np.radians(theta_deg)
    foot_x = -100.0
    n = np.array([-np.sin(th), 0.0, np.cos(th)])
    surface = np.array([0.0, 0.0, -foot_x * np.tan(th)])
    return {"substrate.angle_deg": theta_deg, "substrate.foot_x_m": foot_x, "substrate.height_m": 100.0,
            "init.hull_position_m": list(surface + CG_HEIGHT * n), "init.hull_pitch_deg": -theta_deg,
            "init.speed_mps": 0.0}


# ---------------------------------------------------------------------------- (a) rest
def test_at_rest_on_flat_ground_settles_at_the_designed_equilibrium():
    overrides = {"substrate.angle_deg": 0.0, "init.speed_mps": 0.0, "powertrain.torque_scale": 0.0,
                 "init.hull_position_m": [0.0, 0.0, CG_HEIGHT + 0.01]}   # dropped from 1 cm above equilibrium
    p = SCHEMA.validate({"vehicle.model": "wong", **overrides})
    veh = WongVehicle(WongConfig.from_params(p))
    veh.omega[:] = 0.0
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(p))
    for k in range(1500):
        loads, tel = veh.step(bodies.body_states(k, k), DT)
        bodies.step(DT, loads)
    total = tel[tm.NORMAL_FORCE].sum()
    print(f"\nrest: sum F_N / m g = {total / (M * G):.5f}, strokes {tel[tm.SUSPENSION_STROKE].round(4)}, "
          f"deflections {tel[tm.TIRE_DEFLECTION].round(4)}, hull speed {np.linalg.norm(bodies.u[0:3]):.2e} m/s")
    assert total == pytest.approx(M * G, rel=0.005)
    np.testing.assert_allclose(tel[tm.SUSPENSION_STROKE], 0.150, atol=1e-3)
    np.testing.assert_allclose(tel[tm.TIRE_DEFLECTION], DELTA_EQ, atol=5e-4)
    assert np.linalg.norm(bodies.u[0:3]) < 0.02


# ---------------------------------------------------------------------------- (b) slopes
def _speed_along(bodies: VehicleBodies, theta_deg: float) -> float:
    th = np.radians(theta_deg)
    return float(bodies.u[0] * np.cos(th) + bodies.u[2] * np.sin(th))


@pytest.mark.parametrize("theta, holds", [(20.0, True), (32.0, False)])
def test_locked_wheels_hold_or_slide_as_adhesion_predicts(theta, holds):
    """Locked tyres hold while tan θ is below the peak of the traction curve (0.545 at skid 0.155 for the
    Table 1 μ_p = 0.6, μ_s = 0.4), and slide at μ_s once sliding: 20° (tan 0.36) holds, 32° (tan 0.62) slides
    at about g (sin θ - μ_s cos θ) = 1.87 m/s²."""
    _, bodies, tel, _ = _simulate({**_on_slope(theta), "powertrain.torque_scale": 0.0}, 2.0, locked=True)
    v = _speed_along(bodies, theta)
    print(f"\nlocked on {theta:g} deg: speed along the slope after 2 s {v:+.3f} m/s, "
          f"F_T/F_N {(tel[tm.TRACTIVE_FORCE].sum() / tel[tm.NORMAL_FORCE].sum()):+.3f}")
    if holds:
        assert abs(v) < 0.05        # creep of the regularised slip (speed floor 0.5 m/s) only
    else:
        th = np.radians(theta)
        assert v == pytest.approx(-G * (np.sin(th) - 0.4 * np.cos(th)) * 2.0, rel=0.25)


def test_the_braked_pitch_transient_decays_the_same_from_a_start_moved_by_round_off():
    """On a braked 20° slope the pitch transient (the vehicle is set down with equal strokes) decays over
    6 s (1-s envelopes of the pitch rate 9.8, 7.8, 3.9, 2.3, 1.2, 1.0 °/s) and is still there after 5 s.

    The run is deterministic: the hull set down 1e-12 m further along x gives the same envelopes (to 1e-11
    measured) and the left and right wheels keep equal slips (to 1e-17). A tyre force that switched
    chaotically step by step would amplify the 1e-12 m to the size of the transient within a second
    (as the slip from the wheel's own speed does at the 2 ms step: divergence rate about 120/s), so
    rtol 1e-6 separates the two by five orders of magnitude either way.
    """
    envelopes = []
    for shift in (0.0, 1e-12):
        overrides = {**_on_slope(20.0), "powertrain.torque_scale": 0.0}
        overrides["init.hull_position_m"][0] += shift
        _, _, tel, rate = _simulate(overrides, 6.0, locked=True)
        envelopes.append(np.degrees(np.abs(rate).reshape(6, -1).max(axis=1)))
        np.testing.assert_allclose(tel[tm.SLIP][0::2], tel[tm.SLIP][1::2], rtol=0, atol=1e-12)
    print(f"\nbraked 20 deg, 1-s envelopes of the pitch rate: {np.round(envelopes[0], 2)} deg/s")
    assert np.all(np.diff(envelopes[0]) < 0.0)
    assert envelopes[0][-1] > 0.5
    np.testing.assert_allclose(envelopes[1], envelopes[0], rtol=1e-6)


@pytest.mark.parametrize("theta, climbs", [(15.0, True), (33.0, False)])
def test_powered_wheels_climb_or_slide_as_adhesion_predicts(theta, climbs):
    """At the target slip 0.25 the tyre gives F_T/F_N = 0.538: 15° (tan 0.27) is climbed, 33° (tan 0.65)
    is not and the vehicle slides back with its wheels spinning forward."""
    _, bodies, tel, _ = _simulate(_on_slope(theta), 2.0)
    v = _speed_along(bodies, theta)
    print(f"\npowered on {theta:g} deg: speed along the slope after 2 s {v:+.3f} m/s, "
          f"slip {tel[tm.SLIP].round(3)}")
    if climbs:
        assert v > 1.0
    else:
        assert v < -0.5
        assert np.all(tel[tm.SPIN_RATE] > 0.0) or np.all(tel[tm.SLIP] > 0.0)


# ---------------------------------------------------------------------------- (c) dry ramp
FRONT_AXLE_X = 2.4       # core layout: axles at x = +-2.4, +-0.8 m about the CG (errata E1)


def _ramp(angle_deg: float, torque_scale: float, t_end: float, height: float = 3.0) -> dict:
    """The Table 1 vehicle at 5 mph, its front wheel centres 1.0 m before the ramp foot (flat ground before
    it), at the static equilibrium height, as in scenarios/dry_ramp_*.yaml."""
    overrides = {"substrate.angle_deg": angle_deg, "substrate.height_m": height,
                 "powertrain.torque_scale": torque_scale, "init.speed_mps": 5 * MPH,
                 "init.hull_position_m": [-FRONT_AXLE_X - 1.0, 0.0, CG_HEIGHT]}
    out = {"climbed_s": None, "max_extent_m": -np.inf, "min_speed_mps": np.inf, "max_pitch_deg": 0.0}

    def stop(veh, bodies):
        sub = veh.substrate
        wheels = bodies.wheel_positions()
        front = float(np.mean(wheels[:2, 0]))
        slope_len = sub.height / np.sin(sub.angle_rad)
        extent = (min(front, sub.inflection_x) - sub.foot_x) / np.cos(sub.angle_rad) + max(front - sub.inflection_x, 0)
        out["max_extent_m"] = max(out["max_extent_m"], extent if front > sub.foot_x else front - sub.foot_x)
        out["min_speed_mps"] = min(out["min_speed_mps"], float(bodies.u[0]))
        out["max_pitch_deg"] = max(out["max_pitch_deg"], _pitch_up_deg(bodies.q))
        out["slope_length_m"] = slope_len
        if np.all(wheels[:, 0] > sub.inflection_x) and bodies.u[0] > 0 and out["climbed_s"] is None:
            out["climbed_s"] = bodies.steps_taken * DT
        return out["climbed_s"] is not None or out["max_pitch_deg"] > 90.0

    _, bodies, _, _ = _simulate(overrides, t_end, stop=stop)
    out["time_s"] = bodies.steps_taken * DT
    print(f"\nramp {angle_deg:g} deg (rise {height:g} m), torque x{torque_scale:g}: " +
          ", ".join(f"{k} {v:.2f}" if isinstance(v, float) else f"{k} {v}" for k, v in out.items()))
    return out


TIP_BACK_DEG = float(np.degrees(np.arctan2(FRONT_AXLE_X, CG_HEIGHT)))
"""Hull pitch at which the CG stands over the rear axle's contact (55.7°): the vehicle turns over beyond it."""


def test_dry_ramp_25deg_is_climbed_without_pitching_over():
    """Errata E1: with Table 1's front axle 1.8144 m ahead of the CG (tip-back angle 48°) the vehicle turned
    over backward on this ramp (hull pitch 81°); on the core layout it climbs with a margin to tip-back."""
    np.testing.assert_allclose(SCHEMA.defaults()["vehicle.wheel_x_m"][::2], [FRONT_AXLE_X, 0.8, -0.8, -FRONT_AXLE_X])
    out = _ramp(25.0, 1.0, 3.6)
    assert out["climbed_s"] is not None
    assert out["min_speed_mps"] > 0.5 * 5 * MPH
    assert out["max_pitch_deg"] < TIP_BACK_DEG - 10.0


def test_dry_ramp_35deg_is_not_climbed():
    """The same 7.10 m ramp plate as at 25° raised to 35° (rise 4.07 m): the vehicle hops off the ramp
    where its rear axles meet the slope, lands short of the inflection point, stops and slides back
    (docs/vehicle.md; a steady climb would need F_T/F_N = tan 35° = 0.70, above the tyres' 0.545)."""
    out = _ramp(35.0, 1.0, 3.0, height=7.0986 * np.sin(np.radians(35.0)))
    assert out["climbed_s"] is None
    assert out["max_extent_m"] < out["slope_length_m"]
    assert out["min_speed_mps"] < 0.0
    assert out["max_pitch_deg"] < TIP_BACK_DEG


def test_dry_ramp_25deg_with_half_torque_is_not_climbed():
    out = _ramp(25.0, 0.5, 4.4)
    assert out["climbed_s"] is None
    assert out["max_extent_m"] < out["slope_length_m"] + FRONT_AXLE_X   # the rear axle never reaches the top
    assert out["min_speed_mps"] < 0.0          # it stops and rolls back
    assert out["max_pitch_deg"] < TIP_BACK_DEG


def test_tyre_forces_do_not_depend_on_the_step_size():
    """Powered climb of 15° from rest: the same speed and tractive force after 2 s at dt = 4 ms and 2 ms."""
    results = []
    for dt in (0.004, 0.002):
        p = SCHEMA.validate({"vehicle.model": "wong", **_on_slope(15.0), "sim.dt_s": dt})
        veh, bodies = WongVehicle(WongConfig.from_params(p)), VehicleBodies.from_config(BodiesConfig.from_params(p))
        for k in range(int(round(2.0 / dt))):
            loads, tel = veh.step(bodies.body_states(k, k), dt)
            bodies.step(dt, loads)
        results.append((_speed_along(bodies, 15.0), tel[tm.TRACTIVE_FORCE].sum()))
    (v4, f4), (v2, f2) = results
    print(f"\nstep size: dt 4 ms -> {v4:.4f} m/s, {f4:.0f} N; dt 2 ms -> {v2:.4f} m/s, {f2:.0f} N")
    assert v4 == pytest.approx(v2, rel=2e-3)
    assert f4 == pytest.approx(f2, rel=5e-3)
