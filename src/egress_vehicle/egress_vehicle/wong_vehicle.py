"""The egress paper's vehicle solver (section 4.5): tyres, suspension, powertrain, propellers per step.

Each call of :meth:`WongVehicle.step` runs the paper's three sections for
every wheel:

* preliminary: hull and wheel kinematics in; wheel-substrate overlap d, the
  force point and directions (:class:`~egress_vehicle.substrate.Substrate`,
  with the smoothed direction change at the ramp's corners); virtual
  buoyancy of the removed suspension volume, ρ g V upward at the wheel centre
  while the centre is below the free surface; slip from the last step's spin;
* middle: patch geometry, normal force, critical slip, tractive force and
  torque with the μ_L ceiling, ground pressure and rolling resistance
  (:class:`~egress_vehicle.tire.Tire`);
* final: suspension forces and rates, powertrain torque distribution and the
  implicit wheel-spin update, substrate forces out, propeller control.

Conventions (``egress_msgs_py.payloads``): world x forward, z up. Wheel forces
act at the wheel centre: the normal force along the substrate normal, the
tractive force F_T and the rolling resistance F_R along the substrate tangent.
The moment of F_T about the axle is balanced in the spin equation, so it is not
applied to the bodies; the hull gets the powertrain reaction -Σ T_P about its
+y axis. The speed u of the slip is, as section 3.5 says, the hull's
velocity (its CG velocity projected on each wheel's substrate tangent, so on a
slope the speed along the slope), or with ``tire.slip_speed_source: wheel``
each wheel centre's velocity along its tangent (Wong's definition, collocated
with the force it produces).
The tractive force and the slip reported are those at the end-of-step spin
rate (the implicit spin update), so the force on the vehicle and the torque on
the wheel agree.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from egress_msgs_py import telemetry as tm
from egress_msgs_py.compiled import jit
from egress_msgs_py.errors import ConfigError, StepInputError
from egress_msgs_py.frames import quat_to_matrix
from egress_msgs_py.payloads import BodyStates, VehicleLoads

from . import penetration
from .penetration import DeflectionLimit
from .powertrain import Powertrain, PowertrainConfig
from .propeller_control import PropellerControl
from .substrate import Substrate
from .suspension import Suspension, SuspensionConfig
from .tire import Tire, TireConfig


@dataclass(frozen=True)
class WongConfig:
    """Everything the egress paper's vehicle solver takes from the validated parameters, SI."""

    n_wheels: int
    """Number of wheels (the length of ``vehicle.wheel_x_m``)."""
    hull_mass_kg: float
    """Hull mass without the wheels."""
    wheel_mass_kg: float
    """Mass of one wheel assembly."""
    substrate: Substrate
    tire: TireConfig
    suspension: SuspensionConfig
    powertrain: PowertrainConfig
    control: PropellerControl
    tire_damping_ratio: float
    """ζ of the tyre's normal damping, 2 ζ sqrt(m_w k_N)."""
    slip_from_wheels: bool
    """The slip speed u is each wheel centre's velocity (``tire.slip_speed_source: wheel``), else the hull's."""
    dt_s: float
    """The coupling step."""
    water_density_kgpm3: float
    """ρ of the virtual buoyancy."""
    missing_volume_m3: float
    """The removed suspension volume V of the virtual buoyancy."""
    initial_speed_mps: float
    """Initial forward speed, for the initial spin rates."""
    deflection_limit: DeflectionLimit
    """The largest tyre deflection a run allows (``divergence.tire_deflection_ratio`` x the wheel radius)."""

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> WongConfig:
        """The vehicle of a validated parameter dict (the vehicle node's rows of the schema)."""
        return cls(n_wheels=len(p["vehicle.wheel_x_m"]), hull_mass_kg=p["vehicle.hull_mass_kg"],
                   wheel_mass_kg=p["vehicle.wheel_mass_kg"], substrate=Substrate.from_params(p),
                   tire=TireConfig.from_params(p), suspension=SuspensionConfig.from_params(p),
                   powertrain=PowertrainConfig.from_params(p), control=PropellerControl.from_params(p),
                   tire_damping_ratio=p["tire.damping_ratio"], slip_from_wheels=p["tire.slip_speed_source"] == "wheel",
                   dt_s=p["sim.dt_s"], water_density_kgpm3=p["flow.water.density"],
                   missing_volume_m3=p["vehicle.missing_volume_m3"], initial_speed_mps=p["init.speed_mps"],
                   deflection_limit=DeflectionLimit.from_params(p))


