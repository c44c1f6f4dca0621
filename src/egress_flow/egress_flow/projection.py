"""Pressure projection for variable density with immersed solids (Chorin 1968 projection).

The predicted face velocity ``u*`` is made divergence-free by the full
(non-incremental) pressure ``p``::

    u = s + o (u* - dt / rho_f * grad p),     div u = 0,

where ``o = 1 - phi`` is the open (fluid) fraction of each face, ``phi`` the
solid fraction of the immersed solids and ``s = phi U_solid`` their prescribed
face velocity (volume penalisation solved implicitly inside the projection,
cf. Kajishima et al. 2001, JSME Int. J. B 44; Angot, Bruneau & Fabrie 1999).
Eliminating ``u`` gives the variable-coefficient Poisson equation::

    div( o dt / rho_f grad p ) = div( s + o u* ),

discretised with the 5-point (7-point in 3-D) finite-volume stencil on the MAC
grid, face density ``rho_f`` the arithmetic mean of the two cell densities.
With the density ratio of water to air (about 850) and solid faces whose open
fraction is floored at :data:`OPEN_FLOOR`, the coefficient varies over about
nine decades, which defeats a constant-coefficient preconditioner.  The solver
is therefore a preconditioned conjugate gradient whose preconditioner is an
exact banded Cholesky factorisation (LAPACK dpbtrf; cells ordered with the
vertical index fastest, bandwidth nz) of the matrix of an earlier step: the
density and solid fields move by a fraction of a cell per step, so the lagged
factorisation is a near-exact inverse and PCG converges in a few iterations;
when a solve needed more than ``refactor_after`` iterations, the next
projection factorises its own matrix first (and then converges in one).
On the default 160 x 32 grid one factorisation costs about 1.7 ms and one
application 0.17 ms on one core (measured; SuperLU with minimum-degree
ordering took 6 ms per factorisation).  The BLAS is held to one thread: on a
band this narrow its threads only contend (about 30x slower on the shared
2-core machine).

Boundaries: walls (zero normal velocity, homogeneous Neumann for p) on every
side, optionally a pressure outlet on the x-max side (Dirichlet p given per
cell row, half-cell distance).  A closed domain is vented at the top face of
the top x-min cell to p = 0, which fixes the pressure level and carries no
flux when the right-hand side is compatible.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg.lapack import dpbtrf, dpbtrs
from threadpoolctl import threadpool_limits

from egress_msgs_py.errors import ModelError

from .grid import Grid, divergence, face_average, interior

OPEN_FLOOR = 1e-4
"""Smallest open fraction of a face: keeps cells inside solids weakly coupled (matrix non-singular)."""


# The banded factorisation is a small LAPACK call per refactorisation: with two BLAS threads on a
# shared two-core machine it took 59 ms instead of 1.7 ms (docs/flow.md), so BLAS runs on one thread.
threadpool_limits(limits=1, user_api="blas")


class PressureSolveError(ModelError):
    """The pressure solve did not converge; ``cell`` is the flat index of the largest residual."""

    def __init__(self, cell: int, residual: float, iterations: int):
        self.cell, self.residual = cell, residual
        super().__init__(f"pressure solve did not converge in {iterations} iterations (residual divergence {residual:.3e} 1/s)")


@dataclass
class ProjectionStats:
    """Diagnostics of one projection."""

    iterations: int
    refactored: bool
    residual: float


class Projection:
    """Variable-density pressure projection on a 2-D or 3-D MAC grid.

    Args:
        grid: the grid.
        outlet: True for a pressure outlet on the x-max boundary, False for a closed box.
        tol: stop when the largest cell divergence left times ``dt`` is below ``tol``
            (a volume error per cell per step, as a fraction of the cell volume).
        max_iter: PCG iteration limit (a failure to converge raises :class:`PressureSolveError`).
        refactor_after: refactorise the preconditioner when PCG needed more iterations than this.
    """

    def __init__(self, grid: Grid, outlet: bool, tol: float = 1e-6, max_iter: int = 200, refactor_after: int = 3):
        self.grid = grid
        self.outlet = outlet
        self.tol = tol
        self.max_iter = max_iter
        self.refactor_after = refactor_after
        n = int(np.prod(grid.shape))
        idx = np.arange(n).reshape(grid.shape)
        rows = [idx.ravel()]
        cols = [idx.ravel()]
        self._pairs: list[tuple[np.ndarray, np.ndarray]] = []
        for a in range(grid.ndim):
            lo = [slice(None)] * grid.ndim
            hi = [slice(None)] * grid.ndim
            lo[a] = slice(0, -1)
            hi[a] = slice(1, None)
            i_lo, i_hi = idx[tuple(lo)].ravel(), idx[tuple(hi)].ravel()
            self._pairs.append((i_lo, i_hi))
            rows += [i_lo, i_hi]
            cols += [i_hi, i_lo]
        rows_all = np.concatenate(rows)
        cols_all = np.concatenate(cols)
        probe = sp.csr_matrix((np.arange(1, rows_all.size + 1, dtype=float), (rows_all, cols_all)), shape=(n, n))
        self._order = probe.data.astype(int) - 1
        self._A = probe.copy()
        self._bw = int(np.prod(grid.shape[1:]))
        self._strides = [int(np.prod(grid.shape[a + 1 :])) for a in range(grid.ndim)]
        self._band = np.zeros((self._bw + 1, n))
        self._chol: np.ndarray | None = None
        self._stale = False
        vent = [0] * grid.ndim
        vent[-1] = grid.shape[-1] - 1
        self._vent = int(idx[tuple(vent)]) if not outlet else None
        self.last_pressure = np.zeros(grid.shape)

    # ---------------------------------------------------------------- matrix
    def face_coefficients(self, rho: np.ndarray, open_faces: list[np.ndarray] | None, dt: float) -> list[np.ndarray]:
        """``o dt / rho_f`` on every face (zero on walls; outlet faces use the cell density)."""
        g = self.grid
        coef = []
        for a in range(g.ndim):
            c = np.zeros(g.face_shape(a))
            c[interior(a, g.ndim)] = dt / face_average(rho, a)
            if a == 0 and self.outlet:
                c[-1] = dt / rho[-1]
            if open_faces is not None:
                c *= np.maximum(open_faces[a], OPEN_FLOOR)
            coef.append(c)
        return coef

    def _assemble(self, coef: list[np.ndarray], rho: np.ndarray, dt: float) -> None:
        """Fill the SPD matrix A = -L (L the discrete div(c grad)), as CSR and as LAPACK upper band, in place."""
        g = self.grid
        diag = np.zeros(g.shape)
        offs = []
        for a, (c, d) in enumerate(zip(coef, g.spacing)):
            ci = c[interior(a, g.ndim)] / d**2
            lo = [slice(None)] * g.ndim
            hi = [slice(None)] * g.ndim
            lo[a] = slice(0, -1)
            hi[a] = slice(1, None)
            diag[tuple(lo)] += ci
            diag[tuple(hi)] += ci
            offs.append(-ci.ravel())
        if self.outlet:
            diag[-1] += 2.0 * coef[0][-1] / g.spacing[0] ** 2
        if self._vent is not None:
            diag.flat[self._vent] += 2.0 * dt / (rho.flat[self._vent] * g.spacing[-1] ** 2)
        vals = [diag.ravel()]
        for o in offs:
            vals += [o, o]
        self._A.data[:] = np.concatenate(vals)[self._order]
        self._band[self._bw] = diag.ravel()
        for (_, i_hi), o, stride in zip(self._pairs, offs, self._strides):
            self._band[self._bw - stride, i_hi] = o

    # ----------------------------------------------------------------- solve
    def _pcg(self, b: np.ndarray, x0: np.ndarray, lim: float | np.ndarray) -> tuple[np.ndarray, int]:
        """Preconditioned CG on each column of ``b`` (cells x right-hand sides), together, until every
        column's largest residual is at most ``lim`` (per column)."""
        A = self._A
        x = x0.copy()
        r = b - A @ x
        if np.all(np.max(np.abs(r), axis=0) <= lim):
            return x, 0
        z = dpbtrs(self._chol, r, lower=0)[0]
        p = z.copy()
        rz = np.einsum("ij,ij->j", r, z)
        for it in range(1, self.max_iter + 1):
            Ap = A @ p
            pAp = np.einsum("ij,ij->j", p, Ap)
            step = np.divide(rz, pAp, out=np.zeros_like(rz), where=pAp != 0.0)  # a converged column stays put
            x += step * p
            r -= step * Ap
            if np.all(np.max(np.abs(r), axis=0) <= lim):
                return x, it
            z = dpbtrs(self._chol, r, lower=0)[0]
            rz_new = np.einsum("ij,ij->j", r, z)
            p = z + np.divide(rz_new, rz, out=np.zeros_like(rz), where=rz != 0.0) * p
            rz = rz_new
        worst = np.abs(r).max(axis=1)
        raise PressureSolveError(int(np.argmax(worst)), float(worst.max()), self.max_iter)

    def project(
        self,
        vel_star: list[np.ndarray],
        rho: np.ndarray,
        dt: float,
        open_faces: list[np.ndarray] | None = None,
        solid_flux: list[np.ndarray] | None = None,
        p_outlet: np.ndarray | None = None,
    ) -> tuple[list[np.ndarray], np.ndarray, ProjectionStats]:
        """Project ``vel_star`` onto divergence-free fields honouring solids and boundaries.

        Args:
            vel_star: predicted face velocities (one array per axis); values on wall faces are ignored.
            rho: cell density (kg/m^3).
            dt: time step (s).
            open_faces: open fraction ``1 - phi`` per face, or None without solids.
            solid_flux: ``phi U_solid . e_a`` per face, or None without solids.
            p_outlet: outlet pressure per boundary cell row (shape ``grid.shape[1:]``) when ``outlet``.

        Returns:
            The projected velocity, the pressure (Pa, cell centres) and the stats.
        """
        g = self.grid
        if self.outlet and p_outlet is None:
            raise ValueError("projection with a pressure outlet needs p_outlet (the outlet pressure profile)")
        coef = self.face_coefficients(rho, open_faces, dt)
        self._assemble(coef, rho, dt)
        src = []
        for a in range(g.ndim):
            # the same floored open fraction as in the coefficients, so that a fluid at rest
            # (u* = g dt balanced by the hydrostatic gradient) stays at rest on solid faces too
            o = np.ones(g.face_shape(a)) if open_faces is None else np.maximum(open_faces[a], OPEN_FLOOR)
            f = o * vel_star[a]
            if solid_flux is not None:
                f = f + solid_flux[a]
            wall = [slice(None)] * g.ndim
            wall[a] = 0
            f[tuple(wall)] = 0.0 if solid_flux is None else solid_flux[a][tuple(wall)]
            if not (a == 0 and self.outlet):
                wall[a] = -1
                f[tuple(wall)] = 0.0 if solid_flux is None else solid_flux[a][tuple(wall)]
            src.append(f)
        b = -divergence(g, src).ravel()
        if self.outlet:
            b_out = np.zeros(g.shape)
            b_out[-1] = 2.0 * coef[0][-1] * p_outlet / g.spacing[0] ** 2
            b += b_out.ravel()
        refactored = self._chol is None or self._stale
        if refactored:
            self._factor()
        p, its = self._pcg(b[:, None], self.last_pressure.reshape(-1, 1), self.tol / dt)
        self._stale = its > self.refactor_after
        p = p.reshape(g.shape)
        self.last_pressure = p
        vel = []
        for a, d in enumerate(g.spacing):
            u = src[a].copy()
            ii = interior(a, g.ndim)
            lo = [slice(None)] * g.ndim
            hi = [slice(None)] * g.ndim
            lo[a] = slice(0, -1)
            hi[a] = slice(1, None)
            u[ii] -= coef[a][ii] * (p[tuple(hi)] - p[tuple(lo)]) / d
            if a == 0 and self.outlet:
                u[-1] -= coef[0][-1] * (p_outlet - p[-1]) / (0.5 * d)
            vel.append(u)
        resid = float(np.max(np.abs(divergence(g, vel))))
        return vel, p, ProjectionStats(its, refactored, resid)

    def solve(self, b: np.ndarray, rtol: float = 1e-4) -> np.ndarray:
        """Solve the matrix of the last :meth:`project` for right-hand sides ``b`` (cell fields stacked on
        a last axis), from a zero start, to a largest residual of ``rtol`` times each one's largest entry:
        the linear response of the pressure to a change of the right-hand side, e.g. of a solid's
        prescribed face flux (:mod:`egress_flow.added_mass`).  Returns the solutions in ``b``'s shape.
        """
        if self._chol is None:
            raise RuntimeError("Projection.solve needs a projection first (no matrix is assembled)")
        cols = np.asarray(b, dtype=float).reshape(self._A.shape[0], -1)
        x, _ = self._pcg(cols, np.zeros_like(cols), rtol * np.max(np.abs(cols), axis=0))
        return x.reshape(np.shape(b))

    def _factor(self) -> None:
        chol, info = dpbtrf(self._band, lower=0)
        if info != 0:
            raise RuntimeError(f"pressure matrix is not positive definite (banded Cholesky info {info})")
        self._chol = chol


def pressure_gradient(grid: Grid, p: np.ndarray, axis: int) -> np.ndarray:
    """Pressure gradient on the interior faces normal to ``axis`` (Pa/m)."""
    lo = [slice(None)] * grid.ndim
    hi = [slice(None)] * grid.ndim
    lo[axis] = slice(0, -1)
    hi[axis] = slice(1, None)
    return (p[tuple(hi)] - p[tuple(lo)]) / grid.spacing[axis]
