"""The egress paper's three dry-ramp climbs (section 5) through the in-process lockstep.

The Table 1 vehicle starts at 5 mph on flat ground, front wheels 1 m before the ramp foot, water off.
Expected from the physics: 25 deg climbed; 35 deg not climbed; 25 deg with half torque not climbed
(half the tractive effort is below m g sin 25 deg). Each run stops as soon as its outcome is decided.
The recorded telemetry shows why (docs/vehicle.md): the 25 deg climb is torque-limited at small slip,
and the 35 deg climb ends in an airborne hop at the ramp foot.
"""

from __future__ import annotations

import numpy as np
import pytest

from egress_msgs_py import telemetry as tm
from egress_msgs_py import topics
from egress_msgs_py.frames import pitch_of
from egress_supervisor import bag, launch

MPH = 0.44704
WHEELBASE = 4.8                 # core layout: axles at x = +-2.4, +-0.8 m


def _run(scenarios, tmp_path_factory, name: str, **kwargs):
    prep = launch.prepare(scenarios / f"{name}.yaml", tmp_path_factory.mktemp(name), **kwargs)
    summary = launch.run(prep, in_process=True)
    assert summary["status"] == "succeeded", summary["reason"]
    return prep, summary


@pytest.fixture(scope="module")
def climb_25(scenarios, tmp_path_factory):
    return _run(scenarios, tmp_path_factory, "dry_ramp_25deg")


@pytest.fixture(scope="module")
def half_torque_25(scenarios, tmp_path_factory):
    return _run(scenarios, tmp_path_factory, "dry_ramp_25deg_half_torque")


@pytest.fixture(scope="module")
def climb_35(scenarios, tmp_path_factory):
    return _run(scenarios, tmp_path_factory, "dry_ramp_35deg")


def test_25deg_is_climbed(climb_25):
    prep, summary = climb_25
    out = summary["outcome"]
    assert summary["reason"] == "outcome decided"
    assert out["climbed"] is True and out["decided"] is True
    # Every wheel past the inflection point: the front axle is a wheelbase beyond it.
    assert out["max_extent_m"] >= out["slope_length_m"] + 0.95 * WHEELBASE
    # The full tractive effort exceeds m g sin 25 deg: the vehicle never drops below its 5 mph start,
    # so it covers the rear axle's way to the inflection point faster than at 5 mph.
    assert out["min_speed_mps"] == pytest.approx(5 * MPH, rel=1e-6)
    rear_way = prep.params["substrate.height_m"] / np.tan(np.radians(25.0)) - (-3.4 - 2.4)
    assert out["time_s"] < rear_way / (5 * MPH)
    # The limit slip rule caps the slip of the loaded wheels at the target; the peak is the rear axle
    # touching down on the top at the locked group's spin, set in the air by the loaded front axles
    # (test_25deg_climb_is_torque_limited).
    target = prep.params["powertrain.target_slip"]
    assert target < out["peak_wheel_slip"] < target + 0.1


def test_25deg_with_half_torque_is_not_climbed(half_torque_25, climb_25):
    _, summary = half_torque_25
    out = summary["outcome"]
    assert summary["reason"] == "outcome decided"
    assert out["climbed"] is False and out["decided"] is True
    assert out["min_speed_mps"] < -0.1                          # it stopped and rolls back
    # It gets its front axle onto the ramp on momentum, never its rear axle over the top.
    assert 0.5 * out["slope_length_m"] < out["max_extent_m"] < out["slope_length_m"] + 0.5 * WHEELBASE
    assert out["max_extent_m"] < climb_25[1]["outcome"]["max_extent_m"] - WHEELBASE / 2
    assert out["peak_wheel_slip"] < 0.25                        # torque-limited, not adhesion-limited
    assert out["time_s"] > climb_25[1]["outcome"]["time_s"]


