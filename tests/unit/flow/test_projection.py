"""Variable-density projection: divergence-free output, hydrostatic balance, solids, outlet."""

import numpy as np
import pytest
import scipy.sparse as sp

from egress_flow.fluids import Fluids
from egress_flow.grid import Grid, divergence
from egress_flow.projection import SUPERNODAL_FROM, Projection, SparseCholesky
from egress_msgs_py.errors import ModelError


def _random_velocity(g, seed=1):
    rng = np.random.default_rng(seed)
    u = rng.normal(size=g.face_shape(0))
    w = rng.normal(size=g.face_shape(1))
    return [u, w]


def test_divergence_free_at_density_ratio_1000():
    g = Grid.from_extent((1.0, 1.0), (24, 20))
    X, Z = g.cell_coords()
    alpha = ((X - 0.5) ** 2 + (Z - 0.4) ** 2 < 0.09).astype(float)
    rho = Fluids().density(alpha)
    proj = Projection(g, outlet=False)
    vel, p, stats = proj.project(_random_velocity(g), rho, 1e-3)
    assert stats.residual * 1e-3 < 1e-7
    assert np.max(np.abs(divergence(g, vel))) * 1e-3 < 1e-7
    # walls hold zero normal velocity
    assert np.all(vel[0][0] == 0) and np.all(vel[0][-1] == 0) and np.all(vel[1][:, 0] == 0) and np.all(vel[1][:, -1] == 0)


def test_projection_is_idempotent():
    g = Grid.from_extent((1.0, 1.0), (16, 16))
    rho = np.full(g.shape, 1000.0)
    proj = Projection(g, outlet=False)
    vel, _, _ = proj.project(_random_velocity(g, 2), rho, 1e-2)
    vel2, _, _ = proj.project([v.copy() for v in vel], rho, 1e-2)
    assert np.allclose(vel2[0], vel[0], atol=1e-8) and np.allclose(vel2[1], vel[1], atol=1e-8)


def test_hydrostatic_balance_in_a_closed_tank():
    g = Grid.from_extent((1.0, 1.0), (10, 10))
    f = Fluids()
    alpha = np.zeros(g.shape)
    alpha[:, :6] = 1.0
    rho = f.density(alpha)
    dt = 0.01
    u = np.zeros(g.face_shape(0))
    w = np.full(g.face_shape(1), -f.gravity * dt)
    vel, p, _ = Projection(g, outlet=False).project([u, w], rho, dt)
    assert np.max(np.abs(vel[1])) < 1e-9 and np.max(np.abs(vel[0])) < 1e-9
    # pressure difference over the water column is rho_w g depth
    dp = p[5, 0] - p[5, 5]
    assert dp == __import__("pytest").approx(f.rho_water * f.gravity * 0.5, rel=1e-9)


def test_solid_faces_take_the_solid_velocity():
    g = Grid.from_extent((1.0, 1.0), (20, 20))
    rho = np.full(g.shape, 1000.0)
    open_faces = [np.ones(g.face_shape(a)) for a in range(2)]
    flux = [np.zeros(g.face_shape(a)) for a in range(2)]
    # a solid block moving right at 0.3 m/s occupying cells 8..11 x 8..11 (u-faces 8..12)
    open_faces[0][8:13, 8:12] = 0.0
    flux[0][8:13, 8:12] = 0.3
    open_faces[1][8:12, 8:13] = 0.0
    vel, _, _ = Projection(g, outlet=False).project(_random_velocity(g, 3), rho, 1e-2, open_faces, flux)
    assert np.allclose(vel[0][9:12, 9:11], 0.3, atol=1e-3)
    assert np.max(np.abs(divergence(g, vel))) * 1e-2 < 1e-7


