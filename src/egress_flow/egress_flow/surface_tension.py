"""Surface tension as a continuum surface force (CSF), balanced-force form.

Brackbill, Kothe & Zemach (1992, J. Comput. Phys. 100, eq. 13):
``f = sigma kappa grad(alpha)``, with the curvature
``kappa = -div( grad(alpha~) / |grad(alpha~)| )`` of a smoothed volume fraction
``alpha~`` (one pass of the 1-2-1 filter per axis).  The force is evaluated on
the faces with the same difference of alpha the pressure gradient uses, so a
circular drop at rest is held by the Laplace jump ``sigma kappa`` without a
force imbalance of the discretisation itself (Francois et al. 2006, J.
Comput. Phys. 213, "balanced-force algorithm").  Curvature at a face is the
mean over the two adjacent cells weighted by alpha (1 - alpha), which
favours the cell the interface passes closest to the centre of.
"""

from __future__ import annotations

import numpy as np

from .grid import Grid, edge_pad

INTERFACE_BAND = 1e-6
"""Cells whose water fraction lies within INTERFACE_BAND of 0 or 1 count as empty or full: the
geometric VOF leaves round-off residues (of order 1e-15, :mod:`egress_flow.vof`) in the cells it fills
or empties, and a curvature and a CSF force there would belong to no surface. The value is safe: it is
far above those residues, and the water it leaves out, a film of 1e-6 of a cell (0.25 um on the
default 0.25 m cells), carries no surface force worth resolving."""


def interface_cells(alpha: np.ndarray) -> np.ndarray:
    """Where the free surface passes: the cells whose water fraction is inside the :data:`INTERFACE_BAND`."""
    return (alpha > INTERFACE_BAND) & (alpha < 1.0 - INTERFACE_BAND)


def smooth(alpha: np.ndarray) -> np.ndarray:
    """One pass of the separable 1-2-1 filter (edge values repeated)."""
    p = edge_pad(alpha)
    a = 0.25 * (p[:-2] + 2.0 * p[1:-1] + p[2:])
    return 0.25 * (a[:, :-2] + 2.0 * a[:, 1:-1] + a[:, 2:])


def curvature(grid: Grid, alpha: np.ndarray) -> np.ndarray:
    """Interface curvature kappa at cell centres (1/m; positive for a water drop); zero away from interfaces."""
    dx, dz = grid.spacing
    p = edge_pad(smooth(alpha))
    # gradient at cell corners
    gx = 0.5 * ((p[1:, 1:] - p[:-1, 1:]) + (p[1:, :-1] - p[:-1, :-1])) / dx
    gz = 0.5 * ((p[1:, 1:] - p[1:, :-1]) + (p[:-1, 1:] - p[:-1, :-1])) / dz
    mag = np.sqrt(gx**2 + gz**2)
    ok = mag > 1e-8 / min(dx, dz)
    nx = np.where(ok, gx / np.where(ok, mag, 1.0), 0.0)
    nz = np.where(ok, gz / np.where(ok, mag, 1.0), 0.0)
    div = 0.5 * ((nx[1:, 1:] - nx[:-1, 1:]) + (nx[1:, :-1] - nx[:-1, :-1])) / dx + 0.5 * (
        (nz[1:, 1:] - nz[1:, :-1]) + (nz[:-1, 1:] - nz[:-1, :-1])
    ) / dz
    # the interior cells of the padded array are the grid cells
    kappa = -div
    return np.where(interface_cells(alpha), kappa, 0.0)


def csf_force(grid: Grid, alpha: np.ndarray, sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """CSF force density on the u- and w-faces (N/m^3); zero on boundary faces.

    Evaluated on the index window of the interface cells plus a margin of four cells (the force
    vanishes elsewhere), which makes it cheap for a free surface spanning a few rows.
    """
    fu = np.zeros(grid.face_shape(0))
    fw = np.zeros(grid.face_shape(1))
    band = interface_cells(alpha)
    if sigma == 0.0 or not band.any():
        return fu, fw
    rows = np.nonzero(band.any(axis=1))[0]
    cols = np.nonzero(band.any(axis=0))[0]
    i0, i1 = max(rows[0] - 4, 0), min(rows[-1] + 5, grid.shape[0])
    k0, k1 = max(cols[0] - 4, 0), min(cols[-1] + 5, grid.shape[1])
    sub = Grid((i1 - i0, k1 - k0), grid.spacing)
    su, sw = _csf_window(sub, alpha[i0:i1, k0:k1], sigma)
    fu[i0 + 1 : i1, k0:k1] = su[1:-1]
    fw[i0:i1, k0 + 1 : k1] = sw[:, 1:-1]
    return fu, fw


def _csf_window(grid: Grid, alpha: np.ndarray, sigma: float) -> tuple[np.ndarray, np.ndarray]:
    fu = np.zeros(grid.face_shape(0))
    fw = np.zeros(grid.face_shape(1))
    kappa = curvature(grid, alpha)
    has = alpha * (1.0 - alpha)
    for axis, f in ((0, fu), (1, fw)):
        lo = [slice(None)] * 2
        hi = [slice(None)] * 2
        lo[axis] = slice(0, -1)
        hi[axis] = slice(1, None)
        lo, hi = tuple(lo), tuple(hi)
        n = has[lo] + has[hi]
        k_f = np.where(n > 0, (has[lo] * kappa[lo] + has[hi] * kappa[hi]) / np.where(n > 0, n, 1.0), 0.0)
        grad = (alpha[hi] - alpha[lo]) / grid.spacing[axis]
        inner = [slice(None)] * 2
        inner[axis] = slice(1, -1)
        f[tuple(inner)] = sigma * k_f * grad
    return fu, fw