def test_35deg_is_not_climbed(climb_35, climb_25):
    _, summary = climb_35
    out = summary["outcome"]
    assert summary["reason"] == "outcome decided"
    assert out["climbed"] is False and out["decided"] is True
    # The same 7.10 m plate as at 25 deg: the front axle stops short of the inflection point, then the
    # vehicle slides back (the powered 33 deg slope of test_dry_dynamics slides back too).
    assert out["slope_length_m"] == pytest.approx(climb_25[1]["outcome"]["slope_length_m"], rel=1e-4)
    assert 0.5 * out["slope_length_m"] < out["max_extent_m"] < out["slope_length_m"]
    assert out["min_speed_mps"] < -0.1
    assert out["peak_wheel_slip"] > 0.5     # wheels spinning up without load in the hop (test_35deg_hop...)


def _recorded(prep):
    """Body states, vehicle loads and telemetry of a run, and the evaluator's time of each step (its end)."""
    states = bag.payloads(prep.bag_dir, topics.BODY_STATES)
    loads = bag.payloads(prep.bag_dir, topics.VEHICLE_LOADS)
    tel = bag.payloads(prep.bag_dir, topics.VEHICLE_TELEMETRY)
    t = np.array([s.stamp_ns for s in states]) * 1e-9 + prep.params["sim.dt_s"]
    return states, loads, tel, t


@pytest.mark.parametrize("run", ["climb_25", "climb_35", "half_torque_25"])
def test_phase_times_are_those_of_the_recorded_run(run, request):
    """Each phase time against the recorded bag: a tyre bears on the ramp plate where the vehicle node's
    contact normal leans back (the plate's normal blends in at the foot, the ground's is vertical);
    wheel centres and hull speed from the body states. No water: no propeller or water phase."""
    prep, summary = request.getfixturevalue(run)
    out, p = summary["outcome"], prep.params
    states, loads, _, t = _recorded(prep)
    leans = np.array([f.wheel_contact_normal[:, 0] for f in loads]) < 0.0
    assert leans.any(axis=0).all()
    first_on_plate = t[leans.argmax(axis=0)]
    assert out["wheel_contact_at_s"] == pytest.approx(first_on_plate.min(), abs=1e-9)
    assert out["all_wheels_on_ramp_at_s"] == pytest.approx(first_on_plate.max(), abs=1e-9)
    # The front tyres touch the slope from 0.29 m before the foot, 1.0 m ahead of them at 5 mph or more.
    assert 0.1 < out["wheel_contact_at_s"] < 1.0 / (5 * MPH)

    inflection_x = p["substrate.foot_x_m"] + p["substrate.height_m"] / np.tan(np.radians(p["substrate.angle_deg"]))
    wheel_x = np.array([s.wheel_position[:, 0] for s in states])
    speed = np.array([s.hull_velocity[0] for s in states])
    front = np.isclose(p["vehicle.wheel_x_m"], max(p["vehicle.wheel_x_m"]))
    past = (wheel_x[:, front] > inflection_x).all(axis=1)
    paper = past & (speed >= p["outcome.significant_speed_mps"])
    for name, reached in (("front_wheels_past_inflection", past), ("paper_criterion", paper)):
        expected = t[reached.argmax()] if reached.any() else None
        assert out[f"{name}_at_s"] == pytest.approx(expected, abs=1e-9), name
    k = int(wheel_x.max(axis=1).argmax())
    assert out["max_extent_at_s"] == pytest.approx(t[k], abs=1e-9) and out["speed_at_max_extent_mps"] == speed[k]
    assert out["propellers_off_at_s"] is None and out["out_of_water_at_s"] is None and out["was_in_water"] is False

    if out["climbed"]:
        assert out["phase"] == "climbed" and out["all_wheels_past_inflection_at_s"] == out["time_s"]
        assert out["paper_criterion_at_s"] < out["all_wheels_past_inflection_at_s"]
    else:
        # Figs. 13-14: the greatest extent comes with (about) zero speed, just before the slide back.
        assert out["phase"] == "sliding back" and out["all_wheels_past_inflection_at_s"] is None
        assert abs(out["speed_at_max_extent_mps"]) <= 2 * p["outcome.slide_back_speed_mps"]


