"""Hard substrate: flat ground, a ramp with a sloped part and a horizontal top.

Egress paper section 2.1 (Fig. 3) and section 3.5 items 7-8. The profile z(x) in the world x-z plane
(uniform in y) is the contract's :class:`~egress_msgs_py.ramp_profile.RampProfile`: ground (dry runs
only) before the foot, the slope up to the inflection point, the horizontal top beyond.

The overlap ``d`` of a wheel of radius R with centre c is measured normal to the
surface (section 2.1): ``d = R - dist``, with ``dist`` the distance from c to the
nearest point of a face. The profile has two faces that meet at the ramp foot:

* the ground, the half-line z = z_foot, x <= x_foot (only with
  ``ground_before_foot``; open water lies there otherwise);
* the ramp plate: the slope from the foot up to the inflection point and the
  horizontal top beyond it.

Each face's nearest point is clamped to the face, so a wheel beyond the end of a
face sees that face's end (the foot corner) at the distance |c - corner|, along
the direction (c - corner) / |c - corner|; that equals the face normal where the
perpendicular reaches the end, so the overlap of each face is continuous. At the
concave foot a wheel can press on both faces at once: the overlap is
``d = max(d_ground, d_ramp)`` and the force direction is the overlap-weighted
blend ``(d_g+ n_g + d_r+ n_r) / |...|`` of the two face normals (``d+`` the
positive part), continuous as either overlap crosses zero. At the centre over the
foot, at height h, this gives the geometric ``d = R - h cos θ`` (the slope line is
h cos θ away), where a single line pivoting about the corner gives less.

At the convex inflection point the paper imposes a gradual change of the force
direction for stability (section 3.5 item 8): the ramp plate's angle seen by a
wheel blends from θ to 0 with a C1 smoothstep over a width ``w`` centred on the
corner, and the plate's surface line pivots about the corner, so ``d`` and the
direction are continuous in the wheel position.

Road profiles (:class:`~egress_msgs_py.road_profile.RoadProfile`, flat ground only) give each wheel
the surface of its own track, z_t(x) = z_foot + r_t(x) (left: world y >= 0). The overlap is again
measured normal to the surface, from the profile's nearest point p to the wheel centre c, the root of
``g(x) = (x - x_c) + (z_t(x) - z_c) z_t'(x) = 0`` found by Newton's method from x = x_c (the slope and
curvature of the profile in closed form). With every hollow of the profile wider than the wheel
(radius of curvature >= R, a rule of the schema) g is increasing near the wheel, so the root is
unique. The normal is that of the local slope at p, ``n = (-z_t', 0, 1) / sqrt(1 + z_t'²)``, and
``d = R - n·(c - p)``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from egress_msgs_py.compiled import jit
from egress_msgs_py.ramp_profile import RampProfile, ramp_fields
from egress_msgs_py.road_profile import RoadProfile

NEWTON_TOL_M = 1e-12
"""The road contact's Newton iteration stops once no wheel's nearest point moves more than this, m."""
NEWTON_MAX_ITER = 50


@dataclass(frozen=True)
class Contact:
    """Per-wheel contact geometry (arrays over wheels).

    Attributes:
        overlap: d, m (positive when the wheel overlaps the substrate, else <= 0).
        normal: unit normal away from the substrate, world, shape (n, 3).
        tangent: unit tangent along the surface pointing uphill / forward (+x side), shape (n, 3).
        point: centre of the footprint: the point at R - d from the wheel centre along -normal, world, (n, 3).
        in_contact: overlap > 0 with a face that exists.
    """

    overlap: np.ndarray
    normal: np.ndarray
    tangent: np.ndarray
    point: np.ndarray
    in_contact: np.ndarray


@jit
def _smoothstep(u: np.ndarray) -> np.ndarray:
    u = np.minimum(np.maximum(u, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


@jit
def _clamped_to_end(x: np.ndarray, z: np.ndarray, dist: np.ndarray, nx: np.ndarray, nz: np.ndarray,
                    beyond: np.ndarray, end_x: float, end_z: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance and unit direction from a face to points (x, z), where the points ``beyond`` its end
    (the perpendicular misses the face) see the end point instead of the face line."""
    rx, rz = x - end_x, z - end_z
    r = np.maximum(np.hypot(rx, rz), 1e-12)
    return (np.where(beyond, r, dist), np.where(beyond, rx / r, nx), np.where(beyond, rz / r, nz))


