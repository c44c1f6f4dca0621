"""The water's flow window (flow.window_steps): the flow advances once per window, its loads are held."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from egress_flow.coupling import CouplingConfig, VehicleFlowCoupling
from egress_flow.rigid_body import BodiesConfig, VehicleBodies, quat_about_axis
from egress_msgs_py.params import SCHEMA, read_scenario

WINDOW = 3
SWIM = Path(__file__).resolve().parents[3] / "scenarios" / "swim_5mph.yaml"


@pytest.fixture(scope="module")
def afloat():
    values = read_scenario(SWIM)
    values.update({"flow.window_steps": WINDOW, "init.speed_mps": 0.0})
    p = SCHEMA.validate(values)
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(p))
    return p, bodies, VehicleFlowCoupling(CouplingConfig.from_params(p), bodies)


def test_the_flow_advances_once_per_window_and_its_hull_load_is_held(afloat):
    p, bodies, water = afloat
    dt = p["sim.dt_s"]
    on, rpm = np.ones(2), np.full(2, p["propeller.speed_rpm"])
    steps = [water.advance(bodies, on, rpm) for _ in range(2 * WINDOW)]
    assert [s.substeps > 0 for s in steps] == [True, False, False] * 2
    assert water.solver.time == pytest.approx(2 * WINDOW * dt, rel=1e-12)
    first, held = steps[0], steps[1:WINDOW]
    for s in held:
        assert s.step is first.step
        np.testing.assert_array_equal(s.hull_force, first.hull_force)
        np.testing.assert_array_equal(s.hull_torque, first.hull_torque)
    # The next window's load is the flow's new one.
    assert not np.array_equal(steps[WINDOW].hull_force, first.hull_force)
    assert first.hull_force[2] > 0.5 * 9.81 * p["vehicle.hull_mass_kg"]  # the pressure carries the hull
    # Each wheel's added mass is that of a circular cylinder, rho pi R^2 b, times its submerged fraction.
    wet = water.wheel_submerged_fraction(bodies)
    cylinder = p["flow.water.density"] * np.pi * p["vehicle.wheel_radius_m"] ** 2 * p["hull.wheel_width_m"]
    assert wet.min() > 0.5 and cylinder == pytest.approx(567.0, rel=0.01)
    np.testing.assert_allclose(steps[-1].wheel_added_mass, cylinder * wet, rtol=1e-12)


def test_held_thrust_follows_the_hull_and_the_reference_acceleration_is_the_windows(afloat):
    p, bodies, water = afloat
    on, rpm = np.ones(2), np.full(2, p["propeller.speed_rpm"])
    while water._steps % WINDOW:  # to the start of a window
        water.advance(bodies, on, rpm)
    u_start = bodies.u[0:6].copy()
    start = water.advance(bodies, on, rpm)
    thrust = np.linalg.norm(start.thrust_force)
    assert thrust > 1e3
    # Pitch the hull 5 deg bow up and speed it up by 0.1 m/s inside the window: the held thrust keeps its
    # magnitude and turns with the hull's x axis, and acts at the disc's new position.
    x, q, u = bodies.x.copy(), bodies.q.copy(), bodies.u.copy()
    bodies.q = quat_about_axis(np.array([0.0, 1.0, 0.0]), np.radians(-5.0))
    bodies.u = u.copy()
    bodies.u[0] += 0.1
    s = water.advance(bodies, on, rpm)
    assert np.linalg.norm(s.thrust_force) == pytest.approx(thrust, rel=1e-12)
    axis = bodies.rotation[:, 0]
    np.testing.assert_allclose(s.thrust_force / thrust, axis, atol=1e-12)
    offset = bodies.rotation @ np.array([np.mean(p["propeller.x_m"]), 0.0, np.mean(p["propeller.z_m"])])
    np.testing.assert_allclose(s.thrust_point, bodies.x + offset, atol=1e-12)
    np.testing.assert_array_equal(s.hull_reference_acceleration, start.hull_reference_acceleration)
    bodies.q = q  # back to the flow's attitude (a 5 deg jump would cut through cells); the speed-up stays
    while water._steps % WINDOW:
        water.advance(bodies, on, rpm)
    nxt = water.advance(bodies, on, rpm)
    window = WINDOW * p["sim.dt_s"]
    np.testing.assert_allclose(nxt.hull_reference_acceleration, (bodies.u[0:6] - u_start) / window, atol=1e-9)
    bodies.x, bodies.u = x, u


@pytest.mark.parametrize("hands, sense", [(["left", "right"], 0.0), (["right", "right"], 2.0), (["left", "left"], -2.0)])
def test_shaft_torques_react_on_the_hull_about_its_x_axis(hands, sense):
    """Q = K_Q(J) rho n^2 D^5 per propeller, times the wetted fraction, reacts as -s Q about the hull's x axis."""
    values = read_scenario(SWIM)
    values.update({"propeller.rotation": hands, "init.speed_mps": 0.0, "init.hull_pitch_deg": -3.0})
    p = SCHEMA.validate(values)
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(p))
    water = VehicleFlowCoupling(CouplingConfig.from_params(p), bodies)
    rpm = p["propeller.speed_rpm"]
    out = water.advance(bodies, np.ones(2), np.full(2, rpm))
    n, d = rpm / 60.0, 2 * p["propeller.tip_radius_m"]
    # the first advance uses the initial advance speed (at rest: J = 0)
    q = water.open_water.kq(0.0) * p["flow.water.density"] * n**2 * d**5 * out.step.discs[0].wet_fraction
    np.testing.assert_allclose(out.shaft_torque, [q, q], rtol=1e-12)
    assert q > 500.0  # a B4-70 at 2000 rpm in bollard pull absorbs kilonewton-metres
    roll = out.hull_torque - np.array([0.0, out.step.loads["hull"].my * p["hull.beam_m"], 0.0])
    np.testing.assert_allclose(roll, -sense * q * bodies.rotation[:, 0], atol=1e-9 * q)


def test_the_added_mass_operator_is_measured_when_due_and_at_every_factorisation():
    """With flow.added_mass_every_steps = 4 the operator is measured at least every 4 coupling steps, and in
    between at each advance whose projection factorises its own matrix anyway (its lagged preconditioner
    went stale); the steps in between hold the last one."""
    values = read_scenario(SWIM)
    values.update({"flow.added_mass_every_steps": 4})
    p = SCHEMA.validate(values)
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(p))
    water = VehicleFlowCoupling(CouplingConfig.from_params(p), bodies)
    on, rpm = np.ones(2), np.full(2, p["propeller.speed_rpm"])
    measured, refactoring, since = [], [], None
    for _ in range(40):
        refactoring.append(water.solver.projection.factorises_next)
        held = water.added_mass.copy()
        s = water.advance(bodies, on, rpm)
        measured.append("hull" in s.step.added_mass)
        due = since is None or since >= 4
        assert measured[-1] == (due or refactoring[-1])
        since = 1 if measured[-1] else since + 1
        if not measured[-1]:
            np.testing.assert_array_equal(water.added_mass, held)
    # both triggers occur: a stale preconditioner between due steps, and a due step on a lagged one
    off_cadence = [i for i, (m, r) in enumerate(zip(measured, refactoring)) if m and r]
    due_only = [i for i, (m, r) in enumerate(zip(measured, refactoring)) if m and not r]
    assert off_cadence and due_only, (measured, refactoring)
    assert 0 < sum(measured) < 40
