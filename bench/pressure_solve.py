"""The pressure solvers measured on the wet 25 deg egress's own matrices, on its 180 x 52 grid and finer.

The egress coupling (``bench/flow_step.py``'s ``egress_setup``) is advanced ``--steps`` coupling steps
on each grid; the pressure matrix of the last projection and of the one before are then factorised and
solved by each candidate, on one right-hand side (a projection's) and on three (the added-mass
operator's), to a largest residual of 1e-6 of the right-hand side's largest entry:

* ``cholmod``: the sparse Cholesky factorisation the projection uses (``projection.SparseCholesky``:
  CHOLMOD through cvxopt, its approximate-minimum-degree order and its supernodal/simplicial choice,
  numeric refactorisation on the fixed pattern);
* ``qdldl``: QDLDL's simplicial LDL^T (OSQP's; approximate-minimum-degree order, numeric refactorisation
  on the fixed pattern), which the projection used before, when qdldl is installed (it is not a
  dependency of the project: ``pip install qdldl==0.1.9.post1``);
* ``band``: LAPACK's banded Cholesky factorisation dpbtrf / dpbtrs (cells ordered with the vertical
  index fastest, bandwidth nz), run with one BLAS thread (two contend on the shared 2-core machine);
* ``splu``: SuperLU (scipy) with the minimum-degree order of A^T + A;
* ``pyamg``: smoothed-aggregation algebraic multigrid (V-cycle) as the preconditioner of CG, when
  pyamg is installed (it is not a dependency of the project);
* ``lagged``: CG preconditioned with the CHOLMOD factorisation of the previous step's matrix (what the
  projection does on the steps that do not factorise their own matrix): its iterations and time.

Each figure is the median of ``--repeats`` calls, in milliseconds.

Usage: .venv/bin/python bench/pressure_solve.py [--factors 1 2 3] [--steps 30] [--repeats 5]
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads its BLAS: the banded solver's threads

import argparse
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from flow_step import egress_setup
from scipy.linalg.lapack import dpbtrf, dpbtrs

from egress_flow.projection import SparseCholesky

RTOL = 1e-6


def timed(fn, repeats: int):
    """(median ms, last result) of ``repeats`` calls of ``fn``."""
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times)), out


def cg(A: sp.csr_matrix, b: np.ndarray, apply) -> tuple[np.ndarray, int]:
    """Preconditioned CG from zero on the columns of ``b`` to a largest residual of RTOL of each column's largest entry."""
    lim = RTOL * np.abs(b).max(axis=0)
    x = np.zeros_like(b)
    r = b.copy()
    z = apply(r)
    p = z.copy()
    rz = np.einsum("ij,ij->j", r, z)
    for it in range(1, 500):
        Ap = A @ p
        step = rz / np.einsum("ij,ij->j", p, Ap)
        x += step * p
        r -= step * Ap
        if np.all(np.abs(r).max(axis=0) <= lim):
            return x, it
        z = apply(r)
        rz_new = np.einsum("ij,ij->j", r, z)
        p = z + rz_new / rz * p
        rz = rz_new
    raise RuntimeError("CG did not converge in 500 iterations")


def upper_band(A: sp.csr_matrix, kd: int) -> np.ndarray:
    """LAPACK upper band storage of the symmetric A (ab[kd + i - j, j] = A[i, j], i <= j)."""
    coo = sp.triu(A).tocoo()
    band = np.zeros((kd + 1, A.shape[0]))
    band[kd + coo.row - coo.col, coo.col] = coo.data
    return band


