"""Outcome evaluators: the ramp climb's bookkeeping."""

from __future__ import annotations

import numpy as np
import pytest

from egress_msgs_py import telemetry as tm
from egress_msgs_py.params import SCHEMA
from egress_msgs_py.payloads import BodyStates, Channels
from egress_supervisor import outcome


def test_ramp_climb_extent_slip_and_speed():
    p = SCHEMA.validate({"outcome.kind": "ramp_climb", "substrate.angle_deg": 25.0, "vehicle.wheel_x_m": [2.4, -2.4],
                         "vehicle.wheel_y_m": [0.0, 0.0], "vehicle.wheel_z_m": [-1.1808, -1.1808]})
    ev = outcome.make(p)
    ramp = ev.ramp
    x_on_slope = ramp.foot_x + 0.5 * (ramp.inflection_x - ramp.foot_x)
    states = BodyStates(stamp_ns=0, step=0, hull_velocity=np.array([1.0, 0.0, 0.0]),
                        wheel_position=np.array([[x_on_slope, 0.0, 0.0], [ramp.foot_x - 2.0, 0.0, 0.0]]))
    tel = Channels(stamp_ns=0, step=0, values={tm.SLIP: np.array([0.2, -0.3]), tm.NORMAL_FORCE: np.full(2, 1e4)})
    assert not ev.update(0.002, states, tel, None)
    out = ev.result()
    assert out["max_extent_m"] == (x_on_slope - ramp.foot_x) / np.cos(ramp.angle_rad)
    assert out["peak_wheel_slip"] == 0.3 and out["min_speed_mps"] == 1.0
    assert out["slope_length_m"] == ramp.height / np.sin(ramp.angle_rad)
    past = BodyStates(stamp_ns=0, step=1, hull_velocity=np.array([0.5, 0.0, 0.0]),
                      wheel_position=np.full((2, 3), ramp.inflection_x + 1.0))
    airborne = Channels(stamp_ns=0, step=1, values={tm.SLIP: np.array([0.9, 0.1]), tm.NORMAL_FORCE: np.array([0.0, 1e4])})
    assert ev.update(0.004, past, airborne, None) and ev.result()["climbed"]
    assert ev.result()["peak_wheel_slip"] == 0.3  # the wheel in the air does not count


# ---------------------------------------------------------------- ramp-climb phases on synthetic egresses
DT = 0.01
R_W = 0.672
PRESS = 0.05                   # how far each synthetic tyre presses into the profile where it bears on it
WET = {"outcome.kind": "ramp_climb", "substrate.angle_deg": 25.0, "substrate.foot_z_m": -3.5,
       "substrate.height_m": 4.5, "substrate.ground_before_foot": False}      # swim_to_ramp_25deg's ramp
DRY = {"outcome.kind": "ramp_climb", "substrate.angle_deg": 25.0}              # dry_ramp_25deg's ramp
AFLOAT_Z = -1.5                # wheel centres of the swimming vehicle (its tyre bottoms 2.17 m deep)


class Egress:
    """A rigid, level vehicle (the default eight wheels) driven through the evaluator along a hull-x path.

    Each wheel centre rides PRESS into the ramp profile (z_profile + R_w - PRESS) where that is above
    ``afloat_z`` (swimming), and bears on it (normal force) exactly there; the hull CG is 1 m above the
    mean wheel height. Water: still, the free surface at z = 0 over every wheel, or NaN (no water).
    """

    def __init__(self, params: dict, water: bool, afloat_z: float = AFLOAT_Z):
        self.p = SCHEMA.validate(params)
        self.ev = outcome.make(self.p)
        self.water, self.afloat_z = water, afloat_z
        self.wheel_x = np.array(self.p["vehicle.wheel_x_m"])
        self.phases: list[tuple[float, str]] = []

    def step(self, t: float, hull_x: float, speed: float, props_on: bool = False) -> bool:
        x = hull_x + self.wheel_x
        on_profile = self.ev.ramp.surface_z(x) + R_W - PRESS
        z = np.maximum(on_profile, self.afloat_z) if self.water else on_profile
        bearing = z == on_profile
        n = x.size
        states = BodyStates(
            stamp_ns=0, step=0, hull_position=np.array([hull_x, 0.0, z.mean() + 1.0]),
            hull_velocity=np.array([speed, 0.0, 0.0]), wheel_position=np.column_stack([x, np.zeros(n), z]),
            wheel_velocity=np.tile([speed, 0.0, 0.0], (n, 1)),
            wheel_free_surface_z=np.zeros(n) if self.water else np.full(n, np.nan))
        tel = Channels(stamp_ns=0, step=0, values={tm.NORMAL_FORCE: np.where(bearing, 3.0e4, 0.0),
                                                   tm.PROP_ON: np.full(2, float(props_on))})
        decided = self.ev.update(t, states, tel, None)
        if not self.phases or self.phases[-1][1] != self.ev.phase():
            self.phases.append((t, self.ev.phase()))
        return decided

    def drive(self, x0: float, speed_of, t_end: float, props_on=lambda t, x: False) -> dict:
        """Drive from hull x0 with speed_of(t) (explicit Euler, DT) until decided or t_end; the outcome."""
        x, t = x0, 0.0
        while t < t_end:
            v = speed_of(t)
            if self.step(t, x, v, props_on(t, x)):
                break
            x, t = x + v * DT, t + DT
        return self.ev.result()


