"""The paths of the handling manoeuvres: the ISO 3888-1 double lane change course and a circle.

Shared by the vehicle's path-following driver (the centre line it follows), the ``handling`` outcome
(the lanes, the cones and the path deviation) and the report (the course drawn with its cones).

ISO 3888-1 (double lane change, the left-turn variant) in world coordinates with the course entry at
``x0`` and the entry lane's centre line at ``y0``; ``w`` is the vehicle width:

========  =========  =========================  ======================================
section   length, m  lane width, m              lane centre, y - y0
========  =========  =========================  ======================================
1         15         1.1 w + 0.25               0
2         30         (free: the lane change)
3         25         1.2 w + 0.25               offset (3.5)
4         25         (free: the return)
5         15         1.3 w + 0.25               ((1.3 w + 0.25) - (1.1 w + 0.25)) / 2
========  =========  =========================  ======================================

Section 5's lane shares its right-hand boundary with section 1's. The standard itself was not read: the
section lengths, the lane widths and section 5's alignment are those two public implementations agree on
(Project Chrono's ``ISO3888_Helper`` of its HMMWV double-lane-change demo, projectchrono/chrono, and
MathWorks' Simscape Vehicle Templates, ``sm_car_trajectory_double_lane_change_iso3888.m``). They read the
3.5 m offset differently: MathWorks as the distance between the centre lines of sections 1 and 3 (used
here, ``offset_m``), Chrono as the distance from section 1's centre line to section 3's right-hand
boundary, which puts section 3's centre (1.2 w + 0.25) / 2 = 1.15 m further out for w = 1.5 m
(``offset_m = 3.5 + (1.2 w + 0.25) / 2``). Cones stand on the lane boundaries of sections 1, 3 and 5, ``cone_spacing_m`` apart
along each boundary including both ends.

The driver follows a centre line through the lane centres: straight in sections 1, 3 and 5, joined across
sections 2 and 4 by raised cosines (our choice: the standard prescribes the cones, not a path), extended by
``lead_m`` before the entry and after the exit.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

SECTION_LENGTHS_M = (15.0, 30.0, 25.0, 25.0, 15.0)
"""Lengths of ISO 3888-1's five sections, m."""
OFFSET_M = 3.5
"""ISO 3888-1's lateral offset of section 3, read as the distance between the centre lines of sections 1 and 3, m."""


def lane_widths(vehicle_width_m: float) -> tuple[float, float, float]:
    """ISO 3888-1's lane widths of sections 1, 3 and 5 for a vehicle of width w: 1.1 w + 0.25, 1.2 w + 0.25,
    1.3 w + 0.25 m."""
    w = vehicle_width_m
    return 1.1 * w + 0.25, 1.2 * w + 0.25, 1.3 * w + 0.25


@dataclass(frozen=True)
class Lane:
    """One coned lane of the course: x from ``x_start`` to ``x_end``, y from ``y_right`` to ``y_left``, world, m."""

    x_start: float
    x_end: float
    y_right: float
    y_left: float

    @property
    def centre(self) -> float:
        return 0.5 * (self.y_right + self.y_left)


