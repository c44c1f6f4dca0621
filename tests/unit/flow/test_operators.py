"""Momentum transport and viscous operators, eddy viscosity, surface tension: analytic checks."""

import numpy as np
import pytest

from egress_flow.fluids import Fluids
from egress_flow.grid import Grid
from egress_flow.momentum import ghost_pad, mass_sweeps, transport, viscous
from egress_flow.projection import Projection
from egress_flow.surface_tension import csf_force, curvature
from egress_flow.turbulence import eddy_viscosity
from egress_flow.vof import VofAdvection

DT = 1e-6
"""A step short enough that the transport's time error is far below its space error."""


def _transported(g, u, w, rho, scheme="tvd", dt=DT):
    """(u, w) after transport by the mass fluxes of a constant-density fluid rho moving with (u, w) for dt
    (one unsplit sweep per axis, each without dilatation: the continuity equation of a compressible flow)."""
    sweeps = [(a, rho * vel * dt / d, np.zeros(g.shape)) for a, (vel, d) in enumerate(zip((u, w), g.spacing))]
    return transport(g, u, w, True, sweeps, np.full(g.shape, rho), scheme)


def test_transport_of_linear_profile_is_the_advective_derivative():
    g = Grid.from_extent((1.0, 1.0), (10, 10))
    xu, _ = g.face_coords(0)
    u = 0.5 + 2.0 * xu  # positive everywhere: the upstream side is the lower index
    w = np.zeros(g.face_shape(1))
    u_new, w_new = _transported(g, u, w, 1000.0, "tvd")
    # (u_new - u) / dt = -u du/dx (1 + O(dt)): MUSCL face values are exact for a linear profile
    assert np.allclose((u_new - u)[1:-1] / DT, -u[1:-1] * 2.0, rtol=1e-4)
    assert np.array_equal(w_new, w)


def test_transport_picks_the_upstream_side():
    g = Grid.from_extent((1.0, 1.0), (10, 10))
    xu, zu = g.face_coords(0)
    w = np.zeros(g.face_shape(1))
    # u(z) = 1 + z^2 carried along x: nothing changes
    u = 1.0 + zu**2
    assert np.allclose(_transported(g, u, w, 1.0)[0][1:-1, 1:-1], u[1:-1, 1:-1], rtol=0, atol=1e-14)
    # a step profile in x carried by u > 0 takes its face values upstream: unchanged ahead of the step;
    # at the step's first face the conservative budget d(u u)/dx - u du/dx with the cell-centre mass
    # flux 1.5 and upwind face value 1 on the left, 2 x 2 on the right: (4 - 1.5 - 2 (2 - 1.5)) / dx
    u = np.where(xu > 0.5, 2.0, 1.0)
    u_new = _transported(g, u, w, 1.0, "upwind")[0]
    i = int(np.argmax(xu[:, 0] > 0.5))
    assert np.allclose(u_new[i - 1], 1.0, rtol=0, atol=1e-14)
    assert np.allclose((u_new[i] - 2.0) / DT, -1.5 / g.spacing[0], rtol=1e-4)


@pytest.mark.parametrize("scheme, order", [("upwind", 1.0), ("tvd", 2.0)])
def test_transport_order_of_accuracy(scheme, order):
    """u = 1 + 0.5 sin(2 pi x) carried by itself: (u_new - u) / dt -> -u du/dx with error h^order
    (limiter inactive away from extrema)."""
    errs = []
    for n in (32, 64):
        g = Grid.from_extent((1.0, 1.0), (n, 4))
        xu, _ = g.face_coords(0)
        u = 1.0 + 0.5 * np.sin(2 * np.pi * xu)
        rate = (_transported(g, u, np.zeros(g.face_shape(1)), 1.0, scheme)[0] - u) / DT
        exact = -u * 0.5 * 2 * np.pi * np.cos(2 * np.pi * xu)
        # away from the boundary faces and from the extrema of u (where minmod clips to first order)
        far = (np.abs(np.cos(2 * np.pi * xu)) > 0.3) & (xu > 0.1) & (xu < 0.9)
        errs.append(np.max(np.abs(rate - exact)[far]))
    assert np.log2(errs[0] / errs[1]) == pytest.approx(order, abs=0.3)


def _swirl_in_a_box(n=24):
    """A closed box half full of water (a wavy surface) stirred by a divergence-free vortex."""
    g = Grid.from_extent((1.0, 1.0), (n, n))
    xn, zn = np.meshgrid(g.nodes(0), g.nodes(1), indexing="ij")
    psi = 0.3 * np.sin(np.pi * xn) ** 2 * np.sin(np.pi * zn) ** 2  # stream function at the nodes, zero on the walls
    u = np.diff(psi, axis=1) / g.spacing[1]
    w = -np.diff(psi, axis=0) / g.spacing[0]
    X, Z = g.cell_coords()
    alpha = np.clip((0.5 + 0.1 * np.sin(3 * X) - Z) / g.spacing[1] + 0.5, 0.0, 1.0)
    return g, u, w, alpha