def measure(factor: int, steps: int, repeats: int) -> None:
    coupling, advance = egress_setup(factor)
    projection = coupling.solver.projection
    advance(steps - 1)
    previous = projection._A.copy()  # the bench reads the projection's assembled matrix
    advance(1)
    A = projection._A.copy()
    n, kd = A.shape[0], coupling.solver.grid.shape[1]
    p = coupling.solver.p.ravel()
    z = np.tile(coupling.solver.grid.centres(1), coupling.solver.grid.shape[0])
    b3 = A @ np.column_stack([p, p * z, np.sin(np.arange(n) / 97.0)])
    b1 = b3[:, :1]
    rows = []

    lower = sp.tril(A, format="csc")
    lower.sort_indices()
    cholesky = SparseCholesky(lower)
    t_f, _ = timed(lambda: cholesky.factor(lower.data), repeats)
    rows.append(("cholmod", t_f, timed(lambda: cholesky.solve(b1), repeats)[0],
                 timed(lambda: cholesky.solve(b3), repeats)[0], ""))

    try:
        import qdldl
    except ImportError:
        qdldl = None
    if qdldl is not None:
        upper = sp.triu(A, format="csc")
        ldl = qdldl.Solver(upper, upper=True)
        t_f, _ = timed(lambda: ldl.update(upper, upper=True), repeats)
        solve = lambda r: np.column_stack([ldl.solve(r[:, j]) for j in range(r.shape[1])])  # noqa: E731
        rows.append(("qdldl", t_f, timed(lambda: solve(b1), repeats)[0], timed(lambda: solve(b3), repeats)[0], ""))

    band = upper_band(A, kd)
    t_f, chol = timed(lambda: dpbtrf(band, lower=0)[0], repeats)
    rows.append(("band", t_f, timed(lambda: dpbtrs(chol, b1, lower=0)[0], repeats)[0],
                 timed(lambda: dpbtrs(chol, b3, lower=0)[0], repeats)[0], ""))

    csc = A.tocsc()
    t_f, lu = timed(lambda: spla.splu(csc, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                      options={"SymmetricMode": True}), repeats)
    rows.append(("splu", t_f, timed(lambda: lu.solve(b1), repeats)[0], timed(lambda: lu.solve(b3), repeats)[0], ""))

    try:
        import pyamg
    except ImportError:
        pyamg = None
    if pyamg is not None:
        t_f, ml = timed(lambda: pyamg.smoothed_aggregation_solver(A, max_coarse=500), repeats)
        vcycle = ml.aspreconditioner(cycle="V")
        amg = lambda r: np.column_stack([vcycle @ r[:, j] for j in range(r.shape[1])])  # noqa: E731
        t1, (_, it1) = timed(lambda: cg(A, b1, amg), repeats)
        t3, (_, it3) = timed(lambda: cg(A, b3, amg), repeats)
        rows.append(("pyamg SA + CG", t_f, t1, t3, f"{it1} / {it3} CG iterations, {len(ml.levels)} levels"))

    previous_lower = sp.tril(previous, format="csc")
    previous_lower.sort_indices()  # the same pattern as ``lower``, so its values in the same order
    lagged = SparseCholesky(lower)
    lagged.factor(previous_lower.data)
    t1, (_, it1) = timed(lambda: cg(A, b1, lagged.solve), repeats)
    t3, (_, it3) = timed(lambda: cg(A, b3, lagged.solve), repeats)
    rows.append(("lagged cholmod + CG", 0.0, t1, t3, f"{it1} / {it3} CG iterations"))

    g = coupling.solver.grid
    print(f"x{factor}: {g.shape[0]} x {g.shape[1]} cells, {n} unknowns, after {steps} coupling steps (ms, median of {repeats})")
    print(f"  {'solver':<20} {'factorise':>10} {'solve 1':>9} {'solve 3':>9}")
    for name, f, s1, s3, note in rows:
        print(f"  {name:<20} {f:>10.2f} {s1:>9.2f} {s3:>9.2f}  {note}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--factors", type=int, nargs="+", default=[1, 2, 3], help="grid refinement factors")
    ap.add_argument("--steps", type=int, default=30, help="coupling steps before the matrices are taken")
    ap.add_argument("--repeats", type=int, default=5, help="calls per figure (the median is printed)")
    args = ap.parse_args()
    for f in args.factors:
        measure(f, args.steps, args.repeats)


if __name__ == "__main__":
    main()
