"""Lateral dynamics of the linear ride model: steering, the tyres' road-plane forces and the drive force.

Each step the driver (:mod:`.driver`) sets the front road-wheel angle δ, Ackermann geometry
(:mod:`.steering`) turns each steered wheel, the speed controller (:mod:`.speed_control`) sets the total
drive force, shared over the wheels in proportion to their loads, and each tyre gives its lateral force
from its slip angle and load, combined with its share of the drive force (:mod:`.lateral_tire`).

The tyre's road-plane force ``F_t = F_x t + F_y l`` acts at the footprint point p_c. The wheel bodies follow
the hull rigidly except for their travel along the hull's x and z and their spin (egress_flow.rigid_body),
so the force is sent to the 6DOF side at the wheel centre p_w with the moment it loses there,
``Σ (p_c - p_w) × F_t``, as a torque on the hull: about the heading this is the overturning moment of the
lateral force, which puts the lateral force's line of action at the ground (the roll centre of a wheel
guided straight along the hull's z); about the axle it is -F_x r, the drive torque's reaction on the hull
(the wheel's spin inertia is not modelled in the linear model: its spin is kinematic). Summed over the
wheels, the x, y and yaw balances of the 6DOF body are then the ride paper's Eqs. 8-10 with the tyre
forces in the hull frame (Eq. 10 the yaw balance, docs/errata.md), and roll and pitch respond to the
lateral and drive forces through the suspension of its Eqs. 1-7.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from egress_msgs_py import handling_course
from egress_msgs_py import telemetry as tm
from egress_msgs_py.frames import quat_to_matrix, roll_pitch_yaw
from egress_msgs_py.payloads import BodyStates

from .driver import PurePursuit, StepSteer
from .lateral_tire import MagicFormula, friction_ellipse, slip_angles, wheel_axes
from .speed_control import SpeedControl, SpeedController
from .steering import ackermann_angles
from .substrate import Contact

DRIVERS = ("step", "course", "circle")


@dataclass(frozen=True)
class HandlingConfig:
    """The handling model's parameters (``handling.*``, the wheel layout of ``vehicle.*``), SI."""

    wheel_x_m: tuple[float, ...]
    wheel_y_m: tuple[float, ...]
    tire: MagicFormula
    min_slip_speed_mps: float
    steering_ratio: float
    max_road_wheel_angle_rad: float
    speed: SpeedControl
    driver: str
    """One of :data:`DRIVERS`."""
    step_angle_rad: float
    """Steering-wheel angle of the step steer."""
    step_start_s: float
    step_rise_s: float
    preview_time_s: float
    min_preview_m: float
    driver_lag_s: float
    waypoints: tuple[tuple[float, float], ...] | None
    """The path the pure-pursuit driver follows, world (x, y); None for the step steer."""

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> HandlingConfig:
        """The handling model of a validated parameter dict."""
        n = len(p["vehicle.wheel_x_m"])
        mass = p["vehicle.hull_mass_kg"] + n * p["vehicle.wheel_mass_kg"]
        return cls(wheel_x_m=tuple(p["vehicle.wheel_x_m"]), wheel_y_m=tuple(p["vehicle.wheel_y_m"]),
                   tire=MagicFormula(tuple(p["handling.tire_mf_coefficients"])),
                   min_slip_speed_mps=p["handling.min_slip_speed_mps"], steering_ratio=p["handling.steering_ratio"],
                   max_road_wheel_angle_rad=np.radians(p["handling.max_road_wheel_angle_deg"]),
                   speed=SpeedControl(p["handling.target_speed_mps"], mass, p["handling.speed_time_constant_s"],
                                      p["handling.speed_integral_time_s"]),
                   driver=p["handling.driver"], step_angle_rad=np.radians(p["handling.step_angle_deg"]),
                   step_start_s=p["handling.step_start_s"], step_rise_s=p["handling.step_rise_s"],
                   preview_time_s=p["handling.preview_time_s"], min_preview_m=p["handling.min_preview_m"],
                   driver_lag_s=p["handling.driver_lag_s"],
                   waypoints=_as_tuple(handling_course.path_of(p)))


def _as_tuple(points: np.ndarray | None) -> tuple[tuple[float, float], ...] | None:
    return None if points is None else tuple(map(tuple, points.tolist()))


class Handling:
    """The steering, tyre and drive forces of each step (state: the driver's and the speed loop's)."""

    def __init__(self, config: HandlingConfig):
        c = self.c = config
        self.x, self.y = np.array(c.wheel_x_m), np.array(c.wheel_y_m)
        self.rear_x = float(self.x.min())
        self.wheelbase = float(self.x.max()) - self.rear_x
        self.speed = SpeedController(c.speed)
        if c.driver == "step":
            self.driver = StepSteer(c.step_angle_rad / c.steering_ratio, c.step_start_s, c.step_rise_s)
        else:
            self.driver = PurePursuit(c.waypoints, self.wheelbase, self.rear_x, c.preview_time_s, c.min_preview_m,
                                      c.driver_lag_s, c.max_road_wheel_angle_rad)

    def forces(self, s: BodyStates, contact: Contact, f_n: np.ndarray, dt: float
               ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
        """The tyres' road-plane forces at the wheel centres (world, (n, 3)), the torque they put on the hull
        (world, (3,)) and the telemetry channels of the step."""
        c = self.c
        R = quat_to_matrix(s.hull_quaternion)
        yaw = float(roll_pitch_yaw(s.hull_quaternion)[2])
        forward = float(s.hull_velocity @ R[:, 0])
        delta = self.driver.steer(s.stamp_ns * 1e-9, s.hull_position, yaw, forward)
        steer = ackermann_angles(delta, self.x, self.y)
        heading, lateral = wheel_axes(R, steer, contact.normal)
        alpha = slip_angles(s.wheel_velocity, heading, lateral, c.min_slip_speed_mps)
        drive = self.speed.force(forward, dt)
        total = float(f_n.sum())
        fx_demand = drive * f_n / total if total > 0 else np.zeros_like(f_n)
        fx, fy = friction_ellipse(c.tire.lateral_force(alpha, f_n), fx_demand, c.tire.peak(f_n))
        force = heading * fx[:, None] + lateral * fy[:, None]
        torque = np.cross(contact.point - s.wheel_position, force).sum(axis=0)
        channels = {tm.STEER_ANGLE: steer, tm.SLIP_ANGLE: alpha, tm.LATERAL_FORCE: fy, tm.TRACTIVE_FORCE: fx,
                    tm.STEERING_WHEEL_ANGLE: np.array([delta * c.steering_ratio]), tm.DRIVE_FORCE: np.array([drive])}
        return force, torque, channels
