"""The handling pieces against hand calculations: the Magic Formula at known slip, the Ackermann angles, the
slip angle of a known velocity, the friction ellipse, the speed loop, the moments the tyre forces put on the
hull, and the yaw balance of the 6DOF body (the ride paper's Eq. 10, not its Eq. 3 as printed)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from egress_flow.rigid_body import Loads, VehicleBodies
from egress_msgs_py.params import SCHEMA
from egress_vehicle.driver import PurePursuit, StepSteer
from egress_vehicle.lateral_tire import MagicFormula, friction_ellipse, slip_angles, wheel_axes
from egress_vehicle.speed_control import SpeedControl, SpeedController
from egress_vehicle.steering import ackermann_angles

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"
MF = MagicFormula(tuple(SCHEMA["handling.tire_mf_coefficients"].default))
Z = np.array([0.0, 0.0, 1.0])


def test_magic_formula_at_known_slip_by_hand():
    """F_z = 2 kN, α = 2°: D = -22.1·4 + 1011·2 = 1933.6 N, BCD = 1078 sin(1.82 atan(0.416)) N/deg,
    B = BCD / (1.3 D), E = 0.707 - 0.354·2 = -0.001, F_y = -D sin(1.3 atan(2B - E (2B - atan 2B)))."""
    bcd = 1078.0 * math.sin(1.82 * math.atan(0.208 * 2.0))
    b = bcd / (1.3 * 1933.6)
    e = -0.001
    x = 2.0 * b
    hand = -1933.6 * math.sin(1.3 * math.atan(x - e * (x - math.atan(x))))
    assert bcd == pytest.approx(708.8, abs=0.1)
    assert MF.lateral_force(np.radians(2.0), 2000.0) == pytest.approx(hand, rel=1e-12)
    assert hand == pytest.approx(-1197.06, abs=0.01)
    assert MF.peak(2000.0) == pytest.approx(1933.6, rel=1e-12)


def test_magic_formula_slope_saturation_and_symmetry():
    fz = 1349.0
    alpha = np.radians(np.linspace(-25.0, 25.0, 2001))
    fy = MF.lateral_force(alpha, fz)
    np.testing.assert_allclose(fy, -fy[::-1], atol=1e-9)                       # odd in α: a symmetric tyre
    assert np.max(np.abs(fy)) == pytest.approx(MF.peak(fz), rel=1e-4)          # saturates at D
    h = 1e-6
    slope = -(MF.lateral_force(h, fz) - MF.lateral_force(-h, fz)) / (2 * h)
    assert slope == pytest.approx(MF.cornering_stiffness(fz), rel=1e-8)        # BCD at α = 0
    assert MF.cornering_stiffness(fz) / fz == pytest.approx(21.9, abs=0.1)     # per radian of the load
    assert MF.lateral_force(0.1, 0.0) == 0.0 and MF.lateral_force(0.1, -5.0) == 0.0


def test_ackermann_angles_by_hand():
    """L = 1.6 m, track 1.2 m, δ = 10°: the turn centre lies L / tan δ = 9.0741 m to the left of the rear
    axle's centre; the inner front wheel steers atan(1.6 / 8.4741) = 10.692°, the outer atan(1.6 / 9.6741) =
    9.391°; cot δ_o - cot δ_i = t / L; the rear wheels do not steer."""
    x, y = np.array([0.7, 0.7, -0.9, -0.9]), np.array([0.6, -0.6, 0.6, -0.6])
    d = ackermann_angles(np.radians(10.0), x, y)
    np.testing.assert_allclose(np.degrees(d), [10.692, 9.391, 0.0, 0.0], atol=1e-3)
    assert 1 / np.tan(d[1]) - 1 / np.tan(d[0]) == pytest.approx(1.2 / 1.6, rel=1e-12)
    np.testing.assert_allclose(ackermann_angles(0.0, x, y), 0.0)
    np.testing.assert_allclose(ackermann_angles(np.radians(-10.0), x, y), -d[[1, 0, 2, 3]], atol=1e-15)


def test_slip_angle_of_a_known_velocity():
    """A wheel moving at (10, 1, 0) m/s: α = atan(0.1) = 5.711° straight ahead, 0 steered 5.711° to the left,
    the same α on a hull yawed 90° moving at (-1, 10, 0); v_min bounds it at a standstill."""
    v = np.array([[10.0, 1.0, 0.0]])
    for steer, expected in ((0.0, np.arctan(0.1)), (np.arctan(0.1), 0.0)):
        t, lat = wheel_axes(np.eye(3), np.array([steer]), Z[None])
        assert slip_angles(v, t, lat, 1.0)[0] == pytest.approx(expected, abs=1e-15)
    yawed = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    t, lat = wheel_axes(yawed, np.zeros(1), Z[None])
    np.testing.assert_allclose(t[0], [0.0, 1.0, 0.0], atol=1e-15)
    assert slip_angles(np.array([[-1.0, 10.0, 0.0]]), t, lat, 1.0)[0] == pytest.approx(np.arctan(0.1), abs=1e-15)
    t, lat = wheel_axes(np.eye(3), np.zeros(1), Z[None])
    assert slip_angles(np.array([[0.0, 0.5, 0.0]]), t, lat, 1.0)[0] == pytest.approx(np.arctan(0.5))


def test_friction_ellipse():
    fx, fy = friction_ellipse(np.array([1000.0, 1000.0, 1000.0]), np.array([600.0, -2000.0, 50.0]),
                              np.array([1000.0, 1000.0, 0.0]))
    np.testing.assert_allclose(fx, [600.0, -1000.0, 0.0])
    np.testing.assert_allclose(fy, [800.0, 0.0, 1000.0])


def test_speed_loop_by_hand_and_against_a_constant_drag():
    c = SpeedControl(target_mps=20.0, mass_kg=500.0, time_constant_s=1.0, integral_time_s=4.0)
    loop = SpeedController(c)
    assert loop.force(19.0, 0.002) == pytest.approx(500.0)                     # m / τ · e
    assert loop.force(19.0, 0.002) == pytest.approx(500.0 * (1 + 0.002 / 4.0))  # the integral of one step
    loop, v, dt = SpeedController(c), 20.0, 0.002
    for _ in range(int(60 / dt)):                                              # m dv/dt = F - 300 N
        v += (loop.force(v, dt) - 300.0) / 500.0 * dt
    assert v == pytest.approx(20.0, abs=1e-4)                                  # no steady error
    assert loop.integral / 4.0 * 500.0 == pytest.approx(300.0, rel=1e-3)


def test_step_steer_and_pure_pursuit():
    step = StepSteer(0.02, 1.0, 0.1)
    assert [step.steer(t, None, 0.0, 0.0) for t in (0.9, 1.05, 2.0)] == pytest.approx([0.0, 0.01, 0.02])
    # On a straight path 1 m to the left, the goal 10 m ahead from the rear axle: δ = atan(2 L sin η / l_d).
    pp = PurePursuit(np.array([[-100.0, 1.0], [100.0, 1.0]]), 1.6, -0.9, 0.5, 3.0, 0.0, np.radians(30))
    delta = pp.steer(0.0, np.array([0.9, 0.0]), 0.0, 20.0)
    l_d = math.hypot(10.0, 1.0)
    assert delta == pytest.approx(math.atan(2 * 1.6 * (1.0 / l_d) / l_d), rel=1e-3)
    lagged = PurePursuit(np.array([[-100.0, 1.0], [100.0, 1.0]]), 1.6, -0.9, 0.5, 3.0, 0.25, np.radians(30))
    assert lagged.steer(0.0, np.array([-4.1, 0.0]), 0.0, 20.0) == pytest.approx(delta, rel=1e-9)  # 5 m behind
    # On a circle of radius R the pursuit's angle is the kinematic L / R.
    from egress_msgs_py.handling_course import circle_waypoints
    pp = PurePursuit(circle_waypoints(40.0, (0.0, 40.0), -np.pi / 2), 1.6, -0.9, 0.2, 3.0, 0.0, np.radians(30))
    assert pp.steer(0.0, np.array([0.9, 0.0]), 0.0, 20.0) == pytest.approx(math.atan(1.6 / 40.0), rel=2e-3)
    assert pp.closed
    pp.index = len(pp.s) - 3                                                # just before the start, once round:
    assert pp.steer(0.0, np.array([0.9, 0.0]), 0.0, 20.0) == pytest.approx(math.atan(1.6 / 40.0), rel=2e-3)
    assert pp.index == 0                                                    # the search and the goal wrap round


def test_tyre_forces_put_the_overturning_moment_and_the_drive_reaction_on_the_hull(flat_linear):
    """Level hull, lateral force F_y and drive force F_x at each footprint r = R - d below the wheel centre:
    the torque on the hull is Σ r F_y about x (left side up for forces to the left) and -Σ r F_x about y."""
    vehicle, states = flat_linear
    states.hull_angular_velocity[:] = 0.0
    states.wheel_velocity[:, 1] = -0.3                                         # every wheel slides to the right
    loads, tel = vehicle.step(states, 0.002)
    r = vehicle.radius - tel["tire_deflection_m"]
    fy, fx = tel["wheel_lateral_force_N"], tel["wheel_tractive_force_N"]
    assert np.all(fy > 100.0)
    np.testing.assert_allclose(loads.hull_torque[:2], [np.sum(r * fy), -np.sum(r * fx)], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(loads.wheel_force[:, 1], fy, rtol=1e-12)       # level: the lateral axis is world y


@pytest.fixture
def flat_linear():
    from egress_flow.rigid_body import BodiesConfig
    from egress_msgs_py.params import read_scenario
    from egress_vehicle.linear_vehicle import LinearConfig, LinearVehicle

    raw = read_scenario(SCENARIOS / "ride_bounce_sweep.yaml")
    raw.update({"substrate.road.kind": "flat", "handling.enabled": True, "handling.driver": "step",
                "handling.target_speed_mps": 25.0,
                "init.hull_pitch_deg": 0.0, "init.hull_position_m": [0.0, 0.0, 0.5928]})   # level, every tyre pressed
    p = SCHEMA.validate(raw)
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(p))
    return LinearVehicle(LinearConfig.from_params(p)), bodies.body_states(0, 0)


def test_the_yaw_balance_is_eq_10_not_eq_3_as_printed():
    """From rest, with lateral forces F_y and vertical loads F_z at the wheel centres: the yaw acceleration is
    the ride paper's Eq. 10, I_zz ψ̈ = L_f (F_y,fl + F_y,fr) - L_r (F_y,rl + F_y,rr) about the CG of the whole
    vehicle, with the vertical loads out of it; its Eq. 3 as printed, L_f (F_y,fl - F_z,fr) - L_r (F_u,rl +
    F_y,rr), would put the front right wheel's 1.35 kN load into the yaw balance (docs/errata.md). The wheels'
    fore-aft travel is held by a spring stiff enough over the step to make the vehicle one rigid body."""
    x, y = np.array([0.7, 0.7, -0.9, -0.9]), np.array([0.6, -0.6, 0.6, -0.6])
    m_w, i_w = 25.0, np.array([0.6, 1.1, 0.6])
    bodies = VehicleBodies(400.0, [200.0, 1100.0, 1100.0], m_w, i_w, np.column_stack([x, y, np.full(4, -0.30)]),
                           gravity=(0.0, 0.0, 0.0))
    fy = np.array([600.0, 700.0, 100.0, 150.0])
    fz = np.array([1349.0, 1349.0, 1104.0, 1104.0])
    force = np.column_stack([np.zeros(4), fy, fz])
    travel_force = np.column_stack([np.zeros(4), -fz])                         # the springs hold the wheels' load
    h = 1e-3
    bodies.step(h, Loads(wheel_force=force, travel_force=travel_force,
                         travel_stiffness=np.tile([1e12, 1e12], (4, 1)), travel_damping=np.tile([2e3, 2e3], (4, 1))))
    yaw_acc = bodies.omega_world[2] / h
    m = 400.0 + 4 * m_w
    r = np.column_stack([x, y, np.full(4, -0.30)])
    cg = m_w * r.sum(axis=0) / m
    rel = r - cg
    i_sys = (np.diag([200.0, 1100.0, 1100.0]) + 400.0 * (cg @ cg * np.eye(3) - np.outer(cg, cg))
             + 4 * np.diag(i_w) + m_w * (np.sum(rel * rel) * np.eye(3) - rel.T @ rel))
    moment = np.cross(rel, force).sum(axis=0)
    l_f, l_r = 0.7 - cg[0], cg[0] + 0.9
    eq_10 = l_f * (fy[0] + fy[1]) - l_r * (fy[2] + fy[3])
    eq_3 = l_f * (fy[0] - fz[1]) - l_r * (fy[2] + fy[3])
    assert moment[2] == pytest.approx(eq_10, rel=1e-12)                      # the vertical loads are not in it
    assert yaw_acc == pytest.approx(np.linalg.solve(i_sys, moment)[2], rel=1e-3)
    assert yaw_acc == pytest.approx(eq_10 / i_sys[2, 2], rel=0.01)            # the roll-yaw product of inertia: 0.5 %
    assert eq_3 == pytest.approx(-759.3, abs=0.1)                             # the opposite sense: no emerging yaw gives it
    np.testing.assert_allclose(bodies.linear_momentum() / h, [0.0, fy.sum(), fz.sum()], rtol=1e-9, atol=1e-6)  # Eqs. 8-9


def test_handling_needs_the_linear_model_and_the_handling_outcome_needs_handling():
    from egress_msgs_py.params import ParameterError, read_scenario

    raw = read_scenario(SCENARIOS / "handling_dlc_70kmh.yaml")
    with pytest.raises(ParameterError, match="expected vehicle.model 'linear' and at least two axles"):
        SCHEMA.validate({**raw, "vehicle.model": "wong"})
    with pytest.raises(ParameterError, match="needs handling.enabled true"):
        SCHEMA.validate({**raw, "handling.enabled": False})


def test_the_view_shows_the_lateral_slip(flat_linear):
    from egress_vehicle import view

    vehicle, states = flat_linear
    states.wheel_velocity[:, 1] = -0.3
    _, tel = vehicle.step(states, 0.002)
    msgs = view.slips(states, tel)
    np.testing.assert_allclose([m.vector.y for m in msgs], np.tan(tel["wheel_slip_angle_rad"]), rtol=1e-12)
    assert all(m.vector.y < 0 for m in msgs)                                   # sliding to the right