class WongVehicle:
    """The vehicle solver of the egress paper for n wheels.

    Raises:
        ConfigError: a tyre fit that gives no positive pressure or rate, or a coupling step at which the
            slip from the wheels' speed is unstable.
    """

    def __init__(self, config: WongConfig):
        c = config
        self.n = c.n_wheels
        self.mass = c.hull_mass_kg + self.n * c.wheel_mass_kg
        self.radius = c.tire.radius_m
        self.gravity = c.tire.gravity_mps2
        self.wheel_mass = c.wheel_mass_kg
        self.substrate = c.substrate
        self.tire = Tire(c.tire, self.mass, self.n)
        self.suspension = Suspension(c.suspension)
        self.powertrain = Powertrain(c.powertrain, self.n, self.tire.delta_eq)
        self.tire_zeta = c.tire_damping_ratio
        self.slip_from_wheels = c.slip_from_wheels
        if self.slip_from_wheels:
            self._check_wheel_slip_step(c.dt_s)
        self.buoyancy = c.water_density_kgpm3 * self.gravity * c.missing_volume_m3
        self.control = c.control
        self._initial_speed = c.initial_speed_mps
        self.deflection_limit = c.deflection_limit
        self.omega = self.initial_spin_rates()
        self.contact_force = np.zeros((self.n, 3))
        """The substrate's force on each wheel centre at the last step (normal and tractive, no buoyancy), world, N."""
        self.contact_point = np.zeros((self.n, 3))
        """Each wheel's footprint centre at the last step, world, m."""

    def _check_wheel_slip_step(self, dt: float) -> None:
        """Refuse a coupling step at which the tyre's slip damping on the wheel's own speed is unstable.

        With ``tire.slip_speed_source: wheel`` the tractive force depends on the velocity of the wheel it
        acts on, with a rate up to :meth:`~egress_vehicle.tire.Tire.max_slip_damping`; the force is held over
        the step (the 6DOF side gets no tangential rate), which is stable only while that rate times dt
        over the wheel mass stays below 2. Beyond, the braked tyres chatter step by step and the run
        depends on round-off. (With the hull's speed the same dampers act on the whole vehicle.)

        Raises:
            ConfigError: the step exceeds that limit.
        """
        damping = self.tire.max_slip_damping()
        gain = damping * dt / self.wheel_mass
        if not gain < 2.0:
            limit = 2.0 * self.wheel_mass / damping
            unit = 10.0 ** (math.floor(math.log10(limit)) - 2)
            raise ConfigError(
                f"tire.slip_speed_source 'wheel' is not allowed at sim.dt_s {dt:g} s: the tyre's slip damping, up "
                f"to {damping:.3g} N s/m on the {self.wheel_mass:g} kg wheel, held over the step gives "
                f"{gain:.3g} (explicit stability needs < 2); use sim.dt_s <= "
                f"{math.floor(limit / unit) * unit:.3g} s or 'hull'")

    def initial_spin_rates(self) -> np.ndarray:
        """Spin rates at the initial speed and the target slip (section 4.4 item 5), rad/s."""
        return self.powertrain.target_omega(np.full(self.n, self._initial_speed))

    def step(self, states: BodyStates, dt: float) -> tuple[VehicleLoads, dict[str, np.ndarray]]:
        """Loads for the states at t_k, and the spin rates at t_k + dt.

        Args:
            states: body states at t_k (world frame).
            dt: coupling step, s.

        Returns:
            (the loads, telemetry channels name -> 1-D array).

        Raises:
            StepInputError: body states with another number of wheels than the vehicle's.
            BodyInSubstrate: a tyre deflected beyond its limit, or the hull inside the substrate.
        """
        if not dt > 0.0:
            raise ValueError(f"vehicle step dt {dt!r} s is not allowed: expected > 0")
        n = self.n
        if states.wheel_position.shape != (n, 3):
            raise StepInputError(f"body states hold {states.wheel_position.shape[0]} wheels: expected {n}")
        rot = quat_to_matrix(states.hull_quaternion)
        # ---- preliminary section
        c = self.substrate.contact(states.wheel_position, self.radius)
        penetration.check(self.substrate, c, states, self.deflection_limit)
        surface = np.asarray(states.wheel_free_surface_z, dtype=float)  # NaN: no water, never below
        submerged = (states.wheel_position[:, 2] < surface) if surface.size == n else np.zeros(n, dtype=bool)
        if self.slip_from_wheels:
            u = np.einsum("ij,ij->i", c.tangent, states.wheel_velocity)
        else:
            u = c.tangent @ np.asarray(states.hull_velocity, dtype=float)
        # ---- middle section
        st = self.tire.state(c.overlap, c.in_contact)
        f_normal, c_n = normal_load(c.normal, np.asarray(states.wheel_velocity, dtype=float), st.normal_force,
                                    st.normal_rate, c.in_contact, self.tire_zeta, self.wheel_mass)
        pressing = f_normal > 0.0
        if (c.in_contact & ~pressing).any():  # leaving the ground faster than the tyre recovers: no patch
            st = self.tire.state(c.overlap, pressing)
        # ---- final section
        flow = np.asarray(states.wheel_flow_torque, dtype=float)
        flow = flow if flow.size == n else np.zeros(n)
        traction = self.tire.traction(u, st)
        slip0 = traction.slip(self.omega)
        spin = self.powertrain.step(self.omega, u, slip0, flow, dt, traction.torque, self.tire.torque_bound(st),
                                     pressing)
        self.omega = spin.omega
        i, f_t, _ = traction.at(spin.omega)
        (self.contact_force, wheel_force, rolling, contact_normal, contact_stiffness,
         contact_damping) = wheel_loads(c.normal, c.tangent, f_normal, f_t, st.rolling_resistance,
                                        self.radius * spin.omega / self.tire.speed_floor, submerged, self.buoyancy,
                                        pressing, st.normal_rate, c_n)
        self.contact_point = c.point
        susp = self.suspension.loads(states.suspension_travel, states.suspension_rate)
        hull_torque = -float(spin.torque.sum()) * rot[:, 1]
        speed = float(np.dot(states.hull_velocity, rot[:, 0]))
        prop_on, prop_rpm = self.control.commands(bool(c.in_contact.any()), speed, states.prop_water_fraction)
        loads = VehicleLoads(
            stamp_ns=states.stamp_ns, step=states.step,
            wheel_force=wheel_force, wheel_contact_normal=contact_normal, wheel_contact_stiffness=contact_stiffness,
            wheel_contact_damping=contact_damping,
            suspension_force=susp.force, suspension_stiffness=susp.stiffness, suspension_damping=susp.damping,
            hull_torque=hull_torque, wheel_spin_rate=spin.omega.copy(), prop_on=prop_on, prop_rpm=prop_rpm,
        )
        telemetry = {
            tm.NORMAL_FORCE: f_normal,
            tm.TRACTIVE_FORCE: f_t,
            tm.ROLLING_RESISTANCE: -rolling,
            tm.SLIP: i,
            tm.SPIN_RATE: spin.omega.copy(),
            tm.TIRE_DEFLECTION: st.deflection,
            tm.SUSPENSION_STROKE: np.asarray(states.suspension_travel, dtype=float)[:, 1].copy(),
            tm.IN_CONTACT: pressing.astype(float),
            tm.POWERTRAIN_TORQUE: spin.torque,
            tm.AVAILABLE_TORQUE: np.array([spin.available]),
            tm.CRITICAL_SLIP: st.critical_slip,
            tm.GROUND_PRESSURE: st.ground_pressure,
            tm.PATCH_MIN_DIMENSION: st.min_dimension,
            tm.PROP_ON: prop_on,
            tm.PROP_RPM: prop_rpm,
        }
        return loads, telemetry


