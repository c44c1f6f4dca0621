"""The ``handling`` outcome: what a step steer, a constant-radius turn or the ISO 3888-1 double lane change did.

Over the whole run: the peak yaw angle and yaw rate, the peak lateral acceleration of the hull's CG (its
acceleration, differenced between steps, along the heading's horizontal normal), the peak roll and pitch
(their excursion from the attitude at the manoeuvre's start: the step's start, the course's entry, or the
run's start for the circle, so the static pitch of the unequal axle loads is left out), and each tyre's peak
lateral force.
Over the last ``outcome.average_s`` of a step steer or a circle: its steady state, the mean speed V, yaw rate r,
lateral acceleration a_y and road-wheel angle δ, the yaw-rate gain r / δ and the understeer gradient
``K = (δ - L r / V) / a_y`` (Gillespie 1992, ch. 6: δ = L / R + K a_y with R = V / r), in rad per m/s² and
in degrees per g.

With the course driver: the course's centre line and cones (:mod:`egress_msgs_py.handling_course`), the
largest distance of the CG from the centre line between the course's entry and exit, the cones struck (a
cone is struck when it lies inside the vehicle's footprint, a ``handling.vehicle_length_m`` by
``handling.vehicle_width_m`` rectangle centred between the axles, at any step) and whether the footprint
stayed inside every coned lane. Decided when the footprint's rear has left the course.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from egress_msgs_py import handling_course
from egress_msgs_py import telemetry as tm
from egress_msgs_py.frames import quat_to_matrix, roll_pitch_yaw
from egress_msgs_py.payloads import BodyStates, Channels

from .outcome import Outcome

G = 9.81
"""Standard gravity for the understeer gradient in degrees per g, m/s²."""


class HandlingManoeuvre(Outcome):
    """The ``handling`` outcome (module docstring).

    Args:
        wheel_x_m: the wheels' hull-frame x (the wheelbase and the footprint's centre).
        steering_ratio: steering-wheel over road-wheel angle.
        average_s: the steady-state window at the end of the run, s.
        course: the double lane change, or None for the other drivers.
        footprint_m: the footprint's (length, width), m.
        start_s: when the manoeuvre starts (the reference attitude's time); None with the course: its entry.
    """

    def __init__(self, wheel_x_m: tuple[float, ...], steering_ratio: float, average_s: float,
                 course: handling_course.DoubleLaneChange | None, footprint_m: tuple[float, float],
                 start_s: float | None = 0.0):
        self.wheelbase = max(wheel_x_m) - min(wheel_x_m)
        self.centre_x = 0.5 * (max(wheel_x_m) + min(wheel_x_m))
        self.ratio = steering_ratio
        self.window = average_s
        self.course = course
        self.length, self.width = footprint_m
        self.cones = course.cones() if course else np.zeros((0, 2))
        self.centre_line = course.waypoints() if course else None
        self.struck = np.zeros(len(self.cones), dtype=bool)
        self.left_lane_at: float | None = None
        self.max_deviation = 0.0
        self.rows: list[tuple[float, ...]] = []
        self.lateral_force: list[np.ndarray] = []
        self._last: tuple[float, np.ndarray] | None = None
        self.start_s = start_s
        self._done = False

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> HandlingManoeuvre:
        """``vehicle.wheel_x_m``, ``handling.*`` (the course with the course driver), ``outcome.average_s``."""
        driver = params["handling.driver"]
        course = handling_course.DoubleLaneChange.from_params(params) if driver == "course" else None
        start = {"step": params["handling.step_start_s"], "course": None, "circle": 0.0}[driver]
        return cls(tuple(params["vehicle.wheel_x_m"]), params["handling.steering_ratio"], params["outcome.average_s"],
                   course, (params["handling.vehicle_length_m"], params["handling.vehicle_width_m"]), start)

    def footprint(self, position: np.ndarray, yaw: float) -> np.ndarray:
        """The footprint's corners, world (x, y), (4, 2)."""
        c, s = np.cos(yaw), np.sin(yaw)
        fwd, left = np.array([c, s]), np.array([-s, c])
        centre = position[:2] + self.centre_x * fwd
        return np.array([centre + a * self.length / 2 * fwd + b * self.width / 2 * left
                         for a, b in ((1, 1), (1, -1), (-1, -1), (-1, 1))])

    def update(self, t_s: float, states: BodyStates, tel: Channels, done: Channels) -> bool:
        rpy = roll_pitch_yaw(states.hull_quaternion)
        R = quat_to_matrix(states.hull_quaternion)
        v = np.asarray(states.hull_velocity, dtype=float)
        lateral = np.array([-np.sin(rpy[2]), np.cos(rpy[2]), 0.0])
        a_y = 0.0
        if self._last is not None and t_s > self._last[0]:
            a_y = float((v - self._last[1]) @ lateral / (t_s - self._last[0]))
        self._last = (t_s, v.copy())
        values = tel.values
        sw = float(values[tm.STEERING_WHEEL_ANGLE][0]) if tm.STEERING_WHEEL_ANGLE in values else 0.0
        self.rows.append((t_s, *states.hull_position[:2], *rpy, float(states.hull_angular_velocity[2]),
                          float(v @ R[:, 0]), a_y, sw / self.ratio))
        if tm.LATERAL_FORCE in values:
            self.lateral_force.append(np.asarray(values[tm.LATERAL_FORCE], dtype=float))
        if self.course is not None:
            self.check_course(t_s, states.hull_position, float(rpy[2]))
        return self._done

    def check_course(self, t_s: float, position: np.ndarray, yaw: float) -> None:
        """Take the pose at ``t_s`` into the course's checks (deviation, cones, lanes, the entry time)."""
        corners = self.footprint(position, yaw)
        start, end = self.course.x0, self.course.x0 + self.course.length_m
        if corners[:, 0].max() >= start and self.start_s is None:
            self.start_s = t_s
        if corners[:, 0].max() >= start and corners[:, 0].min() <= end:
            dev = handling_course.distance_to_polyline(position[:2], self.centre_line)[0]
            self.max_deviation = max(self.max_deviation, float(dev))
            fwd = corners[0] - corners[3]
            left = corners[0] - corners[1]
            rel = self.cones - corners[2]
            u = rel @ fwd / (fwd @ fwd)
            w = rel @ left / (left @ left)
            self.struck |= (u >= 0) & (u <= 1) & (w >= 0) & (w <= 1)
            for x, y in corners:
                lane = self.course.lane_at(x)
                if lane is not None and not lane.y_right <= y <= lane.y_left and self.left_lane_at is None:
                    self.left_lane_at = t_s
        self._done = bool(corners[:, 0].min() > end)

    def result(self) -> dict[str, Any]:
        if not self.rows:
            return {}
        d = np.array(self.rows)
        t, roll, pitch, yaw, r, speed, a_y, delta = d[:, 0], d[:, 3], d[:, 4], d[:, 5], d[:, 6], d[:, 7], d[:, 8], d[:, 9]
        after = t >= (t[-1] if self.start_s is None else self.start_s)
        ref = int(np.argmax(after)) if after.any() else len(t) - 1
        roll, pitch = roll[after] - roll[ref], pitch[after] - pitch[ref]
        out: dict[str, Any] = {
            "peak_yaw_deg": float(np.degrees(np.max(np.abs(yaw)))),
            "peak_yaw_rate_degps": float(np.degrees(np.max(np.abs(r)))),
            "peak_lateral_acceleration_mps2": float(np.max(np.abs(a_y[1:]))) if len(a_y) > 1 else 0.0,
            "peak_roll_deg": float(np.degrees(np.max(np.abs(roll)))) if roll.size else 0.0,
            "peak_pitch_deg": float(np.degrees(np.max(np.abs(pitch)))) if pitch.size else 0.0,
            "manoeuvre_start_s": self.start_s,
            "peak_tyre_lateral_force_N": (np.max(np.abs(self.lateral_force), axis=0).tolist()
                                          if self.lateral_force else []),
            "peak_road_wheel_angle_deg": float(np.degrees(np.max(np.abs(delta)))),
            "min_speed_mps": float(np.min(speed)),
            "time_s": float(t[-1]),
        }
        if self.course is not None:
            return out | {"course_completed": self._done, "max_path_deviation_m": self.max_deviation,
                          "cones_struck": int(self.struck.sum()), "cones": len(self.cones),
                          "left_lane_at_s": self.left_lane_at,
                          "stayed_in_lane": bool(self._done and self.left_lane_at is None and not self.struck.any())}
        last = t >= t[-1] - self.window
        v, rate, acc, dl = (float(np.mean(x[last])) for x in (speed, r, a_y, delta))
        steady: dict[str, Any] = {"speed_mps": v, "yaw_rate_degps": float(np.degrees(rate)),
                                  "lateral_acceleration_mps2": acc, "road_wheel_angle_deg": float(np.degrees(dl)),
                                  "averaged_over_s": float(t[last][-1] - t[last][0])}
        if abs(dl) > 1e-9 and abs(acc) > 1e-9 and v > 0:
            k = (dl - self.wheelbase * rate / v) / acc
            steady |= {"yaw_rate_gain_per_s": rate / dl, "understeer_gradient_rad_per_mps2": k,
                       "understeer_gradient_deg_per_g": float(np.degrees(k) * G)}
        return out | {"steady": steady}

    def phase(self) -> str:
        if self.course is None or not self.rows:
            return ""
        x = self.rows[-1][1]
        lane = self.course.lane_at(x)
        return "before the course" if x < self.course.x0 else ("in a lane" if lane else "changing lanes")
