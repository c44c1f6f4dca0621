"""The bounce and the roll sweep through the real lockstep (scenarios/ride_bounce_sweep.yaml, its first 3 s:
1 s of flat road, then the sweep from 0.5 Hz to 4.3 Hz at 70 km/h): every wheel rides its own track, the
bounce sweep heaves the hull without rolling it and the roll sweep rolls it without heaving it."""

from __future__ import annotations

import numpy as np
import pytest

from egress_msgs_py.frames import quat_to_matrix
from egress_msgs_py.ramp_profile import RampProfile
from egress_supervisor.run_data import read_run


@pytest.fixture(scope="module")
def bounce(recorded_run):
    return read_run(recorded_run("ride_bounce_sweep.yaml", 3.0, **{"substrate.road.kind": "bounce_sweep"}))


@pytest.fixture(scope="module")
def roll(recorded_run):
    return read_run(recorded_run("ride_bounce_sweep.yaml", 3.0, **{"substrate.road.kind": "roll_sweep"}))


def _roll_angle(run) -> np.ndarray:
    return np.array([np.arctan2(m[2, 1], m[2, 2]) for m in map(quat_to_matrix, run.hull_quaternion)])


@pytest.mark.parametrize("which", ["bounce", "roll"])
def test_each_tyre_rides_the_track_under_it(which, request):
    """Wheel-centre height = the road under the wheel's own track + R - δ (the tyre deflection the vehicle
    node reports), within 20 µm at slopes below 0.5°, while the road under the wheels moves by its 6 mm."""
    run = request.getfixturevalue(which)
    road = RampProfile.from_params(run.params)
    w = run.wheel_position
    n = min(len(run.t), len(run.t_vehicle))
    under = road.surface_z(w[:n, :, 0], w[:n, :, 1])
    gap = w[:n, :, 2] - under - (run.params["vehicle.wheel_radius_m"] - run.vehicle["tire_deflection_m"][:n])
    assert np.max(np.abs(gap)) < 2e-5
    sweep = run.t[:n] > 1.5
    assert np.ptp(under[sweep], axis=0) == pytest.approx(np.full(4, 0.006), rel=0.02)
    left, right = under[:, [0, 2]], under[:, [1, 3]]
    sign = 1.0 if which == "bounce" else -1.0
    np.testing.assert_allclose(right, sign * left, atol=5e-6)    # the wheels' x differ by their fore-aft play
    assert run.vehicle["wheel_in_contact"].min() == 1.0


def test_the_bounce_sweep_heaves_without_roll_and_the_roll_sweep_rolls_without_heave(bounce, roll):
    late_b, late_r = bounce.t > 1.5, roll.t > 1.5
    heave_b, heave_r = np.ptp(bounce.hull_position[late_b, 2]), np.ptp(roll.hull_position[late_r, 2])
    roll_b, roll_r = np.ptp(_roll_angle(bounce)[late_b]), np.ptp(_roll_angle(roll)[late_r])
    print(f"heave p2p {heave_b:.3e} / {heave_r:.3e} m, roll p2p {roll_b:.3e} / {roll_r:.3e} rad")
    assert heave_b > 4e-3 and roll_r > 4e-3       # the 6 mm input (5 mrad of roll over the 1.2 m track)
    assert roll_b < 1e-9 and heave_r < 0.1 * heave_b
    speed = bounce.hull_velocity[:, 0]
    assert np.min(speed) > 0.99 * speed[0]          # nothing drives the wheels: the road costs < 1 % of the speed
