"""The heave of a hull released off its equilibrium, against the ride paper's water model (its Eqs.
11-12, Archimedes, and its 1-DOF buoyancy time history).

* The recorded CG height is fitted (least squares, ``scipy.optimize.curve_fit``) over its first cycles
  with the free decay of a linear 1-DOF oscillator, ``z(t) = z_eq + a e^{-σ t} cos(ω_d t + φ)``: its
  equilibrium z_eq (so the draft) and its natural frequency ``ω_n = sqrt(ω_d² + σ²)``.
* The lumped 1-DOF model it is checked against: ``(m + a_33) z̈ + ρ g A_wp z = 0`` with A_wp the hull's
  waterplane area (length x beam of a box) and a_33 the heave added mass the flow measures from its own
  projection (``hull_added_mass`` of the step statistics, :mod:`egress_flow.added_mass`), averaged over
  the fitted stretch: ``T = 2π sqrt((m + a_33) / (ρ g A_wp))``; the Archimedes draft of a box is
  ``L = m / (ρ A_wp)`` (Eq. 12, :func:`egress_flow.hydrostatics.archimedes_depth`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

FIT_SPAN_S = 2.4
"""How much of the record from the release the decay is fitted over: about the first heave period of the
Table 4 hulls (2.0-2.2 s with the 2-D flow's added mass); later the waves the hull radiated and the
tank's own slow motions, which a 1-DOF decay does not have, are as large as what is left of it."""


@dataclass(frozen=True)
class HeaveDecay:
    """A fitted free heave decay: equilibrium CG height (m), amplitude (m), decay rate σ (1/s), damped
    frequency ω_d (rad/s), phase (rad), and the RMS of the fit's residual (m)."""

    z_eq: float
    amplitude: float
    decay_rate: float
    damped_omega: float
    phase: float
    residual_rms: float

    @property
    def natural_period_s(self) -> float:
        """2π / ω_n, ω_n = sqrt(ω_d² + σ²)."""
        return 2.0 * np.pi / float(np.hypot(self.damped_omega, self.decay_rate))

    @property
    def damping_ratio(self) -> float:
        return self.decay_rate / float(np.hypot(self.damped_omega, self.decay_rate))

    def __call__(self, t: np.ndarray) -> np.ndarray:
        return _decay(np.asarray(t, dtype=float), self.z_eq, self.amplitude, self.decay_rate, self.damped_omega,
                      self.phase)


class NotADecay(ValueError):
    """A heave record that does not fit a free decay (the least-squares fit does not converge)."""


def _decay(t: np.ndarray, z_eq: float, a: float, sigma: float, omega: float, phase: float) -> np.ndarray:
    return z_eq + a * np.exp(-sigma * t) * np.cos(omega * t + phase)


def fit_heave_decay(t: np.ndarray, z: np.ndarray, period_guess_s: float) -> HeaveDecay:
    """The free decay fitted to CG heights ``z`` at times ``t`` (from the release), started from a period guess.

    Raises:
        NotADecay: the fit does not converge (a record that is not a decaying oscillation).
    """
    t, z = np.asarray(t, dtype=float), np.asarray(z, dtype=float)
    z_end = float(z[-1])
    guess = (z_end, float(z[0] - z_end), 0.5, 2.0 * np.pi / period_guess_s, 0.0)
    try:
        p, _ = scipy.optimize.curve_fit(_decay, t, z, p0=guess, maxfev=20000)
    except RuntimeError as exc:
        raise NotADecay(f"the heave record does not fit a free decay: {exc}") from None
    z_eq, a, sigma, omega, phase = (float(v) for v in p)
    if omega < 0.0:
        omega, phase = -omega, -phase
    fit = HeaveDecay(z_eq, a, sigma, omega, phase, 0.0)
    return HeaveDecay(z_eq, a, sigma, omega, phase, float(np.sqrt(np.mean((fit(t) - z) ** 2))))


def lumped_heave_period_s(mass_kg: float, added_mass_kg: float, density: float, gravity: float,
                          waterplane_area_m2: float) -> float:
    """``2π sqrt((m + a_33) / (ρ g A_wp))`` (module docstring)."""
    return 2.0 * np.pi * float(np.sqrt((mass_kg + added_mass_kg) / (density * gravity * waterplane_area_m2)))

