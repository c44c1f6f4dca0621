"""Linear ride model: linear spring-damper suspension and a linear vertical tyre spring.

This is the ride paper's model (its Eqs. 1-7 and Table 1: spring stiffness
20 kN/m, damping 2 kN s/m, tyre stiffness 150 kN/m) in the form our 6DOF core
integrates: each wheel's vertical suspension force on the wheel is
``F_z = -k_s Δz - c_s Δż`` (Δz = 0 at the spring's free length, growing in
jounce), its longitudinal force ``F_x = -k_h Δx - c_h Δẋ``, and the tyre
pushes the wheel along the substrate normal with ``F_N = max(0, k_t d + c_t ḋ)``
for an overlap ``d > 0`` (a point-contact tyre, ride paper Fig. 2). The wheels
roll freely: no tractive force, spin ``ω = v_t / (R_w - d)``. With
``handling.enabled`` the front wheels steer and the tyres add their lateral and
drive forces in the road plane (:mod:`.handling`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from egress_msgs_py import telemetry as tm
from egress_msgs_py.payloads import BodyStates, VehicleLoads

from . import penetration
from .handling import Handling, HandlingConfig
from .penetration import DeflectionLimit
from .substrate import Substrate


@dataclass(frozen=True)
class LinearConfig:
    """The linear ride model's parameters (``linear.*``, ``vehicle.*``, ``substrate.*``), SI."""

    n_wheels: int
    """Number of wheels (the length of ``vehicle.wheel_x_m``)."""
    wheel_radius_m: float
    """R_w."""
    suspension_k_Npm: float
    """Vertical suspension spring rate k_s."""
    suspension_c_Nspm: float
    """Vertical suspension damping c_s."""
    horizontal_k_Npm: float
    """Longitudinal spring rate k_h."""
    horizontal_c_Nspm: float
    """Longitudinal damping c_h."""
    tire_k_Npm: float
    """Tyre stiffness k_t."""
    tire_c_Nspm: float
    """Tyre damping c_t."""
    substrate: Substrate
    initial_speed_mps: float
    """Initial forward speed, for the initial spin rates."""
    deflection_limit: DeflectionLimit
    """The largest tyre deflection a run allows (``divergence.tire_deflection_ratio`` x the wheel radius)."""
    handling: HandlingConfig | None = None
    """Steering, lateral tyre forces and drive (``handling.enabled``), or None: the wheels roll freely."""

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> LinearConfig:
        """The model of a validated parameter dict."""
        return cls(n_wheels=len(p["vehicle.wheel_x_m"]), wheel_radius_m=p["vehicle.wheel_radius_m"],
                   suspension_k_Npm=p["linear.suspension_k_Npm"], suspension_c_Nspm=p["linear.suspension_c_Nspm"],
                   horizontal_k_Npm=p["linear.horizontal_k_Npm"], horizontal_c_Nspm=p["linear.horizontal_c_Nspm"],
                   tire_k_Npm=p["linear.tire_k_Npm"], tire_c_Nspm=p["linear.tire_c_Nspm"],
                   substrate=Substrate.from_params(p), initial_speed_mps=p["init.speed_mps"],
                   deflection_limit=DeflectionLimit.from_params(p),
                   handling=HandlingConfig.from_params(p) if p["handling.enabled"] else None)


class LinearVehicle:
    """The linear ride model for n wheels."""

    def __init__(self, config: LinearConfig):
        c = config
        self.n = c.n_wheels
        self.radius = c.wheel_radius_m
        self.k_s, self.c_s = c.suspension_k_Npm, c.suspension_c_Nspm
        self.k_h, self.c_h = c.horizontal_k_Npm, c.horizontal_c_Nspm
        self.k_t, self.c_t = c.tire_k_Npm, c.tire_c_Nspm
        self.substrate = c.substrate
        self._initial_speed = c.initial_speed_mps
        self.deflection_limit = c.deflection_limit
        self.handling = None if c.handling is None else Handling(c.handling)
        self.contact_force = np.zeros((self.n, 3))
        """The substrate's force on each wheel centre at the last step (normal and tractive, no buoyancy), world, N."""
        self.contact_point = np.zeros((self.n, 3))
        """Each wheel's footprint centre at the last step, world, m."""

    def initial_spin_rates(self) -> np.ndarray:
        """Free rolling at the initial speed."""
        return np.full(self.n, self._initial_speed / self.radius)

    def step(self, s: BodyStates, dt: float) -> tuple[VehicleLoads, dict[str, np.ndarray]]:
        """Loads for the states at t_k (``dt`` advances the handling's driver and speed loop, if any).

        Raises:
            BodyInSubstrate: a tyre deflected beyond its limit, or the hull inside the substrate.
        """
        c = self.substrate.contact(s.wheel_position, self.radius)
        penetration.check(self.substrate, c, s, self.deflection_limit)
        d = np.where(c.in_contact, c.overlap, 0.0)
        d_rate = -np.einsum("ij,ij->i", c.normal, s.wheel_velocity)
        f_n = np.where(c.in_contact, np.maximum(0.0, self.k_t * d + self.c_t * d_rate), 0.0)
        pressing = f_n > 0
        travel, rate = s.suspension_travel, s.suspension_rate
        susp = np.column_stack([-self.k_h * travel[:, 0] - self.c_h * rate[:, 0],
                                -self.k_s * travel[:, 1] - self.c_s * rate[:, 1]])
        self.contact_force = c.normal * f_n[:, None]
        self.contact_point = c.point
        hull_torque, handling_channels = np.zeros(3), {}
        if self.handling is not None:
            road_force, hull_torque, handling_channels = self.handling.forces(s, c, f_n, dt)
            self.contact_force = self.contact_force + road_force
        v_t = np.einsum("ij,ij->i", c.tangent, s.wheel_velocity)
        omega = v_t / (self.radius - d)
        loads = VehicleLoads(
            stamp_ns=s.stamp_ns, step=s.step,
            wheel_force=self.contact_force,
            wheel_contact_normal=np.where(pressing[:, None], c.normal, 0.0),
            wheel_contact_stiffness=np.where(pressing, self.k_t, 0.0),
            wheel_contact_damping=np.where(pressing, self.c_t, 0.0),
            suspension_force=susp,
            suspension_stiffness=np.tile([self.k_h, self.k_s], (self.n, 1)).astype(float),
            suspension_damping=np.tile([self.c_h, self.c_s], (self.n, 1)).astype(float),
            hull_torque=hull_torque, wheel_spin_rate=omega, prop_on=np.zeros(0), prop_rpm=np.zeros(0),
        )
        telemetry = {
            tm.NORMAL_FORCE: f_n,
            tm.TIRE_DEFLECTION: d,
            tm.SUSPENSION_STROKE: travel[:, 1].copy(),
            tm.SPIN_RATE: omega,
            tm.IN_CONTACT: pressing.astype(float),
            **handling_channels,
        }
        return loads, telemetry
