"""The water's load on the hull for a given hull motion: the flow driven by a prescribed (e.g. recorded)
motion, the rigid bodies not integrated.

A coupled run answers "how does the vehicle move"; comparing two coupled runs (two grids, two disc
models) mixes the flow's answer with the motion it changes. Driving the flow with one and the same
motion, step by step, separates them (the forced-motion experiment of seakeeping, e.g. Vugts 1968, here
with a whole run's motion): every coupling step the hull is put at the motion's pose and velocity, the
propellers in its on/off state and speed, and :meth:`VehicleFlowCoupling.advance` gives the water's load,
exactly as the flow node computes it (docs/flow.md, "Coupling to the vehicle"). With the run's own
settings it repeats the run's hull load bit for bit; with others (a finer grid, ``flow.disc.in_flow``)
it gives their load for that motion (docs/egress.md, "Where the grids part").
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .coupling import CouplingConfig, VehicleFlowCoupling
from .rigid_body import BodiesConfig, VehicleBodies, quat_to_matrix


@dataclass(frozen=True)
class HullMotion:
    """A hull's motion at the coupling steps 0 .. n-1 (world frame, SI), and its propellers' state.

    Attributes:
        position: (n, 3) hull reference point (m).
        quaternion: (n, 4) attitude (w, x, y, z).
        velocity: (n, 3) of the reference point (m/s).
        angular_velocity: (n, 3) in the world frame (rad/s).
        prop_on: (n, p) 1 where a propeller is on.
        prop_rpm: (n, p) its speed (rpm).
    """

    position: np.ndarray
    quaternion: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    prop_on: np.ndarray
    prop_rpm: np.ndarray

    def __len__(self) -> int:
        return len(self.position)


@dataclass(frozen=True)
class HullLoads:
    """The water's load on the hull at each step (world frame): force (n, 3) in N, moment (n, 3) in N m,
    and the propellers' thrust on the hull (n, 3) in N."""

    force: np.ndarray
    moment: np.ndarray
    thrust: np.ndarray


def hull_loads(params: Mapping[str, Any], motion: HullMotion) -> HullLoads:
    """The hull's flow load over ``motion`` with the flow of ``params`` (validated parameter values with
    ``flow.enabled``)."""
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(params))
    water = VehicleFlowCoupling(CouplingConfig.from_params(params), bodies)
    n = len(motion)
    force, moment, thrust = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
    for k in range(n):
        bodies.x = np.array(motion.position[k], dtype=float)
        bodies.q = np.array(motion.quaternion[k], dtype=float)
        u = bodies.u.copy()
        u[0:3] = motion.velocity[k]
        u[3:6] = quat_to_matrix(bodies.q).T @ motion.angular_velocity[k]  # generalised speeds are body-frame rates
        bodies.u = u
        loads = water.advance(bodies, motion.prop_on[k], motion.prop_rpm[k])
        force[k], moment[k], thrust[k] = loads.hull_force, loads.hull_torque, loads.thrust_force
    return HullLoads(force, moment, thrust)
