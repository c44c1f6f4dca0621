"""Actuator discs: a propeller as a momentum source of the 2-D flow, per unit span (docs/flow.md,
"Actuator discs").

In the x-z plane a disc is the segment of height 2 r_tip through the shaft axis. Its force is spread
over that segment with the weight of the distance from the axis and over its axial thickness with a
hat kernel, integrated over sub-points of every face near it, multiplied by the water fraction of
the face (a disc out of the water exchanges nothing) and normalised so that the discrete force of a
fully wetted disc equals its thrust exactly. Its advance speed is the inflow sampled ahead of it,
less the disc's own induction there (the effective wake, :mod:`egress_flow.strip_induction`) unless
the total wake is asked for.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from egress_msgs_py.errors import ConfigError, StepInputError

from .grid import Grid, bilinear, face_values
from .propeller import disc_area_fractions, projected_weight
from .strip_induction import axial_induction_factor, effective_advance_speed

SUBSAMPLES = 3
"""Sub-points per axis and face over which a face's share of the disc load is integrated (midpoint
rule on a 3 x 3 lattice of the face's control volume): the disc is two cells across on the default
grid, so the weight and the hat kernel vary across one face; 3 x 3 points resolve that variation
and the force is normalised afterwards, so any count sums to the thrust exactly."""

REACH_MARGIN_CELLS = 2.0
"""Cells added to the disc's reach (tip radius plus half its thickness) when the faces it may load
are chosen: a face's sub-points lie within a third of a cell of the face, so faces beyond the reach
plus a third of a cell carry no load; two cells leave that with room, and a face inside the window
whose sub-points miss the disc only adds zeros."""


@dataclass(frozen=True)
class DiscInput:
    """An actuator disc (propeller) as a momentum source, per unit span.

    In the x-z plane the disc is the segment of height 2 r_tip through the shaft axis,
    perpendicular to ``axis``; its force per unit span is spread over that segment with the
    weight ``loading(s)`` of the distance s from the axis (default: the Abel projection of
    Goldstein's optimum across the span, :func:`egress_flow.propeller.projected_weight`) and
    over the axial ``thickness`` with a hat kernel.

    Attributes:
        name: identifier.
        centre: (x, z) of the disc centre (m).
        axis: unit vector of the thrust on the vehicle (the fluid is pushed the other way).
        r_hub, r_tip: hub and tip radius (m).
        thrust_per_span: thrust on the vehicle along ``axis`` per unit span (N/m), before wetting.
        velocity: (u, w) of the disc centre (m/s), to form the advance speed.
        thickness: axial length over which the force is spread (m); at least one cell is used.
        loading: s -> relative thrust per unit height at distance s from the axis (any scale), or None.
    """

    name: str
    centre: tuple[float, float]
    axis: tuple[float, float]
    r_hub: float
    r_tip: float
    thrust_per_span: float
    velocity: tuple[float, float] = (0.0, 0.0)
    thickness: float = 0.1
    loading: Callable[[np.ndarray], np.ndarray] | None = None

    def __post_init__(self) -> None:
        n = math.hypot(*self.axis)
        if not abs(n - 1.0) < 1e-6:
            raise ConfigError(f"disc {self.name!r}: axis {self.axis!r} is not allowed: expected a unit vector")
        if not 0.0 <= self.r_hub < self.r_tip:
            raise ConfigError(f"disc {self.name!r}: radii hub {self.r_hub!r} m, tip {self.r_tip!r} m are not allowed: "
                              "expected 0 <= hub < tip")
        if not math.isfinite(self.thrust_per_span):
            raise StepInputError(f"disc {self.name!r}: thrust_per_span {self.thrust_per_span!r} N/m is not allowed: "
                                 "expected a finite number")

    def weight(self, s: np.ndarray) -> np.ndarray:
        """Relative load per unit height at distance s from the axis (zero beyond the tip)."""
        s = np.abs(s)
        if self.loading is None:
            table_s, table_w = _goldstein_table(self.r_hub, self.r_tip)
            w = np.interp(s, table_s, table_w)
        else:
            w = self.loading(s)
        return np.where(s <= self.r_tip, w, 0.0)


@functools.lru_cache(maxsize=16)
def _goldstein_table(r_hub: float, r_tip: float) -> tuple[np.ndarray, np.ndarray]:
    """The projected Goldstein weight tabulated on 513 heights (it is evaluated every sub-step)."""
    s = np.linspace(0.0, r_tip, 513)
    return s, projected_weight(s, r_hub, r_tip)


@functools.lru_cache(maxsize=16)
def _advance_bands(half_h: float, r_tip: float) -> tuple[np.ndarray, np.ndarray]:
    """Centres of the 16 sampling bands across a segment of half-height half_h and their disc-area shares."""
    edges = np.linspace(-half_h, half_h, 17)
    return 0.5 * (edges[1:] + edges[:-1]), disc_area_fractions(edges * (r_tip / half_h), r_tip)


@functools.lru_cache(maxsize=16)
def _induction_factor(ahead: float, half_h: float, r_tip: float) -> float:
    """The disc's own induction over its sampling bands, in units of u_d (it depends on geometry only)."""
    s, area = _advance_bands(half_h, r_tip)
    return axial_induction_factor(ahead, s, area, r_tip)


@dataclass
class DiscResult:
    """What the flow tells the caller about one disc after a coupling step."""

    name: str
    inflow_velocity: float
    """Mean fluid velocity along the axis over the sampling segment (m/s)."""
    sampled_advance_speed: float
    """(disc velocity - fluid velocity) . axis over the sampling segment (m/s): the total wake."""
    advance_speed: float
    """The advance speed for J = V_a / (n D) (m/s): the sampled one less the disc's own induction
    there (the effective wake), or the sampled one where the total wake is asked for."""
    wet_fraction: float
    """Loading-weighted water fraction over the disc (0 out of the water, 1 fully submerged)."""
    applied_thrust_per_span: float
    """Thrust actually exchanged with the water (N/m): thrust_per_span * wet_fraction; its reaction goes to the hull."""




def _zero_loading(d: DiscInput, dx: float, dz: float) -> StepInputError:
    """The error for a disc whose loading kernel covers no face of the grid."""
    return StepInputError(f"disc {d.name!r}: its loading is zero on the grid "
                          f"(radius {d.r_tip} m against cells {dx:.3f} x {dz:.3f} m)")

def disc_sources(grid: Grid, face_xz: Sequence[tuple[np.ndarray, np.ndarray]], alpha: np.ndarray, u: np.ndarray,
                 w: np.ndarray, discs: Sequence[DiscInput], advance_ahead: float,
                 advance_height: float, rho_water: float,
                 effective_wake: bool = True) -> tuple[np.ndarray, np.ndarray, list[DiscResult]]:
    """The discs' force densities on the u- and w-faces (N/m^3) and what each disc reports.

    Args:
        grid: the flow grid; face_xz: the (x, z) coordinates of the faces normal to each axis.
        alpha: the water fraction at cell centres; u, w: the face velocities (m/s).
        discs: the discs.
        advance_ahead, advance_height: where the advance speed is sampled, in diameters
            (``flow.disc.advance_ahead`` and ``flow.disc.advance_height``).
        rho_water: the water's density (kg/m^3), for the disc's own induction.
        effective_wake: subtract the disc's own induction from the sampled advance speed
            (``flow.disc.wake`` "effective"); False reports the sampled speed ("total").

    Raises:
        StepInputError: a disc whose loading is zero on the grid (too small against the cells).
    """
    g = grid
    fu = np.zeros(g.face_shape(0))
    fw = np.zeros(g.face_shape(1))
    results = []
    dx, dz = g.spacing
    sub = (np.arange(SUBSAMPLES) + 0.5) / SUBSAMPLES - 0.5
    for d in discs:
        ax, az = d.axis
        tx, tz = -az, ax
        cx, cz = d.centre
        half = max(0.5 * d.thickness, abs(ax) * dx + abs(az) * dz)
        reach = d.r_tip + half + REACH_MARGIN_CELLS * max(dx, dz)
        wet_num = wet_den = 0.0
        for a, (f, comp) in enumerate(((fu, ax), (fw, az))):
            if abs(comp) < 1e-12:
                continue
            X, Z = face_xz[a]
            # the faces within reach form a rectangle of the face array: its index window
            ix = np.nonzero(np.abs(X[:, 0] - cx) <= reach)[0]
            kz = np.nonzero(np.abs(Z[0] - cz) <= reach)[0]
            if ix.size == 0 or kz.size == 0:
                raise _zero_loading(d, dx, dz)
            sel = (slice(ix[0], ix[-1] + 1), slice(kz[0], kz[-1] + 1))
            xs = X[sel].ravel()[:, None, None] + sub[None, :, None] * dx
            zs = Z[sel].ravel()[:, None, None] + sub[None, None, :] * dz
            s_ax = (xs - cx) * ax + (zs - cz) * az
            load = d.weight((xs - cx) * tx + (zs - cz) * tz)
            kern = np.maximum(0.0, 1.0 - np.abs(s_ax) / half) / half
            k = np.mean(load * kern, axis=(1, 2))
            norm = float(np.sum(k)) * g.cell_volume
            if norm <= 0:
                raise _zero_loading(d, dx, dz)
            a_face = face_values(alpha, a)[sel].ravel()
            wet = float(np.sum(k * a_face)) * g.cell_volume / norm
            wet_num += wet * comp**2
            wet_den += comp**2
            f[sel] += (-d.thrust_per_span * comp * k * a_face / norm).reshape(f[sel].shape)
        wet = wet_num / wet_den
        # advance speed: mean inflow over a segment of advance_height * D, advance_ahead * D ahead
        D = 2.0 * d.r_tip
        half_h = 0.5 * advance_height * D
        s, area = _advance_bands(half_h, d.r_tip)
        px = cx + advance_ahead * D * ax + s * tx
        pz = cz + advance_ahead * D * az + s * tz
        us, ws = bilinear(g, u, 0, px, pz), bilinear(g, w, 1, px, pz)
        inflow = float(np.sum(area * (us * ax + ws * az)) / np.sum(area))
        va = (d.velocity[0] * ax + d.velocity[1] * az) - inflow
        applied = d.thrust_per_span * wet
        v_eff = va
        if effective_wake:
            factor = _induction_factor(advance_ahead * D, half_h, d.r_tip)
            v_eff = effective_advance_speed(va, applied, rho_water, d.r_tip, factor)
        results.append(DiscResult(d.name, inflow, va, v_eff, wet, applied))
    return fu, fw, results
