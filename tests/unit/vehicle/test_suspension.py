"""Suspension of the egress paper (section 3.4) against hand calculations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from egress_flow.rigid_body import Loads, VehicleBodies
from egress_msgs_py.params import SCHEMA
from egress_vehicle import suspension as sp
from egress_vehicle.derived_defaults import gas_spring_force

P = SCHEMA.defaults()
FULL = 0.30
M_S = (30000.0 - 8 * 234.0) / 8
K_RIDE = (2 * math.pi * 1.2) ** 2 * M_S


def test_default_cylinder_holds_the_sprung_load_at_the_rebound_stroke_with_the_ride_rate():
    f, k = sp.cylinder_spring(0.15, P["suspension.c_fcyl"], FULL)
    assert f == pytest.approx(-M_S * 9.81, rel=1e-9)  # pushes the wheel down, the hull up
    assert k == pytest.approx(K_RIDE, rel=1e-9)
    assert math.sqrt(k / M_S) / (2 * math.pi) == pytest.approx(1.2)
    z = np.linspace(0.0, FULL, 31)
    f_all, _ = sp.cylinder_spring(z, P["suspension.c_fcyl"], FULL)
    np.testing.assert_allclose(-f_all, gas_spring_force(z, M_S * 9.81, K_RIDE, 0.15), rtol=0.021)
    assert np.all(np.diff(-f_all) > 0)  # progressive and monotone over the stroke


def test_cylinder_polynomial_and_clamps_by_hand():
    c = [100.0, 1e4, 1e5, 0.0, 0.0, 0.0, 0.0]
    f, k = sp.cylinder_spring(np.array([0.1, -0.05, 0.4]), c, FULL)
    assert f[0] == pytest.approx(-(100 + 1e3 + 1e3)) and k[0] == pytest.approx(1e4 + 2e5 * 0.1)
    assert f[1] == pytest.approx(-100.0) and k[1] == 0.0                      # -c_0 at and below full rebound
    assert f[2] == pytest.approx(-(100 + 1e4 * FULL + 1e5 * FULL**2)) and k[2] == 0.0  # held at full jounce


def test_limiter_damping_rate_is_two_zeta_sqrt_mk():
    """Errata: β = 2 ζ sqrt(m_w k) gives damping ratio ζ; the printed sqrt(2 ζ m_w k) does not (except at ζ = 1/2)."""
    m, k = 234.0, 5e6
    critical = 2 * math.sqrt(m * k)
    for zeta in (0.2, 1.0):
        beta = sp.limiter_damping_rate(zeta, m, k)
        assert beta / critical == pytest.approx(zeta)
        assert math.sqrt(2 * zeta * m * k) / critical != pytest.approx(zeta, rel=0.05)
    # ζ = 1: the wheel on the stop returns without overshoot (critically damped), m x'' + β x' + k x = 0.
    beta = sp.limiter_damping_rate(1.0, m, k)
    x, v, dt, xs = -0.01, 0.0, 1e-6, []
    for _ in range(20000):
        v += dt * (-k * x - beta * v) / m
        x += dt * v
        xs.append(x)
    assert max(xs) <= 1e-9


def test_rebound_limiter_spring_and_one_sided_damping():
    k, b = 5e6, 34205.26
    f, kk, c = sp.rebound_limiter(np.array([-0.01, -0.01, 0.01]), np.array([-0.2, 0.2, -0.2]), k, b)
    assert f[0] == pytest.approx(k * 0.01 + b * 0.2)  # extending further: spring and damper pull the wheel up
    assert f[1] == pytest.approx(k * 0.01) and c[1] == 0.0  # returning: no damping
    assert f[2] == 0.0 and kk[2] == 0.0 and c[2] == 0.0   # within the stroke: inactive
    assert kk[0] == k and c[0] == b


def test_jounce_limiter_spring_and_one_sided_damping():
    k, b = 5e6, 34205.26
    f, kk, c = sp.jounce_limiter(np.array([0.31, 0.31, 0.29]), np.array([0.3, -0.3, 0.3]), k, b, FULL)
    assert f[0] == pytest.approx(-k * 0.01 - b * 0.3)   # compressing the bump stop: pushes the wheel down
    assert f[1] == pytest.approx(-k * 0.01) and c[1] == 0.0
    assert f[2] == 0.0 and kk[2] == 0.0 and c[2] == 0.0
    assert kk[0] == k and c[0] == b


def test_cylinder_damping_polynomial_and_its_rate():
    f, c = sp.cylinder_damping(np.array([0.2, -0.2]), [1000.0, 500.0, 0.0, 0.0])
    assert f[0] == pytest.approx(-1100 * 0.2) and c[0] == pytest.approx(1100 + 0.2 * 500)
    assert f[1] == pytest.approx(900 * 0.2) and c[1] == pytest.approx(900 - 0.2 * 500)
    f, c = sp.cylinder_damping(np.array([0.4]), [1000.0, -5000.0, 0.0, 0.0])  # β would be negative
    assert f[0] == 0.0 and c[0] == 0.0
    f, c = sp.cylinder_damping(np.array([0.3]), P["suspension.c_betacyl"])
    zeta = P["suspension.c_betacyl"][0] / (2 * math.sqrt(K_RIDE * M_S))
    assert zeta == pytest.approx(0.3) and c[0] == P["suspension.c_betacyl"][0]


def test_horizontal_spring_and_damper():
    beta = 2 * 0.5 * math.sqrt(234 * 923794.9719419639)
    f, k, c = sp.horizontal(np.array([0.01]), np.array([-0.1]), 923794.9719419639, beta)
    assert f[0] == pytest.approx(-9237.95 + beta * 0.1, rel=1e-6)
    assert math.sqrt(k[0] / 234) / (2 * math.pi) == pytest.approx(10.0)
    # β_hor = 2 ζ_hor sqrt(m_w k_hor) (printed sqrt(2 ζ m_w k), see errata): ζ_hor = 0.2 is 0.2 of critical.
    s = sp.Suspension(sp.SuspensionConfig.from_params({**P, "suspension.zeta_hor": 0.2}))
    assert s.beta_hor / (2 * math.sqrt(234 * s.k_hor)) == pytest.approx(0.2)


def test_composite_loads_sum_the_terms():
    s = sp.Suspension(sp.SuspensionConfig.from_params(P))
    travel = np.array([[0.01, 0.15], [0.0, -0.004], [0.0, 0.305]])
    rate = np.array([[0.1, 0.2], [0.0, -0.1], [0.0, 0.1]])
    out = s.loads(travel, rate)
    c = P["suspension.c_betacyl"][0]
    f_cyl, k_cyl = sp.cylinder_spring(0.15, P["suspension.c_fcyl"], FULL)
    assert out.force[0, 1] == pytest.approx(f_cyl - c * 0.2)
    assert out.stiffness[0, 1] == pytest.approx(k_cyl) and out.damping[0, 1] == pytest.approx(c)
    f_rb, _ = sp.cylinder_spring(0.0, P["suspension.c_fcyl"], FULL)
    assert out.force[1, 1] == pytest.approx(f_rb + c * 0.1 + 5e6 * 0.004 + s.beta_rl * 0.1)
    assert out.stiffness[1, 1] == 5e6 and out.damping[1, 1] == pytest.approx(c + s.beta_rl)
    assert out.damping[2, 1] == pytest.approx(c + s.beta_jl) and out.stiffness[2, 1] == 5e6
    assert out.force[0, 0] == pytest.approx(-s.k_hor * 0.01 - s.beta_hor * 0.1)


def test_forces_are_equal_and_opposite_on_wheel_and_hull():
    """Suspension forces alone (no gravity, no ground) are internal: momentum stays constant, the hull
    moves opposite to the wheel in proportion to the masses."""
    b = VehicleBodies(1000.0, [500.0, 800.0, 900.0], 100.0, [5.0, 8.0, 5.0], np.array([[1.0, 0.0, -0.5]]),
                      gravity=(0.0, 0.0, 0.0))
    b.set_state([0, 0, 0], [1, 0, 0, 0], [0, 0, 0], [0, 0, 0], travel=np.array([[0.02, 0.10]]))
    s = sp.Suspension(sp.SuspensionConfig.from_params(P))
    p0 = b.linear_momentum()
    cg0 = (1000.0 * b.x + 100.0 * b.wheel_positions()[0]) / 1100.0
    z_wheel0 = b.wheel_positions()[0, 2]
    for _ in range(200):
        out = s.loads(b.s, b.u[6:].reshape(1, 2))
        b.step(0.002, Loads(travel_force=out.force, travel_stiffness=out.stiffness, travel_damping=out.damping))
    np.testing.assert_allclose(b.linear_momentum(), p0, atol=1e-6)
    np.testing.assert_allclose((1000.0 * b.x + 100.0 * b.wheel_positions()[0]) / 1100.0, cg0, atol=1e-9)
    dz_wheel = b.wheel_positions()[0, 2] - z_wheel0
    assert dz_wheel < -0.05  # the cylinder pushed the wheel down to the rebound stop ...
    assert b.x[2] == pytest.approx(-0.1 * dz_wheel, rel=1e-6)  # ... and the hull up, by the mass ratio


def test_one_parameter_set_for_every_wheel():
    """Errata V17: the paper's assumption 7 has a front and a rear parameter set; one set serves all eight
    wheels (Table 1 gives one stroke pair, and the symmetric axles carry m/8 each). The schema's
    suspension rows are scalars and the two coefficient vectors of the printed sizes (7 and 4), none per
    wheel or per axle, and a front and a rear wheel with the same travel get the same loads."""
    rows = [p for p in SCHEMA if p.name.startswith("suspension.")]
    sizes = {p.name: len(p.default) for p in rows if p.kind == "double_array"}
    assert sizes == {"suspension.c_fcyl": 7, "suspension.c_betacyl": 4}
    assert all(p.kind == "double" for p in rows if p.name not in sizes)
    travel = np.array([[0.01, 0.31], [0.01, 0.31]])       # wheel 0 front, wheel 7 rear: on the jounce stop
    rate = np.array([[0.2, 0.4], [0.2, 0.4]])
    out = sp.Suspension(sp.SuspensionConfig.from_params(P)).loads(travel, rate)
    for a in (out.force, out.stiffness, out.damping):
        np.testing.assert_array_equal(a[0], a[1])
