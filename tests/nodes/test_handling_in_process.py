"""The step steer through the real lockstep (scenarios/handling_step_steer.yaml: 70 km/h, a 3° steering-wheel
step, 0.08 g) against the linear single-track model's closed forms (Gillespie 1992, ch. 6; Rajamani 2012,
sec. 3.3): the steady yaw-rate gain and the understeer gradient within 5 %, and the directions a left turn
gives the tyre forces, the roll and the load transfer."""

from __future__ import annotations

import json

import numpy as np
import pytest

from egress_msgs_py.frames import roll_pitch_yaw
from egress_supervisor.run_data import read_run
from egress_vehicle.single_track import SingleTrack


@pytest.fixture(scope="module")
def step(recorded_run):
    return read_run(recorded_run("handling_step_steer.yaml"))


def test_steady_yaw_rate_gain_and_understeer_gradient_match_the_single_track_model(step):
    steady = step.summary["outcome"]["steady"]
    ref = SingleTrack.of(step.params)
    gain = ref.yaw_rate_gain(steady["speed_mps"])
    print(json.dumps(steady), f"closed form: gain {gain:.4f} 1/s, K {np.degrees(ref.understeer_gradient) * 9.81:.4f} deg/g")
    assert ref.understeer_gradient == pytest.approx(9.96e-5, rel=0.01)      # 0.056 deg/g: nearly neutral
    assert steady["lateral_acceleration_mps2"] == pytest.approx(0.80, abs=0.02)
    assert steady["yaw_rate_gain_per_s"] == pytest.approx(gain, rel=0.05)
    assert steady["understeer_gradient_rad_per_mps2"] == pytest.approx(ref.understeer_gradient, rel=0.05)
    # Neutral steer's gain V / L is 2.4 % higher: an oversteering K would fail this.
    assert steady["yaw_rate_gain_per_s"] < steady["speed_mps"] / ref.wheelbase_m
    assert abs(steady["speed_mps"] - step.params["handling.target_speed_mps"]) < 0.01   # the speed loop holds it


def test_a_left_turn_pushes_every_tyre_left_rolls_the_hull_right_and_loads_the_right_wheels(step):
    late = step.t_vehicle > 4.0
    fy = step.vehicle["wheel_lateral_force_N"][late].mean(axis=0)
    fz = step.vehicle["wheel_normal_force_N"][late].mean(axis=0)
    assert np.all(fy > 0)
    assert fy[1] > fy[0] and fy[3] > fy[2]                                  # the loaded outer (right) tyres
    assert fz[1] > fz[0] and fz[3] > fz[2]
    # Lateral load transfer m a_y h / t: the CG 0.59 m high over the ground-level roll centre, 1.2 m track.
    mass, a_y = 500.0, step.summary["outcome"]["steady"]["lateral_acceleration_mps2"]
    transfer = (fz[1] + fz[3] - fz[0] - fz[2]) / 2
    height = (400.0 * step.hull_position[-1, 2] + 25.0 * step.wheel_position[-1, :, 2].sum()) / mass
    assert transfer == pytest.approx(mass * a_y * height / 1.2, rel=0.05)
    roll = roll_pitch_yaw(step.hull_quaternion)[:, 0]
    assert roll[-1] - roll[np.searchsorted(step.t, 1.5)] > 0                 # left side up: rolls out of the turn
    assert step.summary["outcome"]["peak_road_wheel_angle_deg"] == pytest.approx(3.0 / 15.0, rel=1e-9)