def test_outlet_carries_net_flux():
    g = Grid.from_extent((2.0, 1.0), (20, 10))
    rho = np.full(g.shape, 1000.0)
    u = np.zeros(g.face_shape(0))
    w = np.zeros(g.face_shape(1))
    u[:, :] = 1.0  # inflow at the aft wall is blocked, the outlet takes what the interior pushes
    vel, p, _ = Projection(g, outlet=True).project([u, w], rho, 1e-2, p_outlet=np.zeros(10))
    assert np.max(np.abs(divergence(g, vel))) * 1e-2 < 1e-7
    assert np.all(vel[0][0] == 0.0)


def _variable_laplacian(nx, nz, seed):
    """Lower triangle (CSC, sorted) and full matrix of an SPD 5-point operator whose face coefficients
    span six decades, as the pressure matrix's do across the free surface and at solid faces."""
    rng = np.random.default_rng(seed)
    n = nx * nz
    idx = np.arange(n).reshape(nx, nz)
    cx = 10.0 ** rng.uniform(-6.0, 0.0, size=(nx - 1, nz))
    cz = 10.0 ** rng.uniform(-6.0, 0.0, size=(nx, nz - 1))
    diag = np.full((nx, nz), 1e-3)  # a vented cell's worth of Dirichlet coupling everywhere
    diag[:-1] += cx
    diag[1:] += cx
    diag[:, :-1] += cz
    diag[:, 1:] += cz
    rows = np.concatenate([idx.ravel(), idx[:-1].ravel(), idx[1:].ravel(), idx[:, :-1].ravel(), idx[:, 1:].ravel()])
    cols = np.concatenate([idx.ravel(), idx[1:].ravel(), idx[:-1].ravel(), idx[:, 1:].ravel(), idx[:, :-1].ravel()])
    vals = np.concatenate([diag.ravel(), -cx.ravel(), -cx.ravel(), -cz.ravel(), -cz.ravel()])
    A = sp.csr_matrix((vals, (rows, cols)), shape=(n, n))
    lower = sp.tril(A, format="csc")
    lower.sort_indices()
    return lower, A


@pytest.mark.parametrize("shape", [(30, 20), (250, 130)], ids=["simplicial", "supernodal"])
def test_the_sparse_cholesky_solves_and_refactorises(shape):
    """Both kinds of factorisation (below and above SUPERNODAL_FROM unknowns) solve three right-hand
    sides to round-off of the matrix's conditioning, and a refactorisation on new values of the same
    pattern solves the new matrix, not the old one."""
    n = shape[0] * shape[1]
    assert (n >= SUPERNODAL_FROM) == (shape == (250, 130))
    lower, A = _variable_laplacian(*shape, seed=3)
    chol = SparseCholesky(lower)
    x_true = np.random.default_rng(4).normal(size=(n, 3))
    chol.factor(lower.data)
    x = chol.solve(A @ x_true)
    assert x.shape == (n, 3)
    assert np.max(np.abs(A @ x - A @ x_true)) < 1e-9 * np.max(np.abs(A @ x_true))
    lower2, A2 = _variable_laplacian(*shape, seed=5)
    assert np.array_equal(lower2.indices, lower.indices)
    chol.factor(lower2.data)
    b = A @ x_true
    x2 = chol.solve(b)
    assert np.max(np.abs(A2 @ x2 - b)) < 1e-9 * np.max(np.abs(b))
    assert np.max(np.abs(x2 - x_true)) > 0.1 * np.max(np.abs(x_true))


def test_a_matrix_that_is_not_positive_definite_is_refused_in_one_line():
    """The supernodal LL^T meets the negative pivot and says so (the simplicial LDL^T of the coarser
    grids does not check its pivots; the projection's CG then fails to converge and says that)."""
    lower, _ = _variable_laplacian(250, 130, seed=6)
    chol = SparseCholesky(lower)
    bad = lower.data.copy()
    bad[0] = -1.0  # the first column's diagonal entry
    with pytest.raises(ModelError, match="not positive definite"):
        chol.factor(bad)
