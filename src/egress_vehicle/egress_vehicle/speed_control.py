"""The speed controller of the handling manoeuvres: a PI law on the hull's forward speed.

The total drive force is ``F = (m / τ) (e + (1 / T_i) ∫ e dt)``, e = v_ref - v, with m the vehicle's
mass: a first-order speed loop of time constant τ for the bare mass, whose integral term removes the
steady error a constant resistance (the steered wheels' drag in a turn) would leave (Åström & Murray,
*Feedback Systems*, 2008, sec. 10.3). The force is shared over the wheels by the handling model.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SpeedControl:
    """Gains of the speed loop (``handling.target_speed_mps``, ``handling.speed_*``)."""

    target_mps: float
    mass_kg: float
    time_constant_s: float
    integral_time_s: float


class SpeedController:
    """The PI loop with its integral as state."""

    def __init__(self, config: SpeedControl):
        self.c = config
        self.integral = 0.0
        """∫ e dt, m."""

    def force(self, speed_mps: float, dt: float) -> float:
        """The total drive force for the forward speed at this step, N (the integral advanced by ``dt``)."""
        c = self.c
        error = c.target_mps - speed_mps
        force = c.mass_kg / c.time_constant_s * (error + self.integral / c.integral_time_s)
        self.integral += error * dt
        return force
