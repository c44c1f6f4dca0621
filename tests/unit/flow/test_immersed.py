"""Immersed solids: geometry, solid fractions and the surface load from a known pressure field."""

import numpy as np
import pytest

from egress_flow.grid import Grid
from egress_flow.immersed import ImmersedBody, ramp_polygon, signed_distance, solid_fractions, surface_load

SQUARE = np.array([(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)])


def test_signed_distance_of_a_square():
    d, nx, nz = signed_distance(SQUARE, np.array([0.0, 1.0, 0.0, 0.4]), np.array([0.0, 0.0, -0.8, 0.0]))
    assert d == pytest.approx([-0.5, 0.5, 0.3, -0.1])
    assert (nx[1], nz[1]) == pytest.approx((1.0, 0.0))


def test_solid_fraction_of_an_axis_aligned_box_is_its_area():
    g = Grid.from_extent((4.0, 4.0), (40, 40))
    poly = SQUARE * 1.23 + 2.01  # edges inside cells
    for _win, phi in solid_fractions(g, poly):
        # exact along the edges; the four corner control volumes see the radial distance (O(h^2) area)
        assert phi.sum() * g.cell_volume == pytest.approx(1.23**2, abs=4 * g.cell_volume)
        assert phi.min() >= 0 and phi.max() <= 1


def test_ramp_polygon_geometry():
    poly = ramp_polygon(10.0, 1.0, 25.0, 3.0, 0.4, 30.0)
    th = np.radians(25.0)
    x1 = 10.0 + 3.0 / np.tan(th)
    assert tuple(poly[0]) == pytest.approx((10.0, 1.0))
    assert tuple(poly[-1]) == pytest.approx((x1, 4.0))
    # the sloped underside is parallel to the top at the plate thickness
    d, _, _ = signed_distance(poly, np.array([12.0]), np.array([1.0 + 2.0 * np.tan(th) - 0.2 / np.cos(th)]))
    assert d[0] == pytest.approx(-0.2, abs=1e-9)
    # area = thickness x top length (minus the corner overlap at the knee)
    area = 0.5 * abs(np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1]))
    assert area == pytest.approx(0.4 * (3.0 / np.sin(th) + 30.0 - x1), rel=0.02)
    with pytest.raises(ValueError, match="ramp angle"):
        ramp_polygon(10.0, 1.0, 95.0, 3.0, 0.4, 30.0)


def test_archimedes_force_from_a_hydrostatic_pressure_field():
    """A box half submerged in a hydrostatic field: F_z = rho g V_sub, F_x = 0, M_y = 0 about its centre."""
    g = Grid.from_extent((4.0, 4.0), (40, 40))
    rho, grav, eta = 1000.0, 9.81, 2.03
    X, Z = g.cell_coords()
    p = np.where(Z < eta, rho * grav * (eta - Z), 0.0)
    body = ImmersedBody("box", SQUARE * 0.8, (2.0, eta, 0.0))
    ld = surface_load(g, body, body.pose, p, np.zeros(g.face_shape(0)), np.zeros(g.face_shape(1)), np.zeros(g.shape))
    assert ld.fz == pytest.approx(rho * grav * 0.8 * 0.4, rel=0.02)
    assert abs(ld.fx) < 1e-6 * ld.fz and abs(ld.my) < 1e-6 * ld.fz


def test_restoring_pitch_moment_sign():
    """A floating box pitched bow-down (theta > 0) gets a moment pitching it back (M_y < 0)."""
    g = Grid.from_extent((4.0, 4.0), (80, 80))
    rho, grav, eta = 1000.0, 9.81, 2.0
    X, Z = g.cell_coords()
    p = np.where(Z < eta, rho * grav * (eta - Z), 0.0)
    long_box = np.array([(-1.0, -0.2), (1.0, -0.2), (1.0, 0.2), (-1.0, 0.2)])
    body = ImmersedBody("box", long_box, (2.0, eta, 0.1))
    ld = surface_load(g, body, body.pose, p, np.zeros(g.face_shape(0)), np.zeros(g.face_shape(1)), np.zeros(g.shape))
    assert ld.my < 0.0


def test_rigid_point_velocity_and_pose():
    body = ImmersedBody("b", SQUARE, (1.0, 2.0, 0.0), (0.5, 0.0, 2.0))
    u, w = body.point_velocity(np.array([2.0]), np.array([2.0]))  # a point 1 m ahead
    assert (u[0], w[0]) == pytest.approx((0.5, -2.0))  # q > 0 pitches the bow down
    rotated = ImmersedBody("b", np.array([(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0)]), (0.0, 0.0, np.pi / 2)).world_polygon()
    assert tuple(rotated[0]) == pytest.approx((0.0, -1.0), abs=1e-12)


def test_bad_body():
    with pytest.raises(ValueError, match="polygon"):
        ImmersedBody("b", np.zeros((2, 2)), (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="pose"):
        ImmersedBody("b", SQUARE, (0.0, float("nan"), 0.0))
