"""The tyre's force in the road plane: slip angle, lateral force and its combination with the drive force.

**Slip angle** (Gillespie 1992, ch. 6; Pacejka, *Tire and Vehicle Dynamics*, 3rd ed. 2012, sec. 1.2): the
wheel's heading and lateral directions in the road plane are ``t = (a × n)/|a × n|`` and ``l = n × t``, with
``a`` the steered wheel's axle direction (the hull's y axis turned by the steer angle δ about the hull's z
axis) and ``n`` the contact normal. From the wheel-centre velocity ``v``,
``α = atan(v·l / max(|v·t|, v_min))`` (positive when the wheel slides to its left); ``v_min`` keeps α finite
at a standstill.

**Lateral force**: the Magic Formula in the form of Bakker, Nyborg & Pacejka (1987, "Tyre modelling for use
in vehicle dynamics studies", SAE 870421), with F_z in kN, α in degrees and F_y in N::

    C = a0,   D = a1 F_z² + a2 F_z,   BCD = a3 sin(a4 atan(a5 F_z)),   B = BCD / (C D),
    E = a6 F_z² + a7 F_z + a8,        F_y0 = -D sin(C atan(B α - E (B α - atan(B α))))

(the force opposes the slip). Load dependence and saturation come from D and BCD. Camber, conicity and
ply steer (the set's a9..a13 shifts) are left out: the wheels do not camber relative to the hull and the
tyre is taken symmetric, so the vehicle runs straight with the wheel straight.

**Combined slip**: a friction ellipse (Wong, *Theory of Ground Vehicles*, 4th ed. 2008, sec. 1.4.4;
Gillespie 1992, ch. 10): the tyre's drive force F_x, at most its friction capacity D, leaves the lateral
force ``F_y = F_y0 sqrt(1 - (F_x / D)²)``. The drive force is applied as demanded (the linear model's
wheels roll without longitudinal slip).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MagicFormula:
    """The lateral Magic Formula's coefficients a0..a8 (F_z in kN, α in degrees, forces in N)."""

    a: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.a) != 9:
            raise ValueError(f"the Magic Formula takes 9 coefficients a0..a8, got {len(self.a)}")

    def peak(self, fz_N: np.ndarray) -> np.ndarray:
        """D, the peak lateral force (the friction capacity), N; 0 for no load."""
        fz = np.maximum(np.asarray(fz_N, dtype=float), 0.0) * 1e-3
        return np.maximum(self.a[1] * fz * fz + self.a[2] * fz, 0.0)

    def cornering_stiffness(self, fz_N: np.ndarray) -> np.ndarray:
        """BCD = -dF_y/dα at α = 0, N/rad."""
        fz = np.maximum(np.asarray(fz_N, dtype=float), 0.0) * 1e-3
        return self.a[3] * np.sin(self.a[4] * np.arctan(self.a[5] * fz)) * (180.0 / np.pi)

    def lateral_force(self, alpha_rad: np.ndarray, fz_N: np.ndarray) -> np.ndarray:
        """F_y0 at slip angle α (rad) and load F_z (N), N; 0 where F_z <= 0."""
        a = self.a
        fz = np.maximum(np.asarray(fz_N, dtype=float), 0.0) * 1e-3
        d = self.peak(fz_N)
        bcd = a[3] * np.sin(a[4] * np.arctan(a[5] * fz))
        b = np.divide(bcd, a[0] * d, out=np.zeros_like(d), where=d > 0)
        e = a[6] * fz * fz + a[7] * fz + a[8]
        x = b * np.degrees(alpha_rad)
        return -d * np.sin(a[0] * np.arctan(x - e * (x - np.arctan(x))))


def wheel_axes(rotation: np.ndarray, steer_rad: np.ndarray, normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Heading ``t`` and lateral ``l`` unit vectors of each steered wheel in its road plane, world, (n, 3) each."""
    axle_hull = np.column_stack([-np.sin(steer_rad), np.cos(steer_rad), np.zeros_like(steer_rad)])
    axle = axle_hull @ rotation.T
    t = np.cross(axle, normal)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    return t, np.cross(normal, t)


def slip_angles(velocity: np.ndarray, heading: np.ndarray, lateral: np.ndarray, min_speed_mps: float) -> np.ndarray:
    """α = atan(v·l / max(|v·t|, v_min)) of each wheel-centre velocity (n, 3), rad."""
    v_t = np.einsum("ij,ij->i", velocity, heading)
    v_l = np.einsum("ij,ij->i", velocity, lateral)
    return np.arctan(v_l / np.maximum(np.abs(v_t), min_speed_mps))


def friction_ellipse(fy0_N: np.ndarray, fx_N: np.ndarray, capacity_N: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The drive force limited to the capacity D and the lateral force it leaves: (F_x, F_y), N."""
    fx = np.clip(fx_N, -capacity_N, capacity_N)
    used = np.divide(fx, capacity_N, out=np.zeros_like(fx), where=capacity_N > 0)
    return fx, fy0_N * np.sqrt(np.maximum(0.0, 1.0 - used * used))
