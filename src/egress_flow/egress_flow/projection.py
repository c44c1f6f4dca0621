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
exact sparse Cholesky factorisation (``L L^T`` or ``L D L^T``) of the matrix of an earlier step
(CHOLMOD, Chen, Davis, Hager & Rajamanickam 2008, ACM TOMS 35(3) 22, through
cvxopt, with the approximate-minimum-degree ordering of Amestoy, Davis & Duff
1996; supernodal, dense BLAS kernels on the columns that share a pattern, on the
finer grids where that pays, :data:`SUPERNODAL_FROM`): the
density and solid fields move by a fraction of a cell per step, so the lagged
factorisation is a near-exact inverse and PCG converges in a few iterations;
when a solve needed more than ``refactor_after`` iterations, the next projection
factorises its own matrix first (and then converges in one).  The sparsity
pattern never changes, so the ordering and the symbolic analysis are done once
and a refactorisation is numeric only.  On the wet egress's 180 x 52 grid a
refactorisation costs about as much as QDLDL's LDL^T (Stellato et al. 2020) on
the same ordering, on the 2x and 3x grids 3.6-4.3x less, with about the same cost of
a solve (``bench/pressure_solve.py``; docs/flow.md, "Performance").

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
from cvxopt import cholmod, matrix, spmatrix

from egress_msgs_py.compiled import jit
from egress_msgs_py.errors import ModelError

from .grid import Grid, divergence, face_average, interior

OPEN_FLOOR = 1e-4
"""Smallest open fraction of a face: keeps cells inside solids weakly coupled (matrix non-singular)."""