def _inflection_x():
    return 4.5 / np.tan(np.radians(25.0))   # the wet ramp: foot at x = 0, rise 4.5 m


def test_wet_egress_phases_by_hand():
    """At 1 m/s the times are the hull x of each event (hand geometry, wheel axles at +-2.4, +-0.8 m)
    plus 5 m (the start), found to within a step.

    Contact: the plate reaches a swimming wheel (centre z -1.5) where z_profile = -1.5 - R_w + PRESS,
    x_c = (3.5 - 2.122) / tan 25 = 2.955 m: front axle there at hull x 0.555, rear axle at 5.355.
    Inflection point x_i = 4.5 / tan 25 = 9.650: front axle at hull x 7.250, rear at 12.050 (climbed).
    Out of the water: the rear tyres' bottoms (the lowest of the wheels; the level hull's keel is
    1.1 m below a CG that is 1 m above the mean wheel centre, higher still) clear z = 0 where the
    profile is at PRESS: x = 3.55 / tan 25 = 7.613, hull x 10.013. The propellers run (with a pause
    while still swimming, the on/off control around 5 mph) until the hull is at x = 9.
    """
    eg = Egress(WET, water=True)
    out = eg.drive(-5.0, lambda t: 1.0, 30.0, props_on=lambda t, x: not (1.0 < t < 2.0) and x < 9.0)
    x_c, x_i = (3.5 - (R_W - PRESS - AFLOAT_Z)) / np.tan(np.radians(25.0)), _inflection_x()
    expected = {"wheel_contact": x_c - 2.4, "all_wheels_on_ramp": x_c + 2.4,
                "front_wheels_past_inflection": x_i - 2.4, "paper_criterion": x_i - 2.4,
                "all_wheels_past_inflection": x_i + 2.4, "out_of_water": (3.5 + PRESS) / np.tan(np.radians(25.0)) + 2.4,
                "propellers_off": 9.0}
    for name, hull_x in expected.items():
        assert out[f"{name}_at_s"] == pytest.approx(hull_x + 5.0, abs=1.01 * DT), name
    assert out["climbed"] and out["decided"] and out["was_in_water"] and out["phase"] == "climbed"
    assert out["time_s"] == out["all_wheels_past_inflection_at_s"]
    assert out["speed_at_max_extent_mps"] == 1.0 and out["max_extent_at_s"] == out["time_s"]
    # The phases in the order the vehicle went through them, each from the time above.
    assert [name for _, name in eg.phases] == ["swimming", "wheels bearing", "climbing", "past inflection",
                                              "out of the water", "climbed"]
    starts = dict((name, t) for t, name in eg.phases)
    assert starts["climbing"] == pytest.approx(out["all_wheels_on_ramp_at_s"], abs=1e-9)
    assert starts["out of the water"] == pytest.approx(out["out_of_water_at_s"], abs=1e-9)


def test_in_water_from_the_wheel_circles_and_the_hull_profile():
    """Wheels (level, at z = 1 m: bottoms 0.328 m up) clear a free surface of 0.1 m at the rear axle,
    0.3 m at the second, 0 further forward. The hull pitched 25 deg bow up has its lowest point at the
    stern end of the keel (-2.4, -1.1) in the hull frame: world x_c - 2.4 cos 25 + 1.1 sin 25 =
    x_c - 1.7103, z_c - 2.4 sin 25 - 1.1 cos 25 = z_c - 2.0112, where the surface interpolated between
    the rear (-2.4 m) and second (-0.8 m) axles is 0.1 + 0.2 (2.4 - 1.7103) / 1.6 = 0.1862 m."""
    p = SCHEMA.validate(WET)
    ev = outcome.make(p)
    wheel_x = np.array(p["vehicle.wheel_x_m"])
    n = wheel_x.size
    th = np.radians(25.0)

    def states(hull_z, wheel_z=1.0, pitch=-th):
        return BodyStates(stamp_ns=0, step=0, hull_position=np.array([0.0, 0.0, hull_z]),
                          hull_quaternion=np.array([np.cos(pitch / 2), 0.0, np.sin(pitch / 2), 0.0]),
                          wheel_position=np.column_stack([wheel_x, np.zeros(n), np.full(n, wheel_z)]),
                          wheel_free_surface_z=np.select([wheel_x < -2.0, wheel_x < 0.0], [0.1, 0.3], 0.0))

    low = 2.4 * np.sin(th) + 1.1 * np.cos(th)
    eta = 0.1 + 0.2 * (2.4 - (2.4 * np.cos(th) - 1.1 * np.sin(th))) / 1.6
    assert ev.in_water(states(eta + low + 1e-3)) is False
    assert ev.in_water(states(eta + low - 1e-3)) is True
    assert ev.in_water(states(10.0, wheel_z=0.3 + R_W - 1e-3)) is True      # a wheel circle dips into 0.3 m
    dry = states(10.0)
    dry.wheel_free_surface_z = np.full(n, np.nan)
    assert ev.in_water(dry) is None


