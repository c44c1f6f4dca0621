"""Water and air properties and the one-fluid mixture of the VOF formulation.

Properties default to the egress paper's Table 1 (water 999.98 kg/m^3,
1.51e-3 Pa s; air 1.18415 kg/m^3, 1.86e-5 Pa s; surface tension 0.072 N/m).
The one-fluid (VOF) mixture with water volume fraction alpha has
``rho = alpha rho_w + (1 - alpha) rho_a`` and ``mu = alpha mu_w + (1 - alpha) mu_a``
(Hirt & Nichols 1981; Tryggvason, Scardovelli & Zaleski, "Direct Numerical
Simulations of Gas-Liquid Multiphase Flows", 2011, eq. 3.8).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

GRAVITY = 9.81
"""Gravity in m/s^2: the project's ``sim.gravity_mps2`` default (the egress paper does not state its value)."""


@dataclass(frozen=True)
class Fluids:
    """Two-phase fluid properties (SI)."""

    rho_water: float = 999.98
    mu_water: float = 1.51e-3
    rho_air: float = 1.18415
    mu_air: float = 1.86e-5
    sigma: float = 0.072
    gravity: float = GRAVITY

    def __post_init__(self) -> None:
        for name in ("rho_water", "mu_water", "rho_air", "mu_air"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"fluid property {name} = {value!r} is not allowed: expected a finite number > 0")
        if not (np.isfinite(self.sigma) and self.sigma >= 0):
            raise ValueError(f"surface tension sigma = {self.sigma!r} N/m is not allowed: expected a finite number >= 0")
        if not (np.isfinite(self.gravity) and self.gravity >= 0):
            raise ValueError(f"gravity = {self.gravity!r} m/s^2 is not allowed: expected a finite number >= 0")
        if self.rho_air >= self.rho_water:
            raise ValueError(f"rho_air = {self.rho_air!r} kg/m^3 is not allowed: "
                             f"expected less than rho_water = {self.rho_water!r}")

    def density(self, alpha: np.ndarray) -> np.ndarray:
        """Mixture density rho(alpha) in kg/m^3."""
        return self.rho_air + (self.rho_water - self.rho_air) * alpha

    def viscosity(self, alpha: np.ndarray) -> np.ndarray:
        """Mixture dynamic viscosity mu(alpha) in Pa s (arithmetic mean)."""
        return self.mu_air + (self.mu_water - self.mu_air) * alpha