SUPERNODAL_FROM = 30_000
"""Unknowns from which the factorisation is supernodal rather than simplicial.  Measured on the wet
egress's matrices and the dam break (``bench/pressure_solve.py``, ``bench/flow_step.py --egress``,
``bench/dam_break.py``; docs/flow.md, "Performance"): a supernodal factorisation takes about as long
as a simplicial one on the 180 x 52 grid (9 360 unknowns) and 3.6-4.3x less on the 2x and 3x grids
(37 440 and 84 240), but its triangular solves cost about 1.5x a simplicial one's below a few ten
thousand unknowns (dense kernels called on many small supernodes), and each factorisation serves
four or more solves: the dam break at 6 000 and 24 000 cells ran 1.3 and 1.2 times as fast simplicial
as supernodal, the egress's coupling step on the 2x grid 1.7 times as fast supernodal as with a
simplicial factorisation (QDLDL's; CHOLMOD's simplicial one factorises no faster there)."""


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
        for a in range(grid.ndim):
            lo = [slice(None)] * grid.ndim
            hi = [slice(None)] * grid.ndim
            lo[a] = slice(0, -1)
            hi[a] = slice(1, None)
            i_lo, i_hi = idx[tuple(lo)].ravel(), idx[tuple(hi)].ravel()
            rows += [i_lo, i_hi]
            cols += [i_hi, i_lo]
        rows_all = np.concatenate(rows)
        cols_all = np.concatenate(cols)
        probe = sp.csr_matrix((np.arange(1, rows_all.size + 1, dtype=float), (rows_all, cols_all)), shape=(n, n))
        self._order = probe.data.astype(int) - 1
        self._A = probe.copy()
        lower = sp.tril(probe, format="csc")  # the factorisation's input: the lower triangle, by columns
        lower.sort_indices()
        self._order_lower = lower.data.astype(int) - 1
        self._lower = lower
        self._chol: SparseCholesky | None = None
        self._factored: np.ndarray | None = None  # the lower triangle's values that _chol factorised
        self._stale = False
        vent = [0] * grid.ndim
        vent[-1] = grid.shape[-1] - 1
        self._vent = int(idx[tuple(vent)]) if not outlet else None
        self.last_pressure = np.zeros(grid.shape)

    @property
    def factorises_next(self) -> bool:
        """Whether the next :meth:`project` factorises its own matrix whatever ``exact`` says: the first one,
        or the one after a solve that needed more than ``refactor_after`` iterations."""
        return self._chol is None or self._stale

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
        """Fill the SPD matrix A = -L (L the discrete div(c grad)), as CSR and as its lower triangle (CSC), in place."""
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
        vals = np.concatenate(vals)
        self._A.data[:] = vals[self._order]
        self._lower.data[:] = vals[self._order_lower]

    # ----------------------------------------------------------------- solve
    def _pcg(self, b: np.ndarray, x0: np.ndarray, lim: float | np.ndarray) -> tuple[np.ndarray, int]:
        """Preconditioned CG on each column of ``b`` (cells x right-hand sides), together, until every
        column's largest residual is at most ``lim`` (per column)."""
        A = self._A
        m = b.shape[1]
        lim = np.broadcast_to(np.asarray(lim, dtype=float), (m,))
        x = np.array(x0, dtype=float, order="C")
        r = np.empty_like(x)
        if _residual(A.indptr, A.indices, A.data, np.ascontiguousarray(b, dtype=float), x, r, lim):
            return x, 0
        z = self._precondition(r)
        p = z.copy()
        rz = np.empty(m)
        _cg_direction(r, z, rz, p, True)
        Ap = np.empty_like(x)
        for it in range(1, self.max_iter + 1):
            if _cg_step(A.indptr, A.indices, A.data, p, rz, x, r, Ap, lim):
                return x, it
            z = self._precondition(r)
            _cg_direction(r, z, rz, p, False)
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
        exact: bool = False,
    ) -> tuple[list[np.ndarray], np.ndarray, ProjectionStats]:
        """Project ``vel_star`` onto divergence-free fields honouring solids and boundaries.

        Args:
            vel_star: predicted face velocities (one array per axis); values on wall faces are ignored.
            rho: cell density (kg/m^3).
            dt: time step (s).
            open_faces: open fraction ``1 - phi`` per face, or None without solids.
            solid_flux: ``phi U_solid . e_a`` per face, or None without solids.
            p_outlet: outlet pressure per boundary cell row (shape ``grid.shape[1:]``) when ``outlet``.
            exact: factorise this projection's own matrix first, whatever the lag policy: PCG then
                converges in one iteration, and so do the :meth:`solve` calls that follow on the same
                matrix (the added-mass operator's three).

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
        refactored = self._chol is None or self._stale or exact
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
        """Factorise the assembled matrix (the first time with its ordering and symbolic analysis)."""
        if self._chol is None:
            self._chol = SparseCholesky(self._lower)
        self._chol.factor(self._lower.data)
        self._factored = self._lower.data.copy()

    def __getstate__(self) -> dict:
        """Copies and pickles carry the factorised values instead of the (unpicklable) factorisation."""
        state = self.__dict__.copy()
        state["_chol"] = None
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        if self._factored is not None:
            self._chol = SparseCholesky(self._lower)
            self._chol.factor(self._factored)

    def _precondition(self, r: np.ndarray) -> np.ndarray:
        """The factorised matrix's inverse applied to each column of ``r``."""
        return self._chol.solve(r)


