"""Geometric, mass-conserving VOF advection: PLIC with directional splitting.

Interface reconstruction: piecewise-linear (PLIC) with Youngs' normal
(Youngs 1982, "Time-dependent multi-material flow with large fluid
distortion"), ``m = -grad(alpha)`` from the 3x3 block of cells, and the line
constant from the analytic volume/line relations of Scardovelli & Zaleski
(2000, J. Comput. Phys. 164, eqs. 2.10-2.12 in 2-D).

Advection: operator split, one sweep per axis with the order alternated each
step (Strang-like), in the conservative form of Weymouth & Yue (2010, J.
Comput. Phys. 229, eq. 9)::

    alpha <- alpha - (F_{+} - F_{-}) + c_c (C_{+} - C_{-}),

``F`` the geometric PLIC volume flux through a face over the step (in units
of the cell volume), ``C = u dt / h`` the face Courant number and
``c_c = H(alpha^n - 1/2)`` the cell-centred indicator frozen over the sweeps.
For a divergence-free velocity the divergence terms cancel over the sweeps,
so water volume is conserved to the projection tolerance, and alpha stays in
[0, 1] for face Courant numbers up to 1/2 (Weymouth & Yue 2010, section 3).
Round-off excursions (order 1e-15) are clipped.

Boundaries: walls carry no flux; at a pressure outlet (x-max) outflow carries
the donor cell's reconstructed volume and inflow the far-field water fraction
of the row (flat free surface at the outlet level).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .grid import Grid, diff, edge_pad

EPS = 1e-12
"""Volume fractions within EPS of 0 or 1 are treated as full/empty cells (no reconstruction)."""


def line_volume(m1: np.ndarray, m2: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    """Area fraction of the unit square under the line ``m1 x + m2 z <= alpha`` (any signs of m1, m2).

    Scardovelli & Zaleski (2000), eq. 2.10 with the reflections of their section 2.
    """
    a = alpha - np.minimum(m1, 0.0) - np.minimum(m2, 0.0)
    m1 = np.abs(m1)
    m2 = np.abs(m2)
    s = m1 + m2
    s_safe = np.where(s > 0, s, 1.0)
    a = a / s_safe
    lo = np.minimum(m1, m2) / s_safe
    hi = 1.0 - lo
    a_c = np.clip(a, 0.0, 1.0)
    flat = lo < 1e-12
    lo_safe = np.where(flat, 1.0, lo)
    v = (a_c**2 - np.maximum(a_c - lo, 0.0) ** 2 - np.maximum(a_c - hi, 0.0) ** 2) / (2.0 * lo_safe * hi)
    v = np.where(flat, a_c, v)
    return np.where(s > 0, np.clip(v, 0.0, 1.0), np.where(alpha >= 0, 1.0, 0.0))


def line_constant(m1: np.ndarray, m2: np.ndarray, vol: np.ndarray) -> np.ndarray:
    """Line constant ``alpha`` of ``m1 x + m2 z = alpha`` cutting volume fraction ``vol`` from the unit square.

    Inverse of :func:`line_volume` (Scardovelli & Zaleski 2000, eq. 2.12); ``|m1| + |m2| = 1`` expected.
    """
    a1 = np.abs(m1)
    a2 = np.abs(m2)
    lo = np.minimum(a1, a2)
    hi = np.maximum(a1, a2)
    v1 = lo / (2.0 * np.where(hi > 0, hi, 1.0))
    root_lo = np.sqrt(2.0 * lo * hi * vol)
    mid = vol * hi + 0.5 * lo
    root_hi = 1.0 - np.sqrt(2.0 * lo * hi * np.maximum(1.0 - vol, 0.0))
    a = np.where(vol <= v1, root_lo, np.where(vol <= 1.0 - v1, mid, root_hi))
    a = np.where(lo < 1e-12, vol, a)
    return a + np.minimum(m1, 0.0) + np.minimum(m2, 0.0)


def youngs_normal(alpha_pad: np.ndarray, ii: np.ndarray, kk: np.ndarray, dx: float, dz: float) -> tuple[np.ndarray, np.ndarray]:
    """Youngs' normal ``-grad(alpha)`` of cells (ii, kk), scaled to the unit cell and normalised to |m1| + |m2| = 1.

    Args:
        alpha_pad: alpha with one edge-padded ghost layer.
        ii, kk: cell indices (unpadded).
        dx, dz: cell size.
    """
    i = ii + 1
    k = kk + 1
    A = alpha_pad
    gx = (
        A[i + 1, k + 1] + 2.0 * A[i + 1, k] + A[i + 1, k - 1] - A[i - 1, k + 1] - 2.0 * A[i - 1, k] - A[i - 1, k - 1]
    ) / (8.0 * dx)
    gz = (
        A[i + 1, k + 1] + 2.0 * A[i, k + 1] + A[i - 1, k + 1] - A[i + 1, k - 1] - 2.0 * A[i, k - 1] - A[i - 1, k - 1]
    ) / (8.0 * dz)
    m1 = -gx * dx
    m2 = -gz * dz
    s = np.abs(m1) + np.abs(m2)
    none = s < 1e-14
    s = np.where(none, 1.0, s)
    return np.where(none, 1.0, m1 / s), np.where(none, 0.0, m2 / s)


class Advected(NamedTuple):
    """One step of VOF advection."""

    alpha: np.ndarray
    """The water fraction at the end of the step."""
    order: tuple[int, ...]
    """The axes in the order they were swept."""
    flux: list[np.ndarray]
    """Water volume through the faces normal to each axis during its sweep (cell-volume units)."""
    courant: list[np.ndarray]
    """Face Courant numbers ``u dt / h`` per axis (the volume through each face, water and air)."""
    indicator: np.ndarray
    """``c_c = H(alpha^n - 1/2)``, the cells' weight of the sweeps' divergence terms."""


class VofAdvection:
    """Split PLIC advection of the water volume fraction on a 2-D MAC grid.

    Args:
        grid: the grid.
        outlet_alpha: far-field water fraction per cell row at the x-max pressure outlet, or None for a wall.
    """

    def __init__(self, grid: Grid, outlet_alpha: np.ndarray | None = None):
        if grid.ndim != 2:
            raise ValueError(f"VOF advection is implemented for 2-D grids, got {grid.ndim} axes")
        self.grid = grid
        self.outlet_alpha = outlet_alpha
        self.sweep = 0
        self.boundary_inflow = 0.0
        """Net water volume (m^3 per unit span) that entered through the outlet since construction."""

    def _fluxes(self, alpha: np.ndarray, vel: np.ndarray, dt: float, axis: int) -> tuple[np.ndarray, np.ndarray]:
        """Water volume flux (cell-volume units) and Courant number on every face normal to ``axis``."""
        g = self.grid
        h = g.spacing[axis]
        courant = vel * dt / h
        flux = np.zeros_like(vel)
        # interior faces: donor is the lower-index cell when velocity > 0
        c_int = courant[1:-1] if axis == 0 else courant[:, 1:-1]
        lower = alpha[:-1] if axis == 0 else alpha[:, :-1]
        upper = alpha[1:] if axis == 0 else alpha[:, 1:]
        pos = c_int > 0
        donor = np.where(pos, lower, upper)
        f = donor * c_int
        shp = c_int.shape
        outlet = axis == 0 and self.outlet_alpha is not None
        fi, fk = np.nonzero((donor > EPS) & (donor < 1.0 - EPS) & (c_int != 0.0))
        p = pos[fi, fk]
        if axis == 0:
            ci, ck = fi + np.where(p, 0, 1), fk
        else:
            ci, ck = fi, fk + np.where(p, 0, 1)
        cs = c_int[fi, fk]
        if outlet:
            # the outlet faces' outflow is reconstructed in the same call as the interior faces
            c_out = courant[-1]
            out = c_out > 0
            f_out = np.where(out, alpha[-1] * c_out, self.outlet_alpha * c_out)
            ks = np.nonzero(out & (alpha[-1] > EPS) & (alpha[-1] < 1.0 - EPS))[0]
            n_int = ci.size
            if ks.size:
                ci = np.concatenate([ci, np.full(ks.size, shp[0])])
                ck = np.concatenate([ck, ks])
                cs = np.concatenate([cs, c_out[ks]])
        if ci.size:
            plic = self._plic_flux(alpha, edge_pad(alpha), ci, ck, cs, axis)
            if outlet:
                f[fi, fk] = plic[:n_int]
                f_out[ks] = plic[n_int:]
            else:
                f[fi, fk] = plic
        if axis == 0:
            flux[1:-1] = f
        else:
            flux[:, 1:-1] = f
        if outlet:
            flux[-1] = f_out
        return flux, courant

    def _plic_flux(self, alpha: np.ndarray, pad: np.ndarray, ci: np.ndarray, ck: np.ndarray, c: np.ndarray,
                   axis: int) -> np.ndarray:
        """Signed PLIC flux (cell-volume units) out of donor cells (ci, ck) through the face swept with Courant ``c``.

        ``pad`` is alpha with one edge-padded ghost layer (for the normals).
        """
        g = self.grid
        m1, m2 = youngs_normal(pad, ci, ck, g.spacing[0], g.spacing[1])
        vol = alpha[ci, ck]
        a = line_constant(m1, m2, vol)
        ca = np.abs(c)
        mn, mt = (m1, m2) if axis == 0 else (m2, m1)
        # positive velocity: the swept region is the upper end [1 - ca, 1] of the donor along the axis
        shift = np.where(c > 0, mn * (1.0 - ca), 0.0)
        return c * line_volume(mn * ca, mt, a - shift)

    def advect(self, alpha: np.ndarray, vel: list[np.ndarray], dt: float) -> Advected:
        """Advance alpha by ``dt`` with face velocities ``vel`` (divergence-free): the new field and the face fluxes."""
        g = self.grid
        cc = (alpha > 0.5).astype(float)
        order = (0, 1) if self.sweep % 2 == 0 else (1, 0)
        self.sweep += 1
        a = alpha.copy()
        fluxes: list[np.ndarray] = [np.empty(0)] * len(vel)
        courants: list[np.ndarray] = [np.empty(0)] * len(vel)
        for axis in order:
            flux, courant = self._fluxes(a, vel[axis], dt, axis)
            fluxes[axis], courants[axis] = flux, courant
            div_f = diff(flux, axis)
            div_c = diff(courant, axis)
            a = a - div_f + cc * div_c
            if axis == 0 and self.outlet_alpha is not None:
                self.boundary_inflow -= float(np.sum(flux[-1])) * g.cell_volume
            np.clip(a, 0.0, 1.0, out=a)
        return Advected(a, order, fluxes, courants, cc)
