"""Hydrostatics and stability of floating sections: Archimedes sizing, GM, exact GZ, capsizing.

This is the buoyancy and stability study of the ride paper (``seeds/001``, "Water surface
analysis", Eqs. 11-12 and Table 4) done with the textbook forms of naval architecture:

- Archimedes' principle, F_B = rho g V = m g (ride paper Eqs. 11-12; Rawson & Tupper,
  "Basic Ship Theory" 5th ed. 2001, chapter "Flotation and trim").
- Metacentric height GM = KB + BM - KG with BM = I_wp / V (Rawson & Tupper, chapter
  "Stability"; Biran, "Ship Hydrostatics and Stability" 2003, chapter "Basic ship
  hydrostatics"). For a box of beam B and draft T: KB = T/2, BM = B^2 / (12 T).
- The righting arm GZ(phi) at constant displacement, computed exactly by clipping the
  section polygon at the inclined waterline that keeps the displaced area (Biran, chapter
  "Statical stability at large angles of heel": cross curves), not by the small-angle
  GM sin(phi). The wall-sided formula GZ = sin(phi) (GM + BM tan^2(phi) / 2) (Rawson &
  Tupper, "Stability"; Biran, same chapter) is the closed form the exact method reproduces
  while the deck edge stays dry and the bilge stays wet.
- The angle of vanishing stability, the static heel under a heeling arm (first crossing of
  the heeling-arm and GZ curves), the capsizing angle (second crossing: beyond it the
  heeling arm exceeds the righting arm) and the dynamic heel under a suddenly applied
  heeling arm (equal areas: the energy balance of dynamical stability, Rawson & Tupper,
  "Stability"; Biran, "Simple models of stability").

Sections are closed polygons in the section plane, counter-clockwise, as (N, 2) arrays of
(y, z) with y to port and z up; the section is prismatic along the third axis, so every
area here is a volume per unit length and BM = I_wp / V holds per unit length. Heel phi is
a right-handed rotation about the longitudinal axis (+x forward): phi > 0 puts starboard
(-y) down. The restoring moment about +x is M_x = -rho g V GZ, so a positive GZ at a
positive heel turns the section back upright.

The polygon primitives (area and centroid, clipping at a line, chords of a line) are
shared with :mod:`egress_flow.hull_geometry`, which applies them to the hull's side
profile in the x-z plane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

# ---------------------------------------------------------------------------- polygons


def as_polygon(points: np.ndarray, name: str = "polygon") -> np.ndarray:
    """Return ``points`` as a float (N, 2) array of a counter-clockwise polygon with N >= 3.

    Raises:
        ValueError: wrong shape, non-finite values, or a polygon that is not counter-clockwise
            with positive area.
    """
    poly = np.asarray(points, dtype=float)
    if poly.ndim != 2 or poly.shape[1] != 2 or poly.shape[0] < 3:
        raise ValueError(f"{name}: shape {poly.shape} is not allowed: expected (N, 2) with N >= 3 vertices")
    if not np.all(np.isfinite(poly)):
        raise ValueError(f"{name}: vertices must be finite numbers")
    area, _, _ = area_centroid(poly)
    if area <= 0.0:
        raise ValueError(f"{name}: signed area {area:g} is not allowed: vertices must run counter-clockwise")
    return poly


def area_centroid(poly: np.ndarray) -> tuple[float, float, float]:
    """Signed area and centroid of a simple polygon (shoelace formula).

    Args:
        poly: (N, 2) vertices; counter-clockwise gives a positive area.

    Returns:
        (area, c0, c1): the signed area and the centroid coordinates; the centroid is
        (nan, nan) when the polygon has no area (e.g. an empty clip).
    """
    if len(poly) < 3:
        return 0.0, float("nan"), float("nan")
    p0, p1 = poly[:, 0], poly[:, 1]
    q0, q1 = np.roll(p0, -1), np.roll(p1, -1)
    cross = p0 * q1 - q0 * p1
    area = 0.5 * float(cross.sum())
    if area == 0.0:
        return 0.0, float("nan"), float("nan")
    c0 = float(((p0 + q0) * cross).sum()) / (6.0 * area)
    c1 = float(((p1 + q1) * cross).sum()) / (6.0 * area)
    return area, c0, c1


def clip_below(poly: np.ndarray, normal: np.ndarray, level: float) -> np.ndarray:
    """The part of a polygon where ``p . normal <= level`` (Sutherland-Hodgman, one half-plane).

    Exact for any simple polygon, convex or not: a non-convex result may carry zero-width
    bridges along the cut, which add nothing to its area, centroid or moments.

    Args:
        poly: (N, 2) polygon vertices.
        normal: (2,) unit normal of the cutting line, pointing out of the kept side.
        level: the line is ``p . normal = level``.

    Returns:
        (M, 2) vertices of the kept part (M = 0 when nothing is kept).
    """
    s = poly @ normal - level
    out: list[np.ndarray] = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        sa, sb = s[i], s[(i + 1) % n]
        if sa <= 0.0:
            out.append(a)
        if (sa <= 0.0) != (sb <= 0.0):
            out.append(a + (b - a) * (sa / (sa - sb)))
    return np.array(out, dtype=float).reshape(-1, 2)


def chords(poly: np.ndarray, normal: np.ndarray, level: float) -> np.ndarray:
    """Intervals where the line ``p . normal = level`` lies inside a polygon.

    The line is parametrised by ``t`` along the tangent ``(-normal[1], normal[0])`` from the
    point ``level * normal``.

    Returns:
        (K, 2) array of [t_start, t_end] intervals, sorted (K = 0 when the line misses).
    """
    tangent = np.array([-normal[1], normal[0]])
    s = poly @ normal - level
    nxt = np.roll(np.arange(len(poly)), -1)
    cross = (s < 0.0) != (s[nxt] < 0.0)
    a, b = poly[cross], poly[nxt[cross]]
    sa, sb = s[cross], s[nxt[cross]]
    pts = a + (b - a) * (sa / (sa - sb))[:, None]
    t = np.sort(pts @ tangent)
    return t.reshape(-1, 2)


# ------------------------------------------------------------------------ Archimedes


def buoyancy_force(volume: float, rho: float, g: float) -> float:
    """Archimedes' buoyancy F_B = rho g V (ride paper Eq. 11, F_B of the displaced volume)."""
    for name, value in (("volume", volume), ("rho", rho), ("g", g)):
        if not value > 0.0:
            raise ValueError(f"{name} = {value!r} is not allowed: expected a positive number")
    return rho * g * volume


