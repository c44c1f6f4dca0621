"""The start at rest (egress_flow.static_start, init.static) against the statics of the world frame and the
linear model's own loads."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from egress_flow.rigid_body import BodiesConfig, Loads, VehicleBodies
from egress_msgs_py.frames import roll_pitch_yaw
from egress_msgs_py.params import SCHEMA, ParameterError, read_scenario
from egress_vehicle.linear_vehicle import LinearConfig, LinearVehicle

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"


def _params(**changes) -> dict:
    return SCHEMA.validate({**read_scenario(SCENARIOS / "ride_bounce_sweep.yaml"), "init.static": True, **changes})


def _at_rest(p: dict) -> tuple[VehicleBodies, LinearVehicle, np.ndarray]:
    """The bodies at the static start, the linear model and its tyre loads there."""
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(p))
    model = LinearVehicle(LinearConfig.from_params(p))
    _, telemetry = model.step(bodies.body_states(0, 0), p["sim.dt_s"])
    return bodies, model, telemetry["wheel_normal_force_N"]


@pytest.mark.parametrize("wheel_y", [[0.6, -0.6, 0.6, -0.6], [0.5, -0.7, 0.55, -0.65]])
def test_the_tyre_loads_at_rest_carry_the_weight_with_no_moment_about_the_centre_of_mass(wheel_y):
    """World statics, independent of the generalised forces the solve zeroes: Σ F_i = m g and Σ F_i (x_i - x_G)
    = Σ F_i (y_i - y_G) = 0 at the footprints below the wheel centres (the tyre force is vertical on level
    ground), with G the centre of mass of hull and wheels; an off-centre layout rolls the hull."""
    p = _params(**{"vehicle.wheel_y_m": wheel_y})
    bodies, _, load = _at_rest(p)
    weight = (p["vehicle.hull_mass_kg"] + 4 * p["vehicle.wheel_mass_kg"]) * p["sim.gravity_mps2"]
    wheels = bodies.wheel_positions()
    mass = weight / p["sim.gravity_mps2"]
    centre = (p["vehicle.hull_mass_kg"] * bodies.x + p["vehicle.wheel_mass_kg"] * wheels.sum(axis=0)) / mass
    assert load.sum() == pytest.approx(weight, rel=1e-10)
    np.testing.assert_allclose(load @ (wheels[:, :2] - centre[:2]), 0.0, atol=1e-9 * weight)
    roll, pitch, _ = roll_pitch_yaw(bodies.q)
    if wheel_y[0] == -wheel_y[1]:
        assert np.degrees(pitch) == pytest.approx(0.511, abs=0.001)     # nose down: the CG 0.1 m ahead of mid-wheelbase
        assert abs(roll) < 1e-12
        np.testing.assert_allclose(load, [1352.27, 1352.27, 1100.23, 1100.23], atol=0.01)
    else:
        assert abs(roll) > 1e-4          # the left wheels, nearer the CG, carry more, and their springs sink more


def test_the_bodies_stay_at_rest_under_the_linear_model():
    """Stepped through the node's models (the linear model's contact and springs, the implicit midpoint
    rule) at 70 km/h on the level approach to the sweep, the start does not move: no settling."""
    p = _params()
    bodies, model, _ = _at_rest(p)
    pitch0, z0, travel0 = roll_pitch_yaw(bodies.q)[1], bodies.x[2], bodies.s.copy()
    dt = p["sim.dt_s"]
    for k in range(250):      # 0.5 s: the front wheels reach the sweep at 1.0 s
        loads, _ = model.step(bodies.body_states(k * round(dt * 1e9), k), dt)
        bodies.step(dt, loads)
    assert abs(roll_pitch_yaw(bodies.q)[1] - pitch0) < 1e-10
    assert abs(bodies.x[2] - z0) < 1e-10
    np.testing.assert_allclose(bodies.s, travel0, atol=1e-10)
    assert bodies.u[0] == pytest.approx(p["init.speed_mps"], rel=1e-12)
    assert np.max(np.abs(bodies.u[2:])) < 1e-8


def test_the_solved_generalised_forces_vanish():
    p = _params()
    bodies, model, _ = _at_rest(p)
    loads, _ = model.step(bodies.body_states(0, 0), p["sim.dt_s"])
    weight = (p["vehicle.hull_mass_kg"] + 4 * p["vehicle.wheel_mass_kg"]) * p["sim.gravity_mps2"]
    assert np.max(np.abs(bodies.forces_at_rest(Loads.from_vehicle(loads)))) < 1e-9 * weight


@pytest.mark.parametrize("changes, words", [
    ({"vehicle.model": "wong"}, "expected vehicle.model 'linear'"),
    ({"linear.horizontal_k_Npm": 0.0}, "expected wheels and both spring rates > 0"),
    ({"init.hull_position_m": [19.5, 0.0, 0.6]}, "on the level ground before any ramp or road profile"),
    ({"substrate.road.kind": "flat", "substrate.angle_deg": 10.0, "substrate.foot_x_m": 0.5},
     "on the level ground before any ramp or road profile"),
])
def test_a_static_start_off_the_linear_model_or_level_ground_is_refused_in_one_line(changes, words):
    with pytest.raises(ParameterError, match=words) as info:
        _params(**changes)
    assert "init.static" in str(info.value) and "\n" not in str(info.value)