class SparseCholesky:
    """Sparse Cholesky factorisation of a symmetric positive definite matrix of fixed pattern, refactorised on new values.

    CHOLMOD (Chen, Davis, Hager & Rajamanickam 2008) through cvxopt: the fill-reducing ordering
    (approximate minimum degree) and the symbolic analysis of the pattern are done once, in the
    constructor, supernodal (``L L^T``) from :data:`SUPERNODAL_FROM` unknowns and simplicial
    (``L D L^T``) below; :meth:`factor` is the numeric factorisation of new values on that pattern,
    :meth:`solve` the triangular solves.

    Args:
        lower: the lower triangle (diagonal included) as a CSC matrix with sorted indices; its
            pattern is the one factorised, its values are not used.
    """

    def __init__(self, lower: sp.csc_matrix):
        n = lower.shape[0]
        cols = np.repeat(np.arange(n), np.diff(lower.indptr))
        probe = np.arange(1.0, lower.nnz + 1.0)
        self._m = spmatrix(matrix(probe), matrix(lower.indices.astype(int)), matrix(cols), (n, n))
        # cvxopt keeps its own column order of the entries: where each of its entries is in ``lower.data``
        self._order = np.array(self._m.V, dtype=int).ravel() - 1
        options = dict(cholmod.options)
        cholmod.options["supernodal"] = 2 if n >= SUPERNODAL_FROM else 0
        try:
            self._factor = cholmod.symbolic(self._m, uplo="L")
        finally:
            cholmod.options.clear()
            cholmod.options.update(options)

    def factor(self, data: np.ndarray) -> None:
        """Numeric factorisation of the pattern with the values ``data`` (in ``lower.data``'s order).

        The supernodal ``L L^T`` refuses a matrix that is not positive definite (:class:`ModelError`); the
        simplicial ``L D L^T`` does not check its pivots, and a CG preconditioned with it then fails to
        converge (:class:`PressureSolveError`)."""
        self._m.V = matrix(np.asarray(data, dtype=float)[self._order])
        try:
            cholmod.numeric(self._m, self._factor)
        except ArithmeticError as e:
            raise ModelError(f"pressure matrix is not positive definite (CHOLMOD stopped at pivot {e}): "
                             "a face coefficient is not finite and positive") from e

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``A^-1 b`` for each column of ``b`` (cells x right-hand sides)."""
        x = matrix(np.asarray(b, dtype=float))
        cholmod.solve(self._factor, x)
        return np.array(x)


@jit
def _residual(indptr: np.ndarray, indices: np.ndarray, data: np.ndarray, b: np.ndarray, x: np.ndarray,
              r: np.ndarray, lim: np.ndarray) -> bool:
    """``r = b - A x`` (A in CSR; columns of b, x and r are right-hand sides); whether every column's
    largest residual is at most its ``lim``."""
    n, m = b.shape
    worst = np.zeros(m)
    for i in range(n):
        for c in range(m):
            s = 0.0
            for j in range(indptr[i], indptr[i + 1]):
                s += data[j] * x[indices[j], c]
            r[i, c] = b[i, c] - s
            worst[c] = max(worst[c], abs(r[i, c]))
    return np.all(worst <= lim)


@jit
def _cg_step(indptr: np.ndarray, indices: np.ndarray, data: np.ndarray, p: np.ndarray, rz: np.ndarray,
             x: np.ndarray, r: np.ndarray, Ap: np.ndarray, lim: np.ndarray) -> bool:
    """One CG update per column (Hestenes & Stiefel 1952): ``a = r.z / p.Ap``, ``x += a p``,
    ``r -= a Ap`` (a column whose ``p.Ap`` is zero, converged, stays put); whether every column's
    largest residual is then at most its ``lim``."""
    n, m = p.shape
    pap = np.zeros(m)
    for i in range(n):
        for c in range(m):
            s = 0.0
            for j in range(indptr[i], indptr[i + 1]):
                s += data[j] * p[indices[j], c]
            Ap[i, c] = s
            pap[c] += p[i, c] * s
    step = np.zeros(m)
    for c in range(m):
        if pap[c] != 0.0:
            step[c] = rz[c] / pap[c]
    worst = np.zeros(m)
    for i in range(n):
        for c in range(m):
            x[i, c] += step[c] * p[i, c]
            r[i, c] -= step[c] * Ap[i, c]
            worst[c] = max(worst[c], abs(r[i, c]))
    return np.all(worst <= lim)


@jit
def _cg_direction(r: np.ndarray, z: np.ndarray, rz: np.ndarray, p: np.ndarray, first: bool) -> None:
    """The next search direction ``p = z + (r.z / rz) p`` (``p = z`` and only ``rz = r.z`` when ``first``),
    ``rz`` updated to ``r.z``."""
    n, m = r.shape
    rz_new = np.zeros(m)
    for i in range(n):
        for c in range(m):
            rz_new[c] += r[i, c] * z[i, c]
    if first:
        rz[:] = rz_new
        return
    beta = np.zeros(m)
    for c in range(m):
        if rz[c] != 0.0:
            beta[c] = rz_new[c] / rz[c]
    for i in range(n):
        for c in range(m):
            p[i, c] = z[i, c] + beta[c] * p[i, c]
    rz[:] = rz_new


def pressure_gradient(grid: Grid, p: np.ndarray, axis: int) -> np.ndarray:
    """Pressure gradient on the interior faces normal to ``axis`` (Pa/m)."""
    lo = [slice(None)] * grid.ndim
    hi = [slice(None)] * grid.ndim
    lo[axis] = slice(0, -1)
    hi[axis] = slice(1, None)
    return (p[tuple(hi)] - p[tuple(lo)]) / grid.spacing[axis]