def archimedes_depth(mass: float, waterplane_area: float, rho: float) -> float:
    """Submerged depth L of a wall-sided hull from rho A L g = m g (ride paper Eq. 12).

    Args:
        mass: vehicle mass m (kg).
        waterplane_area: waterplane area A (m^2).
        rho: water density (kg/m^3).

    Returns:
        L = m / (rho A) in metres (g cancels).
    """
    for name, value in (("mass", mass), ("waterplane_area", waterplane_area), ("rho", rho)):
        if not value > 0.0:
            raise ValueError(f"{name} = {value!r} is not allowed: expected a positive number")
    return mass / (rho * waterplane_area)


# ------------------------------------------------------------------------- sections


def box_section(beam: float, depth: float) -> np.ndarray:
    """Rectangular section of ``beam`` x ``depth``, keel at z = 0, centreline at y = 0 (CCW)."""
    for name, value in (("beam", beam), ("depth", depth)):
        if not value > 0.0:
            raise ValueError(f"section {name} = {value!r} is not allowed: expected a positive length in m")
    h = 0.5 * beam
    return np.array([[-h, 0.0], [h, 0.0], [h, depth], [-h, depth]])


def box_gm(beam: float, draft: float, kg: float) -> float:
    """Closed-form GM of an upright box: B^2 / (12 T) + T/2 - KG (Rawson & Tupper, "Stability")."""
    if not (beam > 0.0 and draft > 0.0):
        raise ValueError(f"box beam {beam!r} m and draft {draft!r} m must be positive")
    return beam**2 / (12.0 * draft) + 0.5 * draft - kg


_UP = np.array([0.0, 1.0])


def _z_range(poly: np.ndarray) -> tuple[float, float]:
    return float(poly[:, 1].min()), float(poly[:, 1].max())


def draft_for_area(section: np.ndarray, area: float) -> float:
    """Upright waterline height z (above the section's z = 0) whose submerged area is ``area``.

    Raises:
            ValueError: ``area`` not in (0, section area).
    """
    poly = as_polygon(section, "section")
    total, _, _ = area_centroid(poly)
    if not 0.0 < area < total:
        raise ValueError(f"displaced area {area!r} m^2 is not allowed: expected in (0, {total:g}) m^2 (the section's area)")
    lo, hi = _z_range(poly)
    return brentq(lambda z: area_centroid(clip_below(poly, _UP, z))[0] - area, lo, hi, xtol=1e-12)


@dataclass(frozen=True)
class Upright:
    """Upright hydrostatics of a prismatic section at a waterline (per unit length).

    Attributes:
        area: displaced area A = V per unit length (m^2).
        kb: height of the centre of buoyancy above z = 0 (m).
        cb_y: transverse position of the centre of buoyancy (m).
        waterline_beam: total wetted length of the waterline chords (m).
        inertia: second moment of the waterline about its centroid, per unit length (m^3).
        bm: metacentric radius BM = I_wp / V (m).
    """

    area: float
    kb: float
    cb_y: float
    waterline_beam: float
    inertia: float
    bm: float


