"""The vehicle node's part of the view (:mod:`egress_msgs_py.view`): what it owns, as standard messages.

The wheels (drawn at their centres with their spin, the spin and suspension joints), the tyres' contact
forces and slips, and the ground or ramp under the vehicle. Pure functions of the body states, the
model's telemetry channels and its last contact; the node publishes what they return.
"""

from __future__ import annotations

import numpy as np
from sensor_msgs.msg import JointState
from visualization_msgs.msg import Marker, MarkerArray

from egress_msgs_py import telemetry, view, view_msgs
from egress_msgs_py.frames import quat_to_matrix
from egress_msgs_py.payloads import BodyStates, VehicleLoads
from egress_msgs_py.ramp_profile import RampProfile

WHEEL_RGBA = (0.12, 0.12, 0.12, 1.0)
SPOKE_RGBA = (0.95, 0.95, 0.3, 1.0)
FORCE_RGBA = (0.85, 0.15, 0.15, 1.0)
GROUND_RGBA = (0.55, 0.45, 0.35, 1.0)
GROUND_HALF_LENGTH_M = 25.0
"""The ground is drawn this far before and after the hull."""
GROUND_HALF_WIDTH_M = 3.0
_AXIS_Z_TO_Y = np.array([np.cos(-np.pi / 4), np.sin(-np.pi / 4), 0.0, 0.0])
"""(w, x, y, z) of -90 deg about x: takes a cylinder marker's axis (z) onto the wheel's axle (y)."""


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a b of (w, x, y, z) quaternions (rotate by b, then by a)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw])


def spin_quaternion(angle: float) -> np.ndarray:
    """(w, x, y, z) of a rotation by ``angle`` about +y (positive rolls the vehicle forward)."""
    return np.array([np.cos(angle / 2), 0.0, np.sin(angle / 2), 0.0])


def joint_states(states: BodyStates, loads: VehicleLoads, channels: dict[str, np.ndarray],
                 spin_angle: np.ndarray) -> JointState:
    """Joints ``wheel_<i>`` (position the spin angle, rad; velocity the spin rate, rad/s; effort the powertrain
    torque, N m, zero for a model without powertrain) and ``suspension_<i>`` (position the stroke Δz, m;
    velocity its rate, m/s; effort the suspension force along hull z, N)."""
    n = len(spin_angle)
    torque = channels.get(telemetry.POWERTRAIN_TORQUE, np.zeros(n))
    msg = JointState(header=view_msgs.header(states.stamp_ns, view.HULL_FRAME))
    msg.name = [f"wheel_{i}" for i in range(n)] + [f"suspension_{i}" for i in range(n)]
    msg.position = np.concatenate([spin_angle, states.suspension_travel[:, 1]]).tolist()
    msg.velocity = np.concatenate([loads.wheel_spin_rate, states.suspension_rate[:, 1]]).tolist()
    msg.effort = np.concatenate([torque, loads.suspension_force[:, 1]]).tolist()
    return msg


def contact_wrenches(states: BodyStates, contact_force: np.ndarray) -> list:
    """Each tyre's contact force on its wheel, at the wheel centre where the contract applies it, in the
    wheel frame's (the hull's) axes: x along the hull, z normal to its deck."""
    rot_t = quat_to_matrix(states.hull_quaternion).T
    zero = np.zeros(3)
    return [view_msgs.wrench_stamped(states.stamp_ns, view.wheel_frame(i), rot_t @ f, zero)
            for i, f in enumerate(contact_force)]


def slips(states: BodyStates, channels: dict[str, np.ndarray]) -> list:
    """Each tyre's slip as a vector in its wheel frame: x the longitudinal slip (the egress paper's i; 0 for a
    model that rolls its wheels freely, the linear model), y the lateral slip tan α (the linear model's
    handling; 0 otherwise)."""
    n = len(states.wheel_position)
    slip = channels.get(telemetry.SLIP, np.zeros(n))
    lateral = np.tan(channels.get(telemetry.SLIP_ANGLE, np.zeros(n)))
    return [view_msgs.vector3_stamped(states.stamp_ns, view.wheel_frame(i), np.array([s, lat, 0.0]))
            for i, (s, lat) in enumerate(zip(slip, lateral, strict=True))]


def ground_profile(profile: RampProfile, x_centre: float) -> np.ndarray:
    """World (x, z) of the ground's (sharp-cornered) profile within :data:`GROUND_HALF_LENGTH_M` of
    ``x_centre``: its ends and the ramp's foot and inflection point between them."""
    x0, x1 = x_centre - GROUND_HALF_LENGTH_M, x_centre + GROUND_HALF_LENGTH_M
    xs = np.array([x0, x1] + [x for x in (profile.foot_x, profile.inflection_x) if x0 < x < x1])
    xs.sort()
    return np.column_stack([xs, profile.surface_z(xs)])


def scene(states: BodyStates, spin_angle: np.ndarray, contact_force: np.ndarray, contact_point: np.ndarray,
          in_contact: np.ndarray, radius: float, width: float, profile: RampProfile) -> MarkerArray:
    """The vehicle node's scene markers (frame ``world``): each wheel a cylinder at its centre turned by its
    spin, with two spokes that show the spin; each tyre's contact force an arrow from its footprint; the
    ground under the vehicle as a band."""
    t, w = states.stamp_ns, view.WORLD_FRAME
    rot = quat_to_matrix(states.hull_quaternion)
    markers = []
    spokes = []
    for i, (c, angle) in enumerate(zip(states.wheel_position, spin_angle)):
        q = quat_mul(quat_mul(states.hull_quaternion, spin_quaternion(angle)), _AXIS_Z_TO_Y)
        markers.append(view_msgs.marker(t, w, "wheels", i, Marker.CYLINDER, WHEEL_RGBA, (2 * radius, 2 * radius, width),
                                        pose_=view_msgs.pose(c, q)))
        spin = rot @ quat_to_matrix(spin_quaternion(angle))
        side = np.sign(rot.T @ (c - states.hull_position))[1] or 1.0
        face = c + rot[:, 1] * side * (width / 2 + 0.01)
        for axis in (spin[:, 0], spin[:, 2]):
            spokes += [face - 0.9 * radius * axis, face + 0.9 * radius * axis]
    markers.append(view_msgs.marker(t, w, "wheel_spokes", 0, Marker.LINE_LIST, SPOKE_RGBA, (0.05, 0, 0),
                                    points_=np.array(spokes)))
    for i in range(len(contact_force)):
        # a wheel off the ground has no force: a zero-length arrow at its centre
        start = contact_point[i] if in_contact[i] else states.wheel_position[i]
        markers.append(view_msgs.arrow(t, w, "tyre_force", i, start, contact_force[i] * view.FORCE_SCALE_M_PER_N, 0.06,
                                       FORCE_RGBA))
    ground = ground_profile(profile, float(states.hull_position[0]))
    markers.append(view_msgs.marker(t, w, "ground", 0, Marker.TRIANGLE_LIST, GROUND_RGBA,
                                    points_=view_msgs.strip_triangles(ground, GROUND_HALF_WIDTH_M)))
    return MarkerArray(markers=markers)