def test_slow_crest_meets_neither_criterion_and_the_turning_point_is_the_greatest_extent():
    """Decelerating uniformly from 1 m/s the front axle crosses the inflection point at 0.3 m/s (below
    the significant 0.447 m/s), stops and slides back: past inflection, no criterion met, failed."""
    x_i = _inflection_x()
    x0 = x_i - 2.4 - 3.0                     # front axle 3 m before the inflection point at 1 m/s
    a = (1.0 - 0.3**2) / (2 * 3.0)           # v = 0.3 m/s there
    eg = Egress(WET, water=True, afloat_z=-3.0)   # already on the ramp (all wheels bear from the start)
    out = eg.drive(x0, lambda t: 1.0 - a * t, 30.0)
    assert out["front_wheels_past_inflection_at_s"] == pytest.approx((1.0 - 0.3) / a, abs=1.01 * DT)
    assert out["paper_criterion_at_s"] is None and out["all_wheels_past_inflection_at_s"] is None
    assert out["decided"] and not out["climbed"] and out["phase"] == "sliding back"
    assert out["max_extent_at_s"] == pytest.approx(1.0 / a, abs=1.01 * DT)
    assert abs(out["speed_at_max_extent_mps"]) <= a * DT
    # Along the top past the slope's 10.648 m, v^2 / (2 a) to the stop; the Euler path runs ahead of the
    # exact one by up to v0 dt / 2 = 5 mm.
    assert out["max_extent_m"] == pytest.approx(4.5 / np.sin(np.radians(25.0)) + 0.3**2 / (2 * a), abs=DT)
    assert out["all_wheels_on_ramp_at_s"] == 0.0 and out["wheel_contact_at_s"] == 0.0


def test_paper_criterion_without_a_climb():
    """From 1 m/s 0.5 m before the inflection point, stopping 1 m past it (a = 1/3 m/s^2: crossing at
    0.82 m/s) and sliding back: the paper's criterion is met (front wheels cleared the inflection point
    with significant speed), the all-wheels one is not."""
    x_i = _inflection_x()
    x0 = x_i - 2.4 - 0.5
    a = 1.0 / (2 * 1.5)
    eg = Egress(WET, water=True, afloat_z=-3.0)
    out = eg.drive(x0, lambda t: 1.0 - a * t, 30.0)
    assert out["paper_criterion_at_s"] == out["front_wheels_past_inflection_at_s"] is not None
    assert out["all_wheels_past_inflection_at_s"] is None and not out["climbed"] and out["decided"]


def test_dry_run_reports_no_water_phases_and_counts_only_the_ramp_plate():
    """Dry (no water, propellers never on): the ground carries every wheel from the start, but contact
    with the ramp begins where the slope line through the foot comes within R_w of a front wheel
    centre at height h = R_w - PRESS: x = (h cos 25 - R_w) / sin 25 = -0.256 m (before the foot)."""
    eg = Egress(DRY, water=False)
    out = eg.drive(-5.0, lambda t: 2.0, 30.0)
    th = np.radians(25.0)
    x_touch = ((R_W - PRESS) * np.cos(th) - R_W) / np.sin(th)
    assert out["wheel_contact_at_s"] == pytest.approx((x_touch - 2.4 + 5.0) / 2.0, abs=1.01 * DT)
    assert out["all_wheels_on_ramp_at_s"] == pytest.approx((x_touch + 2.4 + 5.0) / 2.0, abs=1.01 * DT)
    assert out["propellers_off_at_s"] is None and out["out_of_water_at_s"] is None and not out["was_in_water"]
    assert out["climbed"] and [name for _, name in eg.phases][0] == "approaching"
