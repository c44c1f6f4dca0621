"""The handling manoeuvres in a lockstep-free loop (``states -> LinearVehicle.step -> VehicleBodies.step``, the
same physics the nodes run) and the ``handling`` outcome: the constant-radius turn against the linear
single-track model's closed forms, the 70 km/h ISO 3888-1 double lane change with the default driver, and
the evaluator's course checks on made-up paths."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from egress_flow.rigid_body import BodiesConfig, VehicleBodies
from egress_msgs_py.handling_course import DoubleLaneChange, lane_widths
from egress_msgs_py.params import SCHEMA, read_scenario
from egress_msgs_py.payloads import BodyStates, Channels
from egress_supervisor.handling_outcome import HandlingManoeuvre
from egress_vehicle.linear_vehicle import LinearConfig, LinearVehicle
from egress_vehicle.single_track import SingleTrack

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"


def _run(scenario: str, **overrides) -> tuple[dict, dict]:
    raw = read_scenario(SCENARIOS / scenario)
    raw.update(overrides)
    p = SCHEMA.validate(raw)
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(p))
    vehicle = LinearVehicle(LinearConfig.from_params(p))
    outcome = HandlingManoeuvre.from_params(p)
    dt = p["sim.dt_s"]
    for k in range(int(round(p["run.duration_s"] / dt))):
        states = bodies.body_states(int(round(k * dt * 1e9)), k)
        loads, tel = vehicle.step(states, dt)
        bodies.step(dt, loads)
        if outcome.update((k + 1) * dt, bodies.body_states(int(round((k + 1) * dt * 1e9)), k + 1),
                          Channels(states.stamp_ns, k, tel), Channels(states.stamp_ns, k, {})):
            break
    return p, outcome.result()


def test_constant_radius_turn_matches_the_single_track_model():
    """300 m at 70 km/h (0.13 g): the steady yaw-rate gain and the understeer gradient within 5 % of the
    closed forms (the understeer term is 2 % of the steer angle here: the gradient check is the sharp one)."""
    p, out = _run("handling_constant_radius.yaml", **{"run.duration_s": 10.0})   # steady from 7 s
    steady, ref = out["steady"], SingleTrack.of(p)
    print(steady)
    assert steady["speed_mps"] * np.radians(steady["yaw_rate_degps"]) == pytest.approx(
        steady["lateral_acceleration_mps2"], rel=0.01)                         # a_y = V r on a steady circle
    radius = steady["speed_mps"] / np.radians(steady["yaw_rate_degps"])
    assert radius == pytest.approx(300.0, rel=0.02)                           # the driver holds the circle
    assert steady["yaw_rate_gain_per_s"] == pytest.approx(ref.yaw_rate_gain(steady["speed_mps"]), rel=0.05)
    assert steady["understeer_gradient_rad_per_mps2"] == pytest.approx(ref.understeer_gradient, rel=0.05)


def test_the_double_lane_change_at_70_kmh_stays_in_its_lanes():
    p, out = _run("handling_dlc_70kmh.yaml")
    print({k: v for k, v in out.items() if k != "peak_tyre_lateral_force_N"})
    assert out["course_completed"] and out["stayed_in_lane"] and out["cones_struck"] == 0
    assert out["min_speed_mps"] > 0.98 * p["handling.target_speed_mps"]
    assert 8.0 < out["peak_yaw_deg"] < 15.0                                  # the ride paper: about 10-12 deg
    assert out["peak_lateral_acceleration_mps2"] < 0.8 * 9.81                # inside the tyres' friction (D/F_z 0.95)
    assert out["max_path_deviation_m"] < 0.5


def _straight(outcome: HandlingManoeuvre, y_of_x, speed: float = 20.0, dt: float = 0.01) -> dict:
    n = 4
    for k in range(int(300.0 / speed / dt)):
        x = -20.0 + speed * k * dt
        y, slope = y_of_x(x), (y_of_x(x + 0.01) - y_of_x(x - 0.01)) / 0.02
        yaw = np.arctan(slope)
        q = np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])
        v = speed * np.array([np.cos(yaw), np.sin(yaw), 0.0])
        s = BodyStates(stamp_ns=0, step=k, hull_position=np.array([x, y, 0.6]), hull_quaternion=q, hull_velocity=v,
                       hull_angular_velocity=np.zeros(3), wheel_position=np.zeros((n, 3)),
                       wheel_velocity=np.zeros((n, 3)), suspension_travel=np.zeros((n, 2)),
                       suspension_rate=np.zeros((n, 2)), wheel_flow_torque=np.zeros(n),
                       wheel_free_surface_z=np.full(n, np.nan), prop_water_fraction=np.zeros(0))
        if outcome.update(k * dt, s, Channels(0, k, {}), Channels(0, k, {})):
            break
    return outcome.result()


def test_the_course_and_its_checks_on_made_up_paths():
    course = DoubleLaneChange(1.5, 50.0)
    assert lane_widths(1.5) == pytest.approx((1.9, 2.05, 2.2))
    a, b, c = course.lanes
    assert (a.x_start, a.x_end, b.x_start, b.x_end, c.x_start, c.x_end) == (50.0, 65.0, 95.0, 120.0, 145.0, 160.0)
    assert b.centre - a.centre == pytest.approx(3.5) and c.y_right == pytest.approx(a.y_right)
    assert len(course.cones()) == 2 * (7 + 11 + 7)                            # 2.5 m apart, both ends
    outcome = lambda: HandlingManoeuvre((0.7, 0.7, -0.9, -0.9), 15.0, 1.0, course, (2.2, 1.5), None)  # noqa: E731
    on_line = _straight(outcome(), lambda x: float(course.centre_y(np.array([x]))[0]))
    assert on_line["course_completed"] and on_line["stayed_in_lane"] and on_line["cones_struck"] == 0
    assert on_line["max_path_deviation_m"] < 0.1
    straight = _straight(outcome(), lambda x: 0.0)                         # never changes lanes: passes lane 3 by
    assert not straight["stayed_in_lane"] and straight["cones_struck"] == 0   # (its cones 1.7 m to the left)
    assert straight["left_lane_at_s"] == pytest.approx((95.0 - 1.0 + 20.0) / 20.0, abs=0.02)   # front at lane 3
    assert straight["max_path_deviation_m"] == pytest.approx(3.5, rel=0.01)
    wide = _straight(outcome(), lambda x: 0.4)                             # 0.4 m left of lane 1's centre
    assert wide["cones_struck"] == 7                                        # lane 1's left-hand row (at 0.95 m)
    assert wide["left_lane_at_s"] == pytest.approx((50.0 - 1.0 + 20.0) / 20.0, abs=0.02)
