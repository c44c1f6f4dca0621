"""The linear single-track (bicycle) model's steady-state closed forms: the reference the handling checks
compare the 6DOF vehicle with (tests/nodes/test_handling_in_process.py, docs/ride.md).

For a vehicle of mass m, wheelbase L, the CG a behind the front axle and b ahead of the rear one, and axle
cornering stiffnesses C_f, C_r (Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, eqs. 6-15 to 6-18;
Rajamani, *Vehicle Dynamics and Control*, 2012, sec. 3.3):

    K = m b / (L C_f) - m a / (L C_r)        understeer gradient, rad per m/s² (δ = L / R + K a_y)
    r / δ = V / (L + K V²)                   steady-state yaw-rate gain

The cornering stiffness of each tyre is the Magic Formula's BCD = a3 sin(a4 atan(a5 F_z)) N/deg at its static
load (Bakker, Nyborg & Pacejka 1987), written out here from the coefficients rather than taken from
:mod:`.lateral_tire`; the static axle loads come from the masses and their x positions.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class SingleTrack:
    mass_kg: float
    a_m: float
    b_m: float
    c_front_Nprad: float
    c_rear_Nprad: float

    @property
    def wheelbase_m(self) -> float:
        return self.a_m + self.b_m

    @property
    def understeer_gradient(self) -> float:
        """K, rad per m/s²."""
        m, a, b, L = self.mass_kg, self.a_m, self.b_m, self.wheelbase_m
        return m * b / (L * self.c_front_Nprad) - m * a / (L * self.c_rear_Nprad)

    def yaw_rate_gain(self, speed_mps: float) -> float:
        """r / δ, 1/s."""
        return speed_mps / (self.wheelbase_m + self.understeer_gradient * speed_mps ** 2)

    @classmethod
    def of(cls, p: Mapping[str, Any]) -> SingleTrack:
        """The single-track model of a scenario's two-axle vehicle (front axle at the largest wheel x)."""
        x = p["vehicle.wheel_x_m"]
        x_f, x_r = max(x), min(x)
        m_h, m_w, g = p["vehicle.hull_mass_kg"], p["vehicle.wheel_mass_kg"], p["sim.gravity_mps2"]
        mass = m_h + m_w * len(x)
        x_cg = m_w * sum(x) / mass                        # the hull's CG is its frame's origin
        a, b = x_f - x_cg, x_cg - x_r
        n_f, n_r = sum(1 for xi in x if xi == x_f), sum(1 for xi in x if xi == x_r)
        coeff = p["handling.tire_mf_coefficients"]

        def stiffness(fz_N: float) -> float:
            fz = fz_N * 1e-3
            return coeff[3] * math.sin(coeff[4] * math.atan(coeff[5] * fz)) * 180.0 / math.pi

        weight = mass * g
        return cls(mass, a, b, n_f * stiffness(weight * b / (a + b) / n_f), n_r * stiffness(weight * a / (a + b) / n_r))