def test_half_torque_meets_the_papers_criterion_without_climbing(half_torque_25):
    """The front axle crosses the inflection point at about 1.2 m/s (the paper's criterion), stops 0.75 m
    onto the top and rolls back: the two criteria part here."""
    prep, summary = half_torque_25
    out = summary["outcome"]
    assert out["paper_criterion_at_s"] is not None and out["decided"] and not out["climbed"]
    states, _, _, t = _recorded(prep)
    crossing = next(s for s, ts in zip(states, t) if ts >= out["paper_criterion_at_s"])
    assert crossing.hull_velocity[0] == pytest.approx(1.2, abs=0.2)


def _peak_loaded_slip(slip, normal):
    """(step, wheel) of the largest |slip| of a wheel bearing load, the outcome's peak_wheel_slip."""
    k, wheel = np.unravel_index(np.where(normal > 0.0, np.abs(slip), -1.0).argmax(), slip.shape)
    return int(k), int(wheel)


def test_25deg_climb_is_torque_limited(climb_25):
    """On the ramp, wherever the tyres carry at least half the weight, the wheels take the whole available
    torque (sum T_P = T_AP: the torque limit binds, not the target-slip cap) at small slip: the loaded
    tyres work near their critical slip (0.016), far below the target 0.25 and the slip of the adhesion
    peak (0.155). Measured: 98 % of those steps, median slip 0.020."""
    prep, _ = climb_25
    weight = 30000.0 * prep.params["sim.gravity_mps2"]
    _, _, tel, t = _recorded(prep)
    on_ramp = t >= climb_25[1]["outcome"]["wheel_contact_at_s"]
    normal = np.array([c.values[tm.NORMAL_FORCE] for c in tel])
    carried = on_ramp & (normal.sum(axis=1) >= 0.5 * weight)
    applied = np.array([c.values[tm.POWERTRAIN_TORQUE].sum() for c in tel])
    available = np.array([c.values[tm.AVAILABLE_TORQUE][0] for c in tel])
    assert np.mean(np.isclose(applied, available, rtol=1e-6)[carried]) > 0.9
    slip = np.array([c.values[tm.SLIP] for c in tel])
    assert 0.01 < np.median(slip[carried[:, None] & (normal > 0.1 * weight / 8)]) < 0.05
    k, wheel = _peak_loaded_slip(slip, normal)
    assert slip[k, wheel] == pytest.approx(climb_25[1]["outcome"]["peak_wheel_slip"])
    assert wheel >= 6 and normal[k - 1, wheel] == 0.0               # the rear axle, the step it lands
    target = prep.params["powertrain.target_slip"]
    assert np.abs(slip[k - 1][normal[k - 1] > 0.0]).max() == pytest.approx(target, abs=1e-6)  # the cap held


def test_35deg_hop_at_the_ramp_foot_ends_the_climb(climb_35):
    """When the rear axles meet the slope the hull pitches past 45 deg bow up and all eight tyres leave
    the ramp (measured: 50.1 deg, 0.25 s); the vehicle lands still moving forward (1.5 m/s) and stops
    soon after (measured: 0.46 s): the landing, not the tyres' adhesion, ends the climb. The peak slip
    is a wheel just landed, still turning at the rate the group kept in the air while the hull slowed."""
    prep, summary = climb_35
    states, _, tel, t = _recorded(prep)
    normal = np.array([c.values[tm.NORMAL_FORCE] for c in tel])
    airborne = (normal <= 0.0).all(axis=1)
    assert airborne.sum() * prep.params["sim.dt_s"] > 0.1
    pitch = np.degrees(pitch_of(np.array([s.hull_quaternion for s in states])))
    assert pitch.min() < -45.0
    speed = np.array([s.hull_velocity[0] for s in states])
    landing = int(np.flatnonzero(airborne)[-1]) + 1
    assert speed[landing] > 1.0
    assert speed[landing:].min() <= 0.0 and t[landing + int(np.argmax(speed[landing:] <= 0.0))] - t[landing] < 0.6
    slip = np.array([c.values[tm.SLIP] for c in tel])
    k, wheel = _peak_loaded_slip(slip, normal)
    assert abs(slip[k, wheel]) == pytest.approx(summary["outcome"]["peak_wheel_slip"])
    # a wheel of the landing axle, still at the spin the group kept in the air while the hull slowed
    assert 0 < (k - int(np.flatnonzero(airborne)[-1])) * prep.params["sim.dt_s"] < 0.2
