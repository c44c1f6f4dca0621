"""The geometry the Rerun recording draws: the hull's box, the substrate under each wheel track, the course."""

from pathlib import Path

import numpy as np
import pytest

from egress_msgs_py.params import SCHEMA, read_scenario
from egress_msgs_py.ramp_profile import RampProfile
from egress_supervisor import rerun_export

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"


def params(name: str) -> dict:
    return SCHEMA.validate(read_scenario(SCENARIOS / name))


def test_the_roll_sweep_is_drawn_under_each_track_in_anti_phase():
    p = params("ride_roll_sweep.yaml")
    start = p["substrate.road.start_x_m"]
    strips = rerun_export.substrate_strips(p, RampProfile.from_params(p), 0.0, start + 60.0)
    assert [float(s[0, 1]) for s in strips] == [-0.6, 0.6]  # one strip per wheel track, at its y
    right, left = strips
    on = right[:, 0] > start + 10.0
    amplitude = p["substrate.road.amplitude_m"]
    assert np.max(left[on, 2]) == pytest.approx(amplitude, rel=0.01)
    np.testing.assert_allclose(left[on, 2], -right[on, 2], atol=1e-12)  # anti-phase about the flat ground
    assert np.all(left[left[:, 0] < start, 2] == 0.0)
    assert np.max(np.diff(left[:, 0])) <= rerun_export.SUBSTRATE_SPACING_M + 1e-12


def test_the_ramp_is_drawn_under_the_egress_vehicle_and_its_hull_is_the_flows():
    p = params("egress_25deg.yaml")
    foot = p["substrate.foot_x_m"]
    (strip, *rest) = rerun_export.substrate_strips(p, RampProfile.from_params(p), foot - 5.0, foot + 20.0)
    assert len(rest) == 1  # the 8x8's left and right wheels
    top = p["substrate.foot_z_m"] + p["substrate.height_m"]
    assert strip[0, 2] == pytest.approx(p["substrate.foot_z_m"]) and strip[-1, 2] == pytest.approx(top)
    centre, half = rerun_export.hull_box(p)
    assert half == pytest.approx((p["hull.length_m"] / 2, p["hull.beam_m"] / 2, p["hull.depth_m"] / 2))
    assert centre[0] - half[0] == pytest.approx(p["hull.stern_x_m"]) and centre[2] - half[2] == pytest.approx(p["hull.keel_z_m"])
    assert rerun_export.course_geometry(p, RampProfile.from_params(p)) == (None, None)


def test_the_double_lane_change_is_drawn_with_its_cones_on_the_ground():
    p = params("handling_dlc_70kmh.yaml")
    path, cones = rerun_export.course_geometry(p, RampProfile.from_params(p))
    assert cones.shape == (50, 3) and np.all(cones[:, 2] == p["substrate.foot_z_m"])
    assert np.ptp(path[:, 1]) == pytest.approx(p["handling.course_offset_m"], abs=0.05)
    centre, half = rerun_export.hull_box(p)  # no water: the wheel layout's extent
    x = np.asarray(p["vehicle.wheel_x_m"])
    assert centre[0] + half[0] == pytest.approx(x.max() + p["vehicle.wheel_radius_m"])
    assert half[1] == pytest.approx(max(p["vehicle.wheel_y_m"]))
    step = params("handling_step_steer.yaml")
    assert rerun_export.course_geometry(step, RampProfile.from_params(step)) == (None, None)
