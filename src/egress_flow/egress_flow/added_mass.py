"""The added-mass operator of an immersed body, measured from the projection of the step it moves in.

In the projection of :mod:`egress_flow.projection` the pressure is linear in the solids' prescribed
face fluxes ``s = phi U_solid``: a change dU of a body's rigid velocity (u, w, q) changes the
right-hand side by ``-div(phi dU)`` and the pressure by ``dp = A^-1 (-div(phi dU))`` with the step's
own matrix ``A = -div(o dt / rho_f grad)``.  That pressure acts over the sub-step ``h``, so the
body receives the impulse ``h F(dp)`` with ``F`` the surface pressure load of
:class:`egress_flow.immersed.SurfaceSamples`; the added-mass matrix per unit span is therefore::

    M_a[:, j] = -h F(dp_j) / dU_j,      rows (F_x, F_z, M_y), columns (u, w, q),

the discrete counterpart of the potential-flow added mass ``rho \\int phi_j n_i dS`` (Newman,
*Marine Hydrodynamics*, 1977, sec. 4.13): the impulsive pressure of a velocity change is the
potential-flow pressure, and gravity, advection and viscosity, which act over the whole sub-step, do
not enter it.  It is the exact linear response of the flow's hull load to the body's velocity over
that projection — the same density, solid fractions, walls, ramp plate and free surface — so it
holds near a wall (where the squeezed gap makes it many times the open-water value) and while the
body leaves the water (where it falls to zero with the wetted surface) without a separate probe of
the flow.  The caller's implicit added-mass correction
``(M + M_a) a^{n+1} = F^n + M_a a^n`` (:mod:`egress_flow.rigid_body`) with the operator of the same
step then cancels the flow's reaction to the acceleration exactly, which is what keeps a body light
against the water it moves stable (Causin, Gerbeau & Nobile 2005, CMAME 194: a partitioned scheme
with a mismatched added mass amplifies errors by ``(M_a - M_a*) / (M + M_a*)`` per step).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .grid import Grid, divergence
from .immersed import SurfaceSamples
from .projection import Projection

SOLVE_RTOL = 1e-4
"""Largest residual left in the operator's pressure solves, relative to the right-hand side's largest entry:
the operator then holds to about that relative accuracy (checked against full probes of the flow to 0.4 %),
far inside what the correction needs (it is stable for errors up to the body's own mass)."""

BodyFaces = Sequence[tuple[tuple[slice, slice], np.ndarray]]
"""Per face axis: the index window of a body's faces and its solid fraction phi there (zero where another
solid's fraction is the larger, as in the projection)."""


def added_mass_operator(grid: Grid, projection: Projection, h: float, pose: tuple[float, float, float],
                        faces: BodyFaces, face_xz: Sequence[tuple[np.ndarray, np.ndarray]],
                        samples: SurfaceSamples) -> np.ndarray:
    """Added-mass matrix (3 x 3, per unit span: kg/m, kg, kg m) of a body at ``pose`` in the last projection.

    Args:
        grid: the grid.
        projection: the projection whose matrix (of the sub-step of length ``h``) was assembled last.
        h: that sub-step (s).
        pose: the body's pose in that sub-step.
        faces: its face windows and solid fractions (:data:`BodyFaces`).
        face_xz: the face coordinates (X, Z) per axis.
        samples: the body's surface samples at ``pose``, those of its load (:func:`egress_flow.immersed.surface_load`).
    """
    px, pz, _ = pose
    rhs = np.zeros((*grid.shape, 3))
    for j in range(3):
        flux = [np.zeros(grid.face_shape(a)) for a in range(2)]
        for a, (win, phi) in enumerate(faces):
            if phi.size == 0:
                continue
            X, Z = face_xz[a]
            if j == 2:  # unit pitch rate: (q r_z, -q r_x) about the reference point
                vel = Z[win] - pz if a == 0 else -(X[win] - px)
            else:
                vel = 1.0 if a == j else 0.0
            flux[a][win] = phi * vel
        rhs[..., j] = -divergence(grid, flux)
    if not np.any(rhs):
        return np.zeros((3, 3))  # the body covers no face of the grid
    dp = projection.solve(rhs, SOLVE_RTOL)
    return np.column_stack([-h * samples.pressure_load(grid, dp[..., j]) for j in range(3)])
