"""The free-decay fit and the lumped heave model of egress_supervisor.float_response."""

from __future__ import annotations

import numpy as np
import pytest

from egress_supervisor.float_response import fit_heave_decay, lumped_heave_period_s


def test_the_fit_recovers_a_damped_oscillation():
    t = np.arange(0.0, 2.4, 0.002)
    sigma, omega = 0.6, 3.1
    z = 0.012 + 0.03 * np.exp(-sigma * t) * np.cos(omega * t + 0.1)
    fit = fit_heave_decay(t, z, period_guess_s=2.5)
    assert fit.z_eq == pytest.approx(0.012, abs=1e-9)
    assert fit.natural_period_s == pytest.approx(2 * np.pi / np.hypot(omega, sigma), rel=1e-7)
    assert fit.damping_ratio == pytest.approx(sigma / np.hypot(omega, sigma), rel=1e-6)
    assert fit.residual_rms < 1e-9


def test_the_lumped_period_of_a_box():
    """400 kg on a 2 m x 1 m waterplane, no added mass: 2 pi sqrt(m / (rho g A)) = 0.889 s."""
    assert lumped_heave_period_s(400.0, 0.0, 1000.0, 10.0, 2.0) == pytest.approx(2 * np.pi * np.sqrt(0.02))
    assert lumped_heave_period_s(400.0, 1200.0, 1000.0, 10.0, 2.0) == pytest.approx(2 * np.pi * np.sqrt(0.08))
