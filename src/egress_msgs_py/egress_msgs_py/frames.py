"""Frame conventions of the contract as functions (docs/architecture.md, "Frames and units").

Quaternions are (w, x, y, z) and rotate hull-frame vectors into the world frame (x forward,
y left, z up); pitch is the rotation about +y, positive bow down.
"""

from __future__ import annotations

import numpy as np


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrix (hull -> world) of a (w, x, y, z) quaternion (normalised here)."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def pitch_of(q: np.ndarray) -> np.ndarray | float:
    """Pitch (rad, about +y, positive bow down) of pure-pitch quaternions (..., 4)."""
    q = np.asarray(q, dtype=float)
    return 2.0 * np.arctan2(q[..., 2], q[..., 0])


def roll_pitch_yaw(q: np.ndarray) -> np.ndarray:
    """Tait-Bryan angles (roll φ about x, pitch θ about y, yaw ψ about z; R = R_z(ψ) R_y(θ) R_x(φ)) of
    quaternions (..., 4), rad, (..., 3). Roll is positive left side up, pitch positive bow down, yaw positive
    to the left (counter-clockwise seen from above)."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    roll = np.arctan2(2 * (y * z + w * x), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - x * z), -1.0, 1.0))
    yaw = np.arctan2(2 * (x * y + w * z), 1 - 2 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=-1)