def upright(section: np.ndarray, waterline: float) -> Upright:
    """Upright hydrostatics of a section at waterline height ``waterline`` (Biran, "Basic ship hydrostatics").

    BM = I / A with I the second moment of the waterline chords about their centroid
    (I = sum (y2^3 - y1^3)/3 - y_c^2 sum (y2 - y1)), which holds for any section, including
    one with several separate hulls at the waterline.
    """
    poly = as_polygon(section, "section")
    sub = clip_below(poly, _UP, waterline)
    area, cy, cz = area_centroid(sub)
    if area <= 0.0:
        raise ValueError(f"waterline {waterline!r} m is not allowed: it leaves the section dry")
    c = chords(poly, _UP, waterline)
    # the tangent of the normal (0, 1) is (-1, 0): chord parameters run along -y
    y1, y2 = np.sort(-c, axis=1).T
    width = float(np.sum(y2 - y1))
    yc = float(np.sum(y2**2 - y1**2)) / (2.0 * width)
    inertia = float(np.sum(y2**3 - y1**3)) / 3.0 - yc**2 * width
    return Upright(area=area, kb=cz, cb_y=cy, waterline_beam=width, inertia=inertia, bm=inertia / area)


def metacentric_height(section: np.ndarray, waterline: float, kg: float) -> float:
    """GM = KB + BM - KG of a section floating upright at ``waterline`` (Rawson & Tupper, "Stability").

    ``kg`` and ``waterline`` are heights above the section's z = 0 (the keel for
    :func:`box_section`).
    """
    up = upright(section, waterline)
    return up.kb + up.bm - kg


def _rotate(poly: np.ndarray, heel: float) -> np.ndarray:
    c, s = np.cos(heel), np.sin(heel)
    return np.column_stack([c * poly[:, 0] - s * poly[:, 1], s * poly[:, 0] + c * poly[:, 1]])


def gz_curve(section: np.ndarray, waterline: float, kg: float, heel: np.ndarray, g_y: float = 0.0) -> np.ndarray:
    """Righting arm GZ(phi) at constant displacement, by exact clipping (Biran, "large angles of heel").

    For each heel the section is rotated by phi about the longitudinal axis, the
    horizontal waterline that keeps the upright displaced area is found by root finding,
    and GZ = y_G - y_B in the earth frame (positive: the buoyancy turns the section back).

    Args:
        section: (N, 2) CCW section polygon (y, z).
        waterline: upright waterline height, which fixes the displacement (m).
        kg: height of the centre of gravity above z = 0 (m).
        heel: heel angles phi (rad), any shape; |phi| <= pi.
        g_y: transverse offset of G from y = 0 (m); zero for a symmetric load.

    Returns:
        GZ (m), the shape of ``heel``.
    """
    poly = as_polygon(section, "section")
    phi = np.asarray(heel, dtype=float)
    if np.any(~np.isfinite(phi)) or np.any(np.abs(phi) > np.pi + 1e-12):
        raise ValueError(f"heel angles must be finite and within [-pi, pi] rad, got range [{phi.min():g}, {phi.max():g}]")
    target = upright(poly, waterline).area
    out = np.empty(phi.shape)
    for idx, angle in np.ndenumerate(phi):
        rot = _rotate(poly, float(angle))
        lo, hi = _z_range(rot)
        level = brentq(lambda z, rot=rot: area_centroid(clip_below(rot, _UP, z))[0] - target, lo, hi, xtol=1e-13)
        _, y_b, _ = area_centroid(clip_below(rot, _UP, level))
        c, s = np.cos(angle), np.sin(angle)
        y_g = c * g_y - s * kg
        out[idx] = y_g - y_b
    return out


def wall_sided_gz(heel: np.ndarray, gm: float, bm: float) -> np.ndarray:
    """Wall-sided formula GZ = sin(phi) (GM + BM tan^2(phi) / 2) (Rawson & Tupper, "Stability").

    Exact for a wall-sided section while the deck edge stays dry and the bilge stays wet.
    """
    phi = np.asarray(heel, dtype=float)
    return np.sin(phi) * (gm + 0.5 * bm * np.tan(phi) ** 2)


def righting_moment(gz: np.ndarray, displaced_volume: float, rho: float, g: float) -> np.ndarray:
    """Moment about +x from gravity and buoyancy at heel phi: M_x = -rho g V GZ (N m).

    Negative for a positive (starboard-down) heel with positive GZ: it turns the hull back.
    """
    return -buoyancy_force(displaced_volume, rho, g) * np.asarray(gz, dtype=float)


# -------------------------------------------------------------- stability criteria