@jit
def _ramp_face(x: np.ndarray, z: np.ndarray, angle_rad: float, foot_x: float, foot_z: float, inflection_x: float,
               top_z: float, transition: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance and direction (n_x, n_z) of points from the ramp plate, with the smoothed inflection point."""
    if angle_rad == 0.0:   # flat: the plate is the half-line z = z_foot from the foot on
        dist, nx, nz = z - foot_z, np.zeros_like(x), np.ones_like(x)
        return _clamped_to_end(x, z, dist, nx, nz, x < foot_x, foot_x, foot_z)
    w = max(transition, 1e-9)
    angle = angle_rad * (1.0 - _smoothstep((x - (inflection_x - w / 2)) / w))
    nx, nz = -np.sin(angle), np.cos(angle)
    dist = nx * (x - inflection_x) + nz * (z - top_z)   # from the surface line pivoting about the inflection point
    beyond = x - nx * dist < foot_x                      # the perpendicular lands below the foot: off the plate
    return _clamped_to_end(x, z, dist, nx, nz, beyond, foot_x, foot_z)


@jit
def _ground_face(x: np.ndarray, z: np.ndarray, foot_x: float, foot_z: float
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance and direction of points from the ground half-line before the foot."""
    dist, nx, nz = z - foot_z, np.zeros_like(x), np.ones_like(x)
    return _clamped_to_end(x, z, dist, nx, nz, x > foot_x, foot_x, foot_z)


@jit
def _ramp_contact(c: np.ndarray, radius: float, angle_rad: float, foot_x: float, foot_z: float, inflection_x: float,
                  top_z: float, transition: float, ground_before_foot: bool
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Overlap, normal, tangent and footprint centre of :meth:`Substrate.contact` on the ramp profile (the
    larger overlap of the two faces at the foot, the overlap-weighted direction; module docstring)."""
    x, z = c[:, 0], c[:, 2]
    dist_r, nx_r, nz_r = _ramp_face(x, z, angle_rad, foot_x, foot_z, inflection_x, top_z, transition)
    d_r = radius - dist_r
    if ground_before_foot:
        dist_g, nx_g, nz_g = _ground_face(x, z, foot_x, foot_z)
        d_g = radius - dist_g
    else:
        d_g, nx_g, nz_g = np.full_like(x, -np.inf), np.zeros_like(x), np.ones_like(x)
    overlap = np.maximum(d_g, d_r)
    w_g, w_r = np.maximum(d_g, 0.0), np.maximum(d_r, 0.0)
    free = (w_g + w_r) == 0.0                      # no contact: the direction of the nearer face
    w_g = np.where(free, (d_g >= d_r) * 1.0, w_g)
    w_r = np.where(free, (d_r > d_g) * 1.0, w_r)
    nx, nz = w_g * nx_g + w_r * nx_r, w_g * nz_g + w_r * nz_r
    norm = np.hypot(nx, nz)
    return (overlap, *_frame(c, radius, overlap, nx / norm, nz / norm))


@jit
def _frame(c: np.ndarray, radius: float, overlap: np.ndarray, nx: np.ndarray, nz: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Normal (n_x, 0, n_z), tangent (n_z, 0, -n_x) and footprint centre c - normal (R - d) of wheels at ``c``."""
    normal, tangent = np.zeros((c.shape[0], 3)), np.zeros((c.shape[0], 3))
    normal[:, 0], normal[:, 2] = nx, nz
    tangent[:, 0], tangent[:, 2] = nz, -nx
    point = c - normal * np.expand_dims(radius - overlap, 1)
    return normal, tangent, point


@dataclass(frozen=True)
class Substrate(RampProfile):
    """The ramp profile as a hard substrate: the profile with the contact's rounding of the inflection
    point and what lies before the foot, or flat ground with a road profile per wheel track.

    Args:
        angle_rad, foot_x, foot_z, height: the :class:`~egress_msgs_py.ramp_profile.RampProfile`.
        transition: width w of the gradual direction change at the inflection point, m.
        ground_before_foot: True for dry runs (ground before the foot); False when
            open water lies before the ramp (no substrate there).
        road: the road profile of each wheel track (module docstring).

    Raises:
        ValueError: the profile's, or a negative width or a slope shorter (in x) than half the
            transition width (:meth:`~egress_msgs_py.ramp_profile.RampProfile.check_transition`), or a
            road on anything but flat ground with ground before the foot.
    """

    transition: float
    ground_before_foot: bool = True

    def __post_init__(self) -> None:
        super().__post_init__()
        self.check_transition(self.transition)
        if not self.road.is_flat and (self.angle_rad != 0.0 or not self.ground_before_foot):
            raise ValueError("a road profile is not allowed on a ramp or before open water: expected flat ground "
                             "with ground before the foot")

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> Substrate:
        """The substrate of a validated parameter dict (``substrate.*`` of ``params.core``)."""
        return cls(**ramp_fields(p), road=RoadProfile.from_params(p), transition=p["substrate.transition_m"],
                   ground_before_foot=p["substrate.ground_before_foot"])

    def _ramp_face(self, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Distance and direction (n_x, n_z) of points from the ramp plate (:func:`_ramp_face`)."""
        return _ramp_face(x, z, *self._plate)

    @cached_property
    def _plate(self) -> tuple[float, float, float, float, float, float]:
        """The ramp plate's arguments of :func:`_ramp_face` after the points."""
        return (float(self.angle_rad), float(self.foot_x), float(self.foot_z), float(self.inflection_x),
                float(self.top_z), float(self.transition))

    def plate_overlap(self, centres: np.ndarray, radius: float) -> np.ndarray:
        """Overlap of round wheels of ``radius`` at ``centres`` (n, 3) with the ramp plate alone, m.

        The ground before the foot is left out: positive where a wheel presses on the slope or the
        top, whatever the ground does (the face that :meth:`contact` blends in at the foot).
        """
        c = np.atleast_2d(np.asarray(centres, dtype=float))
        return radius - self._ramp_face(c[:, 0], c[:, 2])[0]

    def contact(self, centres: np.ndarray, radius: float) -> Contact:
        """Contact geometry of round wheels of ``radius`` with centres ``centres`` (n, 3), world.

        Implements the overlap d of section 2.1 (normal to the substrate) as the larger
        overlap of the two faces at the ramp foot with the overlap-weighted force
        direction, and the smoothed force direction at the inflection point of
        section 3.5 item 8 (module docstring).
        """
        c = np.atleast_2d(np.asarray(centres, dtype=float))
        if not self.road.is_flat:
            return self._road_contact(c, radius)
        overlap, normal, tangent, point = _ramp_contact(c, float(radius), *self._plate, bool(self.ground_before_foot))
        return Contact(overlap=overlap, normal=normal, tangent=tangent, point=point, in_contact=overlap > 0)

    def _road_contact(self, c: np.ndarray, radius: float) -> Contact:
        """Contact of each wheel with its own track's profile (module docstring)."""
        x, y, z = c[:, 0], c[:, 1], c[:, 2]
        xp = x.copy()
        for _ in range(NEWTON_MAX_ITER):
            r, dr, ddr = self.road.heights(xp, y)
            below = self.foot_z + r - z                    # z_t(x_p) - z_c
            g = (xp - x) + below * dr
            slope2 = 1.0 + dr * dr
            # g' = 1 + z_t'^2 + (z_t - z_c) z_t'': positive near a wheel whose hollows are wider than it;
            # kept >= (1 + z_t'^2) / 2 so that a wheel far above a hollow (out of contact) still converges
            step = np.clip(g / np.maximum(slope2 + below * ddr, 0.5 * slope2), -radius, radius)
            if np.max(np.abs(step)) <= NEWTON_TOL_M:    # converged: keep x_p and its heights
                break
            xp = xp - step
        norm = np.sqrt(1.0 + dr * dr)
        nx, nz = -dr / norm, 1.0 / norm
        overlap = radius - (nx * (x - xp) + nz * (z - self.foot_z - r))
        return _contact(c, radius, overlap, nx, nz)


def _contact(c: np.ndarray, radius: float, overlap: np.ndarray, nx: np.ndarray, nz: np.ndarray) -> Contact:
    """The :class:`Contact` of wheels at centres ``c`` with ``overlap`` along the unit normals (n_x, 0, n_z)."""
    normal, tangent, point = _frame(c, float(radius), overlap, nx, nz)
    return Contact(overlap=overlap, normal=normal, tangent=tangent, point=point, in_contact=overlap > 0)