@dataclass(frozen=True)
class DoubleLaneChange:
    """The ISO 3888-1 course for a vehicle of width ``vehicle_width_m`` entered at world (x0, y0)."""

    vehicle_width_m: float
    x0: float
    y0: float = 0.0
    offset_m: float = OFFSET_M
    cone_spacing_m: float = 2.5
    lead_m: float = 200.0

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> DoubleLaneChange:
        """The course of ``handling.vehicle_width_m`` and ``handling.course_start_x_m``, its entry lane centred
        on the vehicle's initial y."""
        return cls(p["handling.vehicle_width_m"], p["handling.course_start_x_m"], p["init.hull_position_m"][1],
                   p["handling.course_offset_m"])

    @property
    def lanes(self) -> tuple[Lane, Lane, Lane]:
        """The lanes of sections 1, 3 and 5."""
        w1, w3, w5 = lane_widths(self.vehicle_width_m)
        l1, l2, l3, l4, l5 = SECTION_LENGTHS_M
        x = self.x0 + np.cumsum([0.0, l1, l2, l3, l4, l5])
        c3 = self.y0 + self.offset_m
        c5 = self.y0 + (w5 - w1) / 2
        return (Lane(x[0], x[1], self.y0 - w1 / 2, self.y0 + w1 / 2),
                Lane(x[2], x[3], c3 - w3 / 2, c3 + w3 / 2),
                Lane(x[4], x[5], c5 - w5 / 2, c5 + w5 / 2))

    @property
    def length_m(self) -> float:
        return float(sum(SECTION_LENGTHS_M))

    def cones(self) -> np.ndarray:
        """(k, 2) world (x, y) of every cone: along both boundaries of each lane, ends included."""
        out = []
        for lane in self.lanes:
            n = max(1, int(round((lane.x_end - lane.x_start) / self.cone_spacing_m)))
            xs = np.linspace(lane.x_start, lane.x_end, n + 1)
            for y in (lane.y_right, lane.y_left):
                out.append(np.column_stack([xs, np.full_like(xs, y)]))
        return np.concatenate(out)

    def waypoints(self, spacing_m: float = 0.5) -> np.ndarray:
        """(k, 2) world (x, y) of the centre line the driver follows, ``spacing_m`` apart in x."""
        a, b, c = self.lanes
        x = np.arange(a.x_start - self.lead_m, c.x_end + self.lead_m + spacing_m / 2, spacing_m)
        return np.column_stack([x, self.centre_y(x)])

    def centre_y(self, x: np.ndarray) -> np.ndarray:
        """The centre line's y at world x: the lanes' centres, joined across sections 2 and 4 by raised cosines
        (zero slope at both ends, so the path enters each lane straight)."""
        a, b, c = self.lanes

        def blend(x0: float, x1: float, y0: float, y1: float) -> np.ndarray:
            u = np.clip((np.asarray(x, dtype=float) - x0) / (x1 - x0), 0.0, 1.0)
            return (y1 - y0) * 0.5 * (1.0 - np.cos(np.pi * u))

        return a.centre + blend(a.x_end, b.x_start, a.centre, b.centre) + blend(b.x_end, c.x_start, b.centre, c.centre)

    def lane_at(self, x: float) -> Lane | None:
        """The coned lane at world x, or None between lanes and outside the course."""
        for lane in self.lanes:
            if lane.x_start <= x <= lane.x_end:
                return lane
        return None


def circle_waypoints(radius_m: float, centre: tuple[float, float], start_angle_rad: float,
                     segment_m: float = 0.5) -> np.ndarray:
    """(k, 2) points on a counter-clockwise circle (a left turn) from ``start_angle_rad``, about ``segment_m``
    apart, once round: the last point is the first (a closed path)."""
    n = max(8, int(np.ceil(2 * np.pi * radius_m / segment_m)))
    phi = start_angle_rad + np.linspace(0.0, 2 * np.pi, n + 1)
    return np.column_stack([centre[0] + radius_m * np.cos(phi), centre[1] + radius_m * np.sin(phi)])


def distance_to_polyline(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Shortest distance of each point (m, 2) to a polyline (k, 2), m, (m,)."""
    p = np.atleast_2d(points)[:, None, :]
    a, b = polyline[:-1][None], polyline[1:][None]
    ab = b - a
    t = np.clip(np.einsum("mki,mki->mk", p - a, np.broadcast_to(ab, (p.shape[0], *ab.shape[1:])))
                / np.einsum("ki,ki->k", ab[0], ab[0])[None], 0.0, 1.0)
    nearest = a + t[..., None] * ab
    return np.min(np.linalg.norm(p - nearest, axis=-1), axis=1)


def circle_of(p: Mapping[str, Any]) -> np.ndarray:
    """The constant-radius turn's path: a left-hand circle of ``handling.circle_radius_m`` through the vehicle's
    initial position, tangent to its initial heading (world x)."""
    x0, y0 = p["init.hull_position_m"][0], p["init.hull_position_m"][1]
    r = p["handling.circle_radius_m"]
    return circle_waypoints(r, (x0, y0 + r), -np.pi / 2)


def path_of(p: Mapping[str, Any]) -> np.ndarray | None:
    """The path the driver follows (``handling.driver``): the course's centre line, the circle, or None (step)."""
    if p["handling.driver"] == "course":
        return DoubleLaneChange.from_params(p).waypoints()
    if p["handling.driver"] == "circle":
        return circle_of(p)
    return None