@jit
def normal_load(normal: np.ndarray, velocity: np.ndarray, spring_force: np.ndarray, rate: np.ndarray,
                in_contact: np.ndarray, zeta: float, wheel_mass: float) -> tuple[np.ndarray, np.ndarray]:
    """The tyre's normal force with its damping, and the damping rate, of each wheel (section 4.5, middle).

    F_N = max(F_N,spring + c_N dd/dt, 0) on the wheels in contact (0 elsewhere), with c_N = 2 ζ sqrt(m_w k_N)
    (``rate`` the tyre's k_N = dF_N/dd) and dd/dt = -n · v the overlap rate of a wheel centre moving at v
    against the substrate normal n.
    """
    c_n = 2.0 * zeta * np.sqrt(wheel_mass * rate)
    f_normal = np.zeros(normal.shape[0])
    for j in range(normal.shape[0]):
        if in_contact[j]:
            overlap_rate = -(normal[j, 0] * velocity[j, 0] + normal[j, 1] * velocity[j, 1]
                             + normal[j, 2] * velocity[j, 2])
            f_normal[j] = max(spring_force[j] + c_n[j] * overlap_rate, 0.0)
    return f_normal, c_n


@jit
def wheel_loads(normal: np.ndarray, tangent: np.ndarray, f_normal: np.ndarray, f_t: np.ndarray,
                rolling_resistance: np.ndarray, over_floor: np.ndarray, submerged: np.ndarray, buoyancy: float,
                pressing: np.ndarray, normal_rate: np.ndarray, c_n: np.ndarray) -> tuple:
    """The substrate's forces on the wheel centres and their linearisation (section 4.5, final).

    The rolling resistance F_R opposes the spin, signed by R_w ω / v_0 limited to [-1, 1] (``over_floor``,
    so it fades out below the slip's speed floor v_0); the contact force is F_N along the normal plus
    F_T - F_R along the tangent; the wheel force adds the virtual buoyancy ρ g V upward on the
    ``submerged`` wheels. The normal, k_N and c_N sent for the implicit coupling are zero on the wheels not
    pressing on the substrate.

    Returns:
        (contact force (n, 3), wheel force (n, 3), signed rolling force along the tangent (n,), contact normal
        (n, 3), contact stiffness (n,), contact damping (n,)).
    """
    rolling = -rolling_resistance * np.minimum(np.maximum(over_floor, -1.0), 1.0)
    contact_force = normal * np.expand_dims(f_normal, 1) + tangent * np.expand_dims(f_t + rolling, 1)
    wheel_force = contact_force.copy()
    wheel_force[:, 2] += buoyancy * submerged
    pressing_col = np.expand_dims(pressing, 1)
    return (contact_force, wheel_force, rolling, np.where(pressing_col, normal, 0.0),
            np.where(pressing, normal_rate, 0.0), np.where(pressing, c_n, 0.0))
