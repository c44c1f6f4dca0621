"""The vehicle in the water: the flow solver coupled to the hull, the propellers and the wheels.

One call per coupling step (egress paper section 4.5, flow/6DOF side). The flow itself advances
once per window of ``flow.window_steps`` coupling steps (docs/flow.md, "Flow window"): at the
window's first step it is advanced over the whole window, with the hull moving at its velocity of
that step and sub-steps under the CFL limit inside the window, and the window's mean hull load and
thrust are then held over its steps, while the wheels' loads are evaluated every coupling step in
the flow of the window. One step per window is the flow advanced within each coupling step.

* the hull is a moving immersed body of the 2-D flow (:mod:`egress_flow.immersed`); its force and
  pitching moment per unit span come from the flow's pressure and shear and are scaled by the hull
  beam (the 2-D span assumption of :mod:`egress_flow.flow_solver`). Buoyancy is part of that
  pressure force; nothing is added by hand. The hull's added mass, which afloat in this plane is
  about 2.5 times its own mass in heave, many times that over the ramp plate and zero out of the
  water, is the operator a flow advance measures from its own first projection
  (:mod:`egress_flow.added_mass`), at every advance whose projection factorises its own matrix and at
  least every ``flow.added_mass_every_steps`` coupling steps; it is handed
  to the rigid-body core with the loads for the implicit added-mass correction, which is then exact
  for the linear part of the flow's response (up to the operator's change since it was measured) and
  so stable however light the hull is against the water it moves;
* the two propellers (Table 1: side by side at one x and z) are one actuator disc of the plane
  carrying both thrusts per unit span, T = K_T(J) ρ n² D⁴ each at the advance speed the flow
  samples ahead of the disc (:mod:`egress_flow.propeller`); the thrust the water takes (scaled by
  the disc's wetted fraction) acts on the hull at the disc centre along the hull's x axis. Each
  shaft torque Q = K_Q(J) ρ n² D⁵ (scaled alike) reacts on the hull as -s Q about its x axis, s = +1
  for a right-handed propeller (``propeller.rotation``); its swirl has no counterpart in the plane;
* the wheels are not part of the grid (in 3-D they sit beside the hull in flooded wells): each gets
  the buoyancy of its submerged part, ρ g V_sub with V = π R_w² b, below the free surface outside
  the hull, a drag ½ ρ C_d (2 R_w b) |v_r| v_r against the local flow, the added mass ρ π R_w² b
  of a circular cylinder in potential flow (ρ π R² per unit length; Newman, *Marine Hydrodynamics*,
  1977, ch. 4) for its translation normal to the axle, each times the submerged fraction (the
  rigid-body core integrates the added mass implicitly), and the flow torque T_F on its spin, a
  rotating-disc moment T_F = -C_M ½ ρ ω|ω| R_w⁵ with the turbulent C_M = 0.146 Re^(-1/5),
  Re = ω R_w² / ν (Schlichting, *Boundary-Layer Theory*, 8th ed., sec. 21.3), for the vehicle node.

World and flow coordinates differ by the domain origin (``flow.domain.x0_m``, ``flow.domain.z0_m``:
the world position of the domain's aft bottom corner).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from egress_msgs_py.frames import pitch_of

from .actuator_disc import DiscInput
from .flow_config import FlowConfig
from .flow_solver import FlowSolver, FlowStepResult
from .hull_geometry import HullShape, circle_submerged_fraction
from .immersed import ImmersedBody
from .propeller import OpenWater, disc_loads
from .rigid_body import VehicleBodies, cross

ROTATING_DISC_CM = 0.146  # turbulent rotating disc, both faces (Schlichting sec. 21.3)


@dataclass
class WaterLoads:
    """What the water does to the bodies over one coupling step (world frame, 3-D).

    ``hull_reference_acceleration`` is the hull acceleration (generalised speeds 0-5) whose flow
    reaction the hull force holds, for the implicit added-mass correction; ``shaft_torque`` each
    propeller's torque (N m, wetted share; its reaction is in ``hull_torque``); ``wheel_added_mass``
    each wheel's added mass (kg) for its translation normal to the axle; ``step`` is the flow's
    result of the current window and ``substeps`` the flow sub-steps taken in this coupling step
    (0 on a window's held steps).
    """

    hull_force: np.ndarray
    hull_torque: np.ndarray
    thrust_force: np.ndarray
    thrust_point: np.ndarray
    wheel_force: np.ndarray
    hull_reference_acceleration: np.ndarray
    wheel_added_mass: np.ndarray
    shaft_torque: np.ndarray
    step: FlowStepResult
    substeps: int


class _Window(NamedTuple):
    """What one flow advance leaves to be held over its window (world frame, 3-D)."""

    hull_force: np.ndarray
    hull_torque: np.ndarray  # the flow's pitching moment (the shaft torques are added per step)
    thrust: float  # N, along the hull's x axis
    shaft_torque: np.ndarray  # per propeller, N m
    reference_acceleration: np.ndarray  # the window's mean hull acceleration (generalised speeds 0-5)
    step: FlowStepResult


@dataclass(frozen=True)
class CouplingConfig:
    """Settings of the coupling (SI; parameters of ``egress_msgs_py.params.flow`` and ``.core``).

    Attributes:
        flow: the flow solver's settings (the ramp plate in domain coordinates).
        origin: world (x, z) of the flow domain's aft bottom corner (m; ``flow.domain.x0_m``, ``z0_m``).
        hull: the hull's shape; its beam is the span the 2-D loads are scaled by.
        wheel_radius, wheel_width: a wheel's radius and width (m).
        wheel_drag_coefficient: C_d of a wheel's drag against the local flow.
        open_water: the propellers' open-water characteristics.
        prop_x, prop_z: each propeller's position in the hull frame (m).
        hub_radius, tip_radius: the propellers' hub and tip radius (m).
        prop_sense: per propeller +1 for a right-handed, -1 for a left-handed one (``propeller.rotation``).
        prop_axial_length: the disc's axial thickness (m).
        window_steps: coupling steps per flow advance (``flow.window_steps``).
        added_mass_every_steps: most coupling steps between added-mass measurements.
        dt: the coupling step (s).
    """

    flow: FlowConfig
    origin: tuple[float, float]
    hull: HullShape
    wheel_radius: float
    wheel_width: float
    wheel_drag_coefficient: float
    open_water: OpenWater
    prop_x: tuple[float, ...]
    prop_z: tuple[float, ...]
    hub_radius: float
    tip_radius: float
    prop_sense: tuple[float, ...]
    prop_axial_length: float
    window_steps: int
    added_mass_every_steps: int
    dt: float

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> CouplingConfig:
        """Build from validated parameter values (``flow.*``, ``hull.*``, ``propeller.*``, ``vehicle.*``,
        ``substrate.*``, ``sim.*``)."""
        x0, z0 = p["flow.domain.x0_m"], p["flow.domain.z0_m"]
        ramp = None
        if p["substrate.angle_deg"] > 0.0:
            ramp = (p["substrate.foot_x_m"] - x0, p["substrate.foot_z_m"] - z0, p["substrate.angle_deg"],
                    p["substrate.height_m"])
        flow = FlowConfig.from_params(p, ramp=ramp)
        return cls(
            flow=flow,
            origin=(x0, z0),
            hull=HullShape.from_params(p),
            wheel_radius=p["vehicle.wheel_radius_m"],
            wheel_width=p["hull.wheel_width_m"],
            wheel_drag_coefficient=p["flow.wheel.drag_coefficient"],
            open_water=OpenWater.from_params(p, flow.fluids.mu_water / flow.fluids.rho_water),
            prop_x=tuple(p["propeller.x_m"]),
            prop_z=tuple(p["propeller.z_m"]),
            hub_radius=p["propeller.hub_radius_m"],
            tip_radius=p["propeller.tip_radius_m"],
            prop_sense=tuple(1.0 if hand == "right" else -1.0 for hand in p["propeller.rotation"]),
            prop_axial_length=p["propeller.axial_length_m"],
            window_steps=p["flow.window_steps"],
            added_mass_every_steps=p["flow.added_mass_every_steps"],
            dt=p["sim.dt_s"],
        )


class VehicleFlowCoupling:
    """The flow solver with the vehicle in it: the hull as an immersed body, the propellers as one
    actuator disc, the wheels' loads from the local flow.

    Args:
        config: the settings (:meth:`CouplingConfig.from_params`).
        bodies: the rigid bodies (their initial state places the hull in the water).
    """

    def __init__(self, config: CouplingConfig, bodies: VehicleBodies):
        c = config
        self.x0, self.z0 = c.origin
        self.config = c.flow
        self.rho = self.config.fluids.rho_water
        self.g = self.config.fluids.gravity
        self.nu = self.config.fluids.mu_water / self.rho
        self.beam = c.hull.beam
        self.hull = c.hull
        self.polygon = self.hull.polygon()
        self.radius = c.wheel_radius
        self.wheel_width = c.wheel_width
        self.wheel_cd = c.wheel_drag_coefficient
        self.open_water = c.open_water
        self.prop_x = np.asarray(c.prop_x, dtype=float)
        self.prop_z = np.asarray(c.prop_z, dtype=float)
        self.r_hub, self.r_tip = c.hub_radius, c.tip_radius
        self._disc_offset = np.array([self.prop_x.mean(), 0.0, self.prop_z.mean()])  # hull frame
        self.prop_sense = np.array(c.prop_sense)
        self.prop_length = c.prop_axial_length
        self.window_steps = c.window_steps
        self.added_mass_every = c.added_mass_every_steps
        self.window = self.window_steps * c.dt
        self.solver = FlowSolver(self.config, [self._immersed(bodies)])
        self.added_mass = np.zeros((6, 6))
        """The hull's added mass (generalised speeds 0-5) of the last flow advance, for the loads it holds."""
        self.advance_speed = float(bodies.u[0])
        self.prop_wet = 1.0
        self._steps = 0  # coupling steps taken
        self._window_u = bodies.u[0:6].copy()  # hull speeds at the start of the last window (first: the initial)
        self._held: _Window | None = None
        self._measured_at: int | None = None  # coupling step of the last added-mass measurement
        self._eta: tuple[int, np.ndarray, np.ndarray] | None = None  # (flow step count, x, z) outside the hull

    # ------------------------------------------------------------------ geometry
    def _immersed(self, b: VehicleBodies) -> ImmersedBody:
        theta = float(pitch_of(b.q))
        return ImmersedBody("hull", self.polygon, (b.x[0] - self.x0, b.x[2] - self.z0, theta),
                            (b.u[0], b.u[2], b.u[4]))

    def _disc_geometry(self, b: VehicleBodies) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World centre, velocity and thrust axis (unit, in the x-z plane) of the plane's disc."""
        R = b.rotation
        r = R @ self._disc_offset
        axis = np.array([R[0, 0], 0.0, R[2, 0]])
        return b.x + r, b.u[0:3] + cross(R @ b.u[3:6], r), axis / math.hypot(R[0, 0], R[2, 0])

    def _disc(self, b: VehicleBodies, thrust_per_span: float) -> DiscInput:
        centre, v, axis = self._disc_geometry(b)
        return DiscInput("propellers", (centre[0] - self.x0, centre[2] - self.z0), (axis[0], axis[2]),
                         self.r_hub, self.r_tip, thrust_per_span, velocity=(v[0], v[2]), thickness=self.prop_length)

    def free_surface_z(self, x_world: np.ndarray, b: VehicleBodies) -> np.ndarray:
        """World z of the free surface outside the hull (the hull's own columns are bridged linearly).

        The surface is that of the flow's present state; the hull's columns are those it covers at the
        first call after the flow advanced (the surface moves with the flow only, once per window).
        """
        if self._eta is None or self._eta[0] != self.solver.step_count:
            g = self.solver.grid
            xc = g.centres(0)
            eta = self.solver.free_surface_z(xc)
            poly = self._immersed(b).world_polygon()
            margin = 2 * g.spacing[0]
            keep = ((xc < poly[:, 0].min() - margin) | (xc > poly[:, 0].max() + margin)) & np.isfinite(eta)
            self._eta = (self.solver.step_count, xc[keep], eta[keep])
        _, xk, etak = self._eta
        if xk.size == 0:
            return np.full(np.shape(x_world), np.nan)
        return self.z0 + np.interp(np.asarray(x_world) - self.x0, xk, etak)

    def prop_water_fraction(self) -> np.ndarray:
        """Wetted fraction of each propeller disc (both share the plane's one disc)."""
        return np.full(self.prop_x.size, self.prop_wet)

    # ------------------------------------------------------------------ the step
    def wheel_flow_torque(self, omega: np.ndarray, wet: np.ndarray) -> np.ndarray:
        """T_F on each wheel's spin (rotating-disc moment, scaled by the submerged fraction)."""
        re = np.maximum(np.abs(omega) * self.radius**2 / self.nu, 1.0)
        cm = ROTATING_DISC_CM * re**-0.2
        return -wet * cm * 0.5 * self.rho * omega * np.abs(omega) * self.radius**5

    def wheel_submerged_fraction(self, b: VehicleBodies, centres: np.ndarray | None = None) -> np.ndarray:
        """Submerged fraction of each wheel's circle below the free surface outside the hull
        (``centres``: the wheel centres of ``b`` when the caller has them)."""
        c = b.wheel_positions() if centres is None else centres
        depth = self.free_surface_z(c[:, 0], b) - c[:, 2]
        return circle_submerged_fraction(np.where(np.isfinite(depth), depth, -2 * self.radius), self.radius)

    def advance(self, b: VehicleBodies, prop_on: np.ndarray, prop_rpm: np.ndarray) -> WaterLoads:
        """The water's loads on the bodies, as they are at the start of a coupling step, over that step.

        At a window's first step the flow is advanced over the window (``flow.window_steps`` coupling
        steps) with the bodies moving at their present velocities; the hull load (pressure and shear,
        time-averaged over the window), the thrust and the shaft torques are then held for the window's
        steps, the thrust acting along the hull's present x axis at the disc's present position and the
        torques' reaction about that axis. The wheels' buoyancy and drag are evaluated every step in the
        window's flow.
        """
        substeps = 0
        if self._steps % self.window_steps == 0:
            self._held = self._advance_window(b, prop_on, prop_rpm)
            substeps = self._held.step.substeps
        self._steps += 1
        held = self._held
        hull_torque, thrust_force, thrust_point = held.hull_torque, np.zeros(3), b.x.copy()
        if held.step.discs:
            thrust_point, _, axis = self._disc_geometry(b)
            thrust_force = held.thrust * axis
            hull_torque = hull_torque - float(self.prop_sense @ held.shaft_torque) * b.rotation[:, 0]
        wheel_force, wheel_added_mass = self._wheel_loads(b)
        return WaterLoads(held.hull_force, hull_torque, thrust_force, thrust_point, wheel_force,
                          held.reference_acceleration, wheel_added_mass, held.shaft_torque, held.step, substeps)

    def _advance_window(self, b: VehicleBodies, prop_on: np.ndarray, prop_rpm: np.ndarray) -> _Window:
        n = np.where(np.asarray(prop_on) > 0.5, np.asarray(prop_rpm) / 60.0, 0.0)
        thrusts, open_torques = disc_loads(self.open_water, n, np.full(n.shape, self.advance_speed), 2 * self.r_tip,
                                           self.rho)
        disc = self._disc(b, float(np.sum(thrusts)) / self.beam)
        # at the first window start at least added_mass_every coupling steps after the last measurement, and
        # at every one whose projection factorises its own matrix anyway (then it costs only its three solves)
        due = self._measured_at is None or self._steps - self._measured_at >= self.added_mass_every
        measure = due or self.solver.projection.factorises_next
        res = self.solver.advance(self.window, [self._immersed(b)], [disc] if n.size else [], measure_added_mass=measure)
        load = res.loads["hull"]
        if measure:
            self._measured_at = self._steps
            A3 = res.added_mass["hull"] * self.beam
            self.added_mass = np.zeros((6, 6))
            self.added_mass[np.ix_([0, 2, 4], [0, 2, 4])] = 0.5 * (A3 + A3.T)  # an added-mass matrix is symmetric
        thrust, torques = 0.0, np.zeros(n.shape)
        if res.discs:
            d = res.discs[0]
            self.advance_speed, self.prop_wet = d.advance_speed, d.wet_fraction
            thrust = d.applied_thrust_per_span * self.beam
            torques = d.wet_fraction * open_torques  # what the water takes, as for the thrust
        # The flow met the hull's speed change since the last window as a pressure impulse spread over this
        # window: the reaction to the window's mean acceleration, which the added-mass correction cancels.
        u = b.u[0:6].copy()
        accel = (u - self._window_u) / self.window
        self._window_u = u
        return _Window(self.beam * np.array([load.fx, 0.0, load.fz]), self.beam * np.array([0.0, load.my, 0.0]),
                       thrust, torques, accel, res)

    def _wheel_loads(self, b: VehicleBodies) -> tuple[np.ndarray, np.ndarray]:
        """Buoyancy plus drag at each wheel centre (n, 3), and each wheel's added mass (n,)."""
        c, v = b.wheel_positions(), b.wheel_velocities()
        wet = self.wheel_submerged_fraction(b, c)
        volume = np.pi * self.radius**2 * self.wheel_width
        u, w = self.solver.velocity_at(c[:, 0] - self.x0, c[:, 2] - self.z0)
        rel = np.column_stack([v[:, 0] - u, np.zeros(len(c)), v[:, 2] - w])
        speed = np.linalg.norm(rel, axis=1, keepdims=True)
        drag = -0.5 * self.rho * self.wheel_cd * (2 * self.radius * self.wheel_width) * wet[:, None] * speed * rel
        buoyancy = np.zeros_like(c)
        buoyancy[:, 2] = self.rho * self.g * volume * wet
        return buoyancy + drag, self.rho * volume * wet