@pytest.mark.parametrize("scheme", ["upwind", "tvd"])
def test_transport_conserves_momentum_and_moves_it_with_the_vof_mass(scheme):
    """Consistent mass-momentum transport (Rudman 1998): in a closed box the total momentum is exactly
    conserved across the water-air interface, and each control volume's mass after the transport is the
    mean of its two cells' densities after the VOF step, so the velocity rides on the water's mass."""
    g, u, w, alpha = _swirl_in_a_box()
    fl = Fluids()
    dt = 0.4 * g.spacing[0] / max(np.max(np.abs(u)), np.max(np.abs(w)))
    adv = VofAdvection(g).advect(alpha, [u, w], dt)
    rho0, rho1 = fl.density(alpha), fl.density(adv.alpha)
    u1, w1 = transport(g, u, w, False, mass_sweeps(fl, adv), rho0, scheme)

    def cv_mass(rho, axis):
        """Mass of each face's control volume: the two half cells, one at the walls."""
        pad = np.concatenate([np.take(rho, [0], axis), rho, np.take(rho, [-1], axis)], axis)
        m = 0.5 * (np.take(pad, range(pad.shape[axis] - 1), axis) + np.take(pad, range(1, pad.shape[axis]), axis))
        ends = [slice(None), slice(None)]
        ends[axis] = [0, -1]
        m[tuple(ends)] *= 0.5
        return m

    for vel0, vel1, axis in ((u, u1, 0), (w, w1, 1)):
        p0 = np.sum(cv_mass(rho0, axis) * vel0)
        p1 = np.sum(cv_mass(rho1, axis) * vel1)
        assert abs(p1 - p0) < 1e-12 * np.sum(cv_mass(rho0, axis) * np.abs(vel0))
    # the interior velocities stay within the bounds of the start (no spurious acceleration at the
    # interface; the wall faces' half cells take the momentum the wall's pressure then removes)
    assert np.max(np.abs(u1[1:-1])) <= np.max(np.abs(u)) * (1 + 1e-9)
    assert np.max(np.abs(w1[:, 1:-1])) <= np.max(np.abs(w)) * (1 + 1e-9)


def test_transport_rejects_an_unknown_scheme():
    g = Grid.from_extent((1.0, 1.0), (4, 4))
    with pytest.raises(ValueError, match="momentum advection scheme 'central' is not allowed"):
        _transported(g, np.zeros(g.face_shape(0)), np.zeros(g.face_shape(1)), 1.0, "central")


def test_viscous_operator_on_poiseuille_profile():
    g = Grid.from_extent((1.0, 1.0), (8, 16))
    _, zu = g.face_coords(0)
    mu = np.full(g.shape, 0.3)
    u = zu * (1.0 - zu)  # zero at both walls
    w = np.zeros(g.face_shape(1))
    U, W = ghost_pad(g, u, w, outlet=True)
    fu, fw = viscous(g, U, W, mu)
    # exact in the interior; the odd-reflection wall ghosts are first order in the wall rows
    assert np.allclose(fu[1:-1, 1:-1], -2.0 * 0.3, rtol=0, atol=1e-9)
    assert np.allclose(fu[1:-1, [0, -1]], -2.0 * 0.3, rtol=0.3)
    assert np.allclose(fw, 0.0)


def test_smagorinsky_in_simple_shear():
    g = Grid.from_extent((1.0, 1.0), (10, 10))
    _, zu = g.face_coords(0)
    u = 3.0 * zu
    w = np.zeros(g.face_shape(1))
    U, W = ghost_pad(g, u, w, outlet=True)
    nu_t = eddy_viscosity(g, U, W, "smagorinsky", 0.1)
    # interior cells away from the walls (ghosts there impose no-slip)
    assert np.allclose(nu_t[2:-2, 2:-2], (0.1 * 0.1) ** 2 * 3.0)
    assert eddy_viscosity(g, U, W, "laminar", 0.1) == 0.0
    with pytest.raises(ValueError, match="turbulence model"):
        eddy_viscosity(g, U, W, "k-omega", 0.1)


def _drop(g, r):
    X, Z = g.cell_coords()
    dx = g.spacing[0]
    acc = np.zeros(g.shape)
    sub = (np.arange(6) + 0.5) / 6 - 0.5
    for a in sub:
        for b in sub:
            acc += (X + a * dx - 0.5 * g.extent[0]) ** 2 + (Z + b * dx - 0.5 * g.extent[1]) ** 2 < r**2
    return acc / 36


def test_curvature_of_a_circle():
    r = 0.3
    g = Grid.from_extent((1.0, 1.0), (50, 50))
    alpha = _drop(g, r)
    kappa = curvature(g, alpha)
    band = (alpha > 0.2) & (alpha < 0.8)
    assert np.median(kappa[band]) == pytest.approx(1.0 / r, rel=0.1)


def test_laplace_pressure_jump_of_a_drop():
    """A 2-D drop of radius R at rest: p_in - p_out = sigma / R (Young-Laplace, one curvature in 2-D).

    With 16 cells per radius the smoothed-alpha curvature gives a jump 7 % low (docs/flow.md).
    """
    r = 0.004
    g = Grid.from_extent((0.016, 0.016), (64, 64))
    f = Fluids()
    alpha = _drop(g, r)
    rho = f.density(alpha)
    dt = 1e-5
    fu, fw = csf_force(g, alpha, f.sigma)
    rho_u = np.ones(g.face_shape(0))
    rho_u[1:-1] = 0.5 * (rho[1:] + rho[:-1])
    rho_w = np.ones(g.face_shape(1))
    rho_w[:, 1:-1] = 0.5 * (rho[:, 1:] + rho[:, :-1])
    _, p, _ = Projection(g, outlet=False).project([dt * fu / rho_u, dt * fw / rho_w], rho, dt)
    jump = p[32, 32] - p[1, 1]
    assert jump == pytest.approx(f.sigma / r, rel=0.1)
