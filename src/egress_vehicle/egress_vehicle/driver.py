"""The drivers of the handling manoeuvres: the steering input as the road-wheel angle δ of the single-track
model's front wheel (the steering-wheel angle over the steering ratio).

* :class:`StepSteer`: the steering wheel turned from 0 to its angle at a constant rate over ``rise_s``
  from ``start_s`` and held (ISO 7401's step steer input; the constant-steer turn with ``rise_s`` long).
* :class:`PurePursuit`: follows a path given as waypoints (Coulter, "Implementation of the pure pursuit
  path tracking algorithm", CMU-RI-TR-92-01, 1992), from a predicted position: the rear axle's centre
  moved ``v T_lag`` along the heading, where the vehicle will be once its lateral response (tyre force
  and yaw build-up) has caught up with a steering input. The goal point lies a preview distance
  ``L_d = max(L_min, v T_p)`` ahead along the path from the path point nearest that position; the front
  wheel is set to the angle of the circle through it that reaches the goal, ``δ = atan(2 L sin η / l_d)``
  (η the goal's bearing from the heading, l_d its distance, L the wheelbase). Pure pursuit's law is
  kinematic: without the prediction (T_lag = 0) the vehicle's lag makes it overshoot a 70 km/h lane
  change by most of a lane width (docs/ride.md). Preview and prediction times are how human drivers'
  steering is described (MacAdam, "Application of an optimal preview control for simulation of
  closed-loop automobile driving", IEEE Trans. SMC 11(6), 1981: preview 0.5-1.5 s, delays 0.1-0.3 s).
"""

from __future__ import annotations

import numpy as np


class StepSteer:
    """δ(t): a ramp from 0 at ``start_s`` to ``angle_rad`` at ``start_s + rise_s``, then held."""

    def __init__(self, angle_rad: float, start_s: float, rise_s: float):
        self.angle, self.start, self.rise = angle_rad, start_s, rise_s

    def steer(self, t_s: float, position: np.ndarray, yaw_rad: float, speed_mps: float) -> float:
        del position, yaw_rad, speed_mps
        if self.rise <= 0.0:
            return self.angle if t_s >= self.start else 0.0
        return self.angle * float(np.clip((t_s - self.start) / self.rise, 0.0, 1.0))


class PurePursuit:
    """Pure pursuit of a polyline.

    Args:
        waypoints: (k, 2) world (x, y) of the path, in the order it is driven.
        wheelbase_m: L.
        rear_axle_x_m: the rear axle's x in the hull frame (the point that follows the path).
        preview_time_s, min_preview_m: T_p and L_min.
        lag_s: T_lag, how far ahead the position the pursuit starts from is predicted.
        max_angle_rad: the largest road-wheel angle the steering reaches.
    """

    SPACING_M = 0.1
    """The path is resampled at this spacing; the nearest point is searched near the last one."""
    SEARCH_M = (-2.0, 10.0)
    """The window of arc length about the last nearest point searched at each step, m."""

    def __init__(self, waypoints: np.ndarray, wheelbase_m: float, rear_axle_x_m: float, preview_time_s: float,
                 min_preview_m: float, lag_s: float, max_angle_rad: float):
        w = np.asarray(waypoints, dtype=float)
        seg = np.linalg.norm(np.diff(w, axis=0), axis=1)
        s_nodes = np.concatenate([[0.0], np.cumsum(seg)])
        self.closed = bool(np.allclose(w[0], w[-1]))
        """A closed path (its last waypoint on its first, e.g. a circle) is driven round and round."""
        self.s = np.arange(0.0, s_nodes[-1], self.SPACING_M)
        self.path = np.column_stack([np.interp(self.s, s_nodes, w[:, 0]), np.interp(self.s, s_nodes, w[:, 1])])
        self.wheelbase, self.rear_x = wheelbase_m, rear_axle_x_m
        self.preview_time, self.min_preview, self.max_angle = preview_time_s, min_preview_m, max_angle_rad
        self.lag = lag_s
        self.index: int | None = None
        """The index of the nearest path point at the last step."""

    def _along(self, index: int, offset: int) -> int:
        """The path index ``offset`` points on from ``index``: round a closed path, held at an open one's ends."""
        n = len(self.s)
        return (index + offset) % n if self.closed else min(n - 1, max(0, index + offset))

    def nearest(self, point: np.ndarray) -> int:
        """Index of the path point nearest ``point``, searched in the window about the last one (all at first)."""
        if self.index is None:
            candidates = np.arange(len(self.s))
        else:
            lo, hi = (int(m / self.SPACING_M) for m in self.SEARCH_M)
            k, n = self.index + np.arange(lo, hi + 1), len(self.s)
            candidates = k % n if self.closed else np.unique(np.clip(k, 0, n - 1))
        d = np.sum((self.path[candidates] - point) ** 2, axis=1)
        self.index = int(candidates[int(np.argmin(d))])
        return self.index

    def steer(self, t_s: float, position: np.ndarray, yaw_rad: float, speed_mps: float) -> float:
        del t_s
        heading = np.array([np.cos(yaw_rad), np.sin(yaw_rad)])
        rear = np.asarray(position[:2], dtype=float) + (self.rear_x + speed_mps * self.lag) * heading
        i = self.nearest(rear)
        preview = max(self.min_preview, speed_mps * self.preview_time)
        goal = self.path[self._along(i, int(round(preview / self.SPACING_M)))]
        to_goal = goal - rear
        l_d = float(np.hypot(*to_goal))
        if l_d < 1e-9:
            return 0.0
        eta = np.arctan2(to_goal[1], to_goal[0]) - yaw_rad
        delta = np.arctan(2.0 * self.wheelbase * np.sin(eta) / l_d)
        return float(np.clip(delta, -self.max_angle, self.max_angle))