def _crossings(x: np.ndarray, f: np.ndarray, falling: bool) -> list[float]:
    """Linearly interpolated zeros of f(x) where f goes from + to - (``falling``) or - to +."""
    out: list[float] = []
    for i in range(len(x) - 1):
        a, b = f[i], f[i + 1]
        if falling and a > 0.0 >= b or not falling and a < 0.0 <= b:
            out.append(float(x[i] + (x[i + 1] - x[i]) * a / (a - b)))
    return out


def _check_curve(heel: np.ndarray, gz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    x, f = np.asarray(heel, dtype=float), np.asarray(gz, dtype=float)
    if x.ndim != 1 or x.shape != f.shape or len(x) < 2 or np.any(np.diff(x) <= 0.0):
        raise ValueError("heel and gz must be 1-D arrays of one length >= 2 with heel strictly increasing")
    return x, f


def vanishing_stability_angle(heel: np.ndarray, gz: np.ndarray) -> float | None:
    """Angle of vanishing stability: where GZ returns through zero from positive to negative.

    Args:
        heel: increasing heel angles from 0 (rad).
        gz: the righting arm at those angles (m).

    Returns:
        The angle (rad), or None when GZ stays positive over the given range.
    """
    x, f = _check_curve(heel, gz)
    zeros = _crossings(x[1:], f[1:], falling=True)
    return zeros[0] if zeros else None


def loll_angle(heel: np.ndarray, gz: np.ndarray) -> float | None:
    """Angle of loll: where a section unstable upright (GZ < 0 just off zero) finds GZ = 0 rising.

    Args:
        heel: increasing heel angles from 0 (rad).
        gz: the righting arm at those angles (m).

    Returns:
        The angle (rad) at which the section rests, or None when it is stable upright
        (GZ > 0 just off zero) or never recovers over the given range.
    """
    x, f = _check_curve(heel, gz)
    if f[1] >= 0.0:
        return None
    zeros = _crossings(x[1:], f[1:], falling=False)
    return zeros[0] if zeros else None


@dataclass(frozen=True)
class HeelResponse:
    """The response of a section to a steady heeling arm (dynamical stability: Rawson & Tupper, "Stability").

    Attributes:
        static_heel: first angle where GZ rises to the heeling arm (rad); None if it never does.
        capsize_angle: second crossing, where GZ falls below the heeling arm again; beyond it
            the section rolls over (rad); None when no equilibrium exists or GZ stays above.
        dynamic_heel: largest roll under the arm applied suddenly at rest upright, where the
            work of the heeling arm equals the righting energy (rad); None if it capsizes.
        capsizes_static: no static equilibrium within the curve (arm above the GZ maximum).
        capsizes_dynamic: the suddenly applied arm rolls the section past the capsize angle.
    """

    static_heel: float | None
    capsize_angle: float | None
    dynamic_heel: float | None
    capsizes_static: bool
    capsizes_dynamic: bool


def heel_response(heel: np.ndarray, gz: np.ndarray, heeling_arm: float) -> HeelResponse:
    """Static and dynamic heel under a constant heeling arm h = M_heel / (rho g V).

    Args:
        heel: increasing heel angles from 0 (rad), covering the range of interest.
        gz: righting arm at those angles (m).
        heeling_arm: heeling moment divided by the displacement weight (m), >= 0.
    """
    x, f = _check_curve(heel, gz)
    if not heeling_arm >= 0.0:
        raise ValueError(f"heeling arm {heeling_arm!r} m is not allowed: expected >= 0 m")
    excess = f - heeling_arm
    if excess[0] >= 0.0:  # the arm is zero: the start of the curve is the equilibrium
        ups = [float(x[0])]
    else:
        ups = _crossings(x, excess, falling=False)
    if not ups:
        return HeelResponse(None, None, None, capsizes_static=True, capsizes_dynamic=True)
    static = ups[0]
    downs = [a for a in _crossings(x, excess, falling=True) if a > static]
    capsize = downs[0] if downs else None
    if excess[0] >= 0.0:
        return HeelResponse(static, capsize, static, capsizes_static=False, capsizes_dynamic=False)
    # energy E(phi) = int_0^phi (GZ - h) dphi: negative while the arm wins, back through zero
    # (rising) at the dynamic heel, which must come before the capsize angle
    energy = np.concatenate([[0.0], np.cumsum(0.5 * (excess[1:] + excess[:-1]) * np.diff(x))])
    limit = capsize if capsize is not None else float(x[-1])
    dyn = [a for a in _crossings(x, energy, falling=False) if static < a <= limit]
    dynamic = dyn[0] if dyn else None
    return HeelResponse(static, capsize, dynamic, capsizes_static=False, capsizes_dynamic=dynamic is None)
