"""The added-mass operator each flow advance measures from its projection (egress_flow.added_mass)."""

import copy
import dataclasses

import numpy as np
import pytest

from egress_flow.flow_config import FlowConfig
from egress_flow.flow_solver import FlowSolver
from egress_flow.immersed import ImmersedBody

R = 0.25
_TH = np.linspace(0.0, 2.0 * np.pi, 97)[:-1]
CIRCLE = np.column_stack([R * np.cos(_TH), R * np.sin(_TH)])
RHO_PI_R2 = 1000.0 * np.pi * R * R  # potential-flow added mass of a circle per unit length (Newman 1977, table 4.1)


def _circle_operator(z: float, cells_per_m: int = 20, height: float = 5.0) -> np.ndarray:
    """Added mass of the circle at depth z in a 5 m wide tank filled to 4.9 m, from one advance."""
    body = ImmersedBody("c", CIRCLE, (2.5, z, 0.0))
    cfg = FlowConfig(length=5.0, height=height, cells_x=5 * cells_per_m, cells_z=round(height * cells_per_m),
                     water_level=4.9, front="wall", surface_tension=False)
    return FlowSolver(cfg, [body]).advance(0.002, [body], measure_added_mass=True).added_mass["c"]


def test_operator_is_the_flow_s_response_to_a_velocity_change():
    """The operator of an advance equals the added mass measured the long way: full advances of copies of
    the solver with each velocity stepped by 1e-3, M_a[:, j] = -(F(v + d e_j) - F(v)) dt / d."""
    cfg = FlowConfig(length=3.0, height=1.5, cells_x=60, cells_z=30, water_level=0.8, front="wall")
    body = ImmersedBody("box", np.array([(-0.3, -0.2), (0.3, -0.2), (0.3, 0.2), (-0.3, 0.2)]), (1.5, 0.8, 0.0))
    s = FlowSolver(cfg, [body])
    for _ in range(5):
        s.advance(0.01, [body])
    dt, d = 0.005, 1e-3
    base = copy.deepcopy(s).advance(dt, [body], measure_added_mass=True)
    f0 = np.array([base.loads["box"].fx, base.loads["box"].fz, base.loads["box"].my])
    probed = np.zeros((3, 3))
    for j in range(3):
        vel = list(body.velocity)
        vel[j] += d
        ld = copy.deepcopy(s).advance(dt, [dataclasses.replace(body, velocity=tuple(vel))]).loads["box"]
        probed[:, j] = -(np.array([ld.fx, ld.fz, ld.my]) - f0) * dt / d
    op = base.added_mass["box"]
    # measured: the diagonal agrees to 0.1-0.4 % (the probe also holds the second-order effect of the displaced pose)
    np.testing.assert_allclose(np.diag(op), np.diag(probed), rtol=0.02)
    assert abs(op[1, 0]) < 1e-3 * op[1, 1] and abs(op[0, 1]) < 1e-3 * op[1, 1]  # a symmetric box: no surge-heave coupling
    # heave of a half-immersed box of beam 0.6 m: of the order of rho pi (B/2)^2 / 2 = 141 kg/m (Newman 1977)
    assert 100.0 < op[1, 1] < 250.0


def test_circle_converges_to_the_potential_flow_added_mass():
    """Deep under water, far from the walls, a circle's added mass tends to rho pi R^2 in every direction
    (the tank's walls at 10 R raise it by about 1 %); the smoothed penalised boundary holds it low on coarse
    grids: measured 0.79 at 10 cells per diameter and 0.87 at 20."""
    c10 = np.diag(_circle_operator(2.0, 20))[:2] / RHO_PI_R2
    c20 = np.diag(_circle_operator(2.0, 40))[:2] / RHO_PI_R2
    assert np.all(c10 > 0.7) and np.all(c20 < 1.03)
    assert np.all(c20 - c10 > 0.04)  # it converges, from below
    assert c10[0] == pytest.approx(c10[1], rel=0.02)  # isotropic, as the potential-flow value


def test_added_mass_follows_the_wetted_surface_and_the_wall():
    """Half immersed, the impulsive heave added mass is half the deep value (the free surface is a
    zero-pressure plane, whose image of a heaving circle is a full circle: Newman 1977, sec. 4.13);
    clear of the water it is nil; closing on the bottom wall it grows."""
    deep = _circle_operator(2.0, height=6.0)[1, 1]
    half = _circle_operator(4.9, height=6.0)[1, 1]
    out = _circle_operator(4.9 + 2 * R, height=6.0)[1, 1]  # its top 0.35 m below the lid
    assert half / deep == pytest.approx(0.5, abs=0.05)  # measured 0.51
    assert abs(out) < 0.01 * deep
    gaps = [0.5, 0.2, 0.1, 0.05]  # m between the circle and the bottom wall (0.05 m: one cell)
    near = [_circle_operator(R + gap)[1, 1] for gap in gaps]
    assert np.all(np.diff(near) > 0.0)
    assert near[-1] > 1.25 * deep  # measured 1.39 x at one cell
