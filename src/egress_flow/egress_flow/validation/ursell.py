"""Added mass and radiation damping of a half-immersed circular cylinder in heave and sway: Ursell's multipoles.

F. Ursell (1949), "On the heaving motion of a circular cylinder on the surface of a fluid", Q. J. Mech.
Appl. Math. 2, 218-231: two-dimensional linear potential flow, deep water, time factor e^{-i omega t}.
Polar coordinates about the cylinder's centre on the still surface, x = r sin(theta) across, y = r cos(theta)
downward, the wetted half r = R, |theta| <= pi/2; K = omega^2 / g; lengths in units of R below.  The
potential per unit velocity V of the motion is a wave term at the centre and multipoles, each satisfying
Laplace's equation and the free-surface condition K phi + phi_y = 0 on y = 0.  Heave (symmetric in x)::

    phi = alpha (phi_c + i phi_s) + sum_{m=1}^{M} p_m phi_m,
    phi_c = pi e^{-K y} cos(K x),
    phi_s = pi e^{-K y} sin(K |x|) - Re F(|x| - i y),   F(z) = int_0^inf e^{-k z} / (k - i K) dk
                                                             = e^{-i K z} E_1(-i K z),
    phi_m = r^{-2m} cos(2 m theta) + K / (2m - 1) r^{-(2m - 1)} cos((2m - 1) theta),

Ursell's source functions (the wave-free integral written in closed form with the exponential integral
E_1; phi_s ~ log r at the centre, and both tend to pi e^{-K y} (cos, sin)(K |x|) far away, so
phi_c + i phi_s is the outgoing wave source) and his multipoles.  Sway (antisymmetric in x) takes the
x-derivatives of the two source functions (the horizontal wave dipole, outgoing i pi K e^{-K y} e^{i K |x|}
sgn x far away) and the antisymmetric multipoles of the same construction,
r^{-(2m + 1)} sin((2m + 1) theta) + K / (2m) r^{-2m} sin(2 m theta), m >= 1 (each checked here against the
free-surface condition at theta = pi/2).  The complex alpha and p_m satisfy the body condition
d phi / d r = n . e (cos(theta) in heave, sin(theta) in sway) on r = 1 in the least-squares sense at
collocation points over 0 < theta < pi/2 (Ursell's method).  The force along the motion, from the
linearised pressure p = i omega rho phi V, is F = -(i omega rho) V J, J = 2 R int_0^{pi/2} phi n . e
R d theta, and F = (i omega A - B) V defines::

    A = -rho Re J,       B = -omega rho Im J.

The far field's |phi| = P per unit velocity (P = pi |alpha| in heave, pi K |alpha| in sway) makes waves
K P times the motion's amplitude, and the energy the two wave trains carry, rho g^2 a_w^2 / (2 omega), is
the power B omega^2 a^2 / 2 the motion puts in (the energy balance of radiation, e.g. Newman 1977,
"Marine Hydrodynamics", ch. 6): B / (rho omega pi R^2 / 2) = 2 P^2 / pi, a second value of the damping
(tests).  Limits (derived; tests): as K R -> infinity the free surface becomes phi = 0, and the half
cylinder and its image in it make a whole circle, heaving as one body (A33 -> rho pi R^2 / 2) or with the
halves swaying oppositely (its Fourier series gives A22 -> 2 rho R^2 / pi, i.e. 4 / pi^2 in the
normalisation); as K R -> 0 the free surface becomes a rigid lid in sway (A22 -> rho pi R^2 / 2, B22 -> 0)
and in heave the source carries the body's volume flux 2 R V, alpha -> 2 R / pi, so
B33 / (rho omega pi R^2 / 2) -> 8 / pi.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import exp1

MULTIPOLES = 12
"""Multipoles of the series (M): the coefficients change by less than 1e-4 from 12 to 24 for K R <= 3 (the
body condition's residual falls only as about 1 / M: the waterline, where the body meets the free surface,
is a weak singularity of the solution)."""

COLLOCATION = 48
"""Collocation points on the quarter circle: four times the unknowns, midpoints of equal arcs (theta = 0,
where F's argument meets E_1's branch cut, is not one of them)."""

MODES = ("heave", "sway")

QUADRATURE = 64
"""Gauss-Legendre points of the force integral over the quarter circle (the integrand is smooth there)."""


def _wave_terms(k: float, theta: np.ndarray, mode: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The wave term's two parts (heave: the source phi_c, phi_s; sway: their x-derivatives) and their radial
    derivatives on r = 1, theta in (0, pi/2] (dimensionless, R = 1)."""
    x, y = np.sin(theta), np.cos(theta)
    z = x - 1j * y
    f = np.exp(-1j * k * z) * exp1(-1j * k * z)
    df = -1.0 / z - 1j * k * f  # F'(z)
    wave = np.pi * np.exp(-k * y)
    # d/dr of Re G(x - i y) for analytic G: sin(theta) Re G' + cos(theta) Im G'
    if mode == "heave":
        c, s = wave * np.cos(k * x), wave * np.sin(k * x) - f.real
        dc = -k * wave * np.cos(k * x - theta)
        ds = -k * wave * np.sin(k * x - theta) - (np.sin(theta) * df.real + np.cos(theta) * df.imag)
    else:
        d2f = 1.0 / z**2 - 1j * k * df  # F''(z)
        c, s = -k * wave * np.sin(k * x), k * wave * np.cos(k * x) - df.real
        dc = k * k * wave * np.sin(k * x - theta)
        ds = -k * k * wave * np.cos(k * x - theta) - (np.sin(theta) * d2f.real + np.cos(theta) * d2f.imag)
    return c, dc, s, ds


def _multipoles(k: float, theta: np.ndarray, m_max: int, mode: str) -> tuple[np.ndarray, np.ndarray]:
    """The multipoles and their radial derivatives on r = 1, columns m = 1 .. m_max."""
    m = np.arange(1, m_max + 1)[None, :]
    t = theta[:, None]
    if mode == "heave":
        return (np.cos(2 * m * t) + k / (2 * m - 1) * np.cos((2 * m - 1) * t),
                -2 * m * np.cos(2 * m * t) - k * np.cos((2 * m - 1) * t))
    return (np.sin((2 * m + 1) * t) + k / (2 * m) * np.sin(2 * m * t),
            -(2 * m + 1) * np.sin((2 * m + 1) * t) - k * np.sin(2 * m * t))


def coefficients(k_r: float, mode: str = "heave", multipoles: int = MULTIPOLES) -> dict[str, float]:
    """The added mass and radiation damping of the semicircle in ``mode`` (heave or sway) at K R = omega^2 R / g.

    Returns ``added_mass`` A / (rho pi R^2 / 2), ``damping`` B / (rho omega pi R^2 / 2), the same damping
    from the radiated waves' energy flux (``damping_from_waves``), the wave amplitude over the motion's
    amplitude (``wave_amplitude_ratio``) and the RMS residual of the body condition (``residual``).
    """
    if mode not in MODES:
        raise ValueError(f"mode {mode!r} is not allowed: expected one of {', '.join(MODES)}")
    if isinstance(k_r, bool) or not (isinstance(k_r, (int, float)) and math.isfinite(k_r) and k_r > 0):
        raise ValueError(f"K R = {k_r!r} is not allowed: expected a finite number > 0")
    k = float(k_r)
    normal = np.cos if mode == "heave" else np.sin  # n . (the motion's direction) on r = 1
    n = max(COLLOCATION, 4 * (multipoles + 1))
    theta = (np.arange(n) + 0.5) * (0.5 * np.pi / n)
    _, dc, _, ds = _wave_terms(k, theta, mode)
    _, dm = _multipoles(k, theta, multipoles, mode)
    matrix = np.column_stack([dc + 1j * ds, dm])
    coef, *_ = np.linalg.lstsq(matrix, normal(theta).astype(complex), rcond=None)
    residual = float(np.sqrt(np.mean(np.abs(matrix @ coef - normal(theta)) ** 2)))
    nodes, weights = np.polynomial.legendre.leggauss(QUADRATURE)
    tq = 0.25 * np.pi * (nodes + 1.0)
    wq = 0.25 * np.pi * weights
    c, _, s, _ = _wave_terms(k, tq, mode)
    pm, _ = _multipoles(k, tq, multipoles, mode)
    phi = coef[0] * (c + 1j * s) + pm @ coef[1:]
    j = 2.0 * np.sum(wq * phi * normal(tq))
    half_area = 0.5 * np.pi
    far = np.pi * abs(coef[0]) * (1.0 if mode == "heave" else k)  # |phi| of the far field per unit velocity
    return {
        "added_mass": float(-j.real / half_area),
        "damping": float(-j.imag / half_area),
        "damping_from_waves": float(2.0 * far**2 / np.pi),
        "wave_amplitude_ratio": float(k * far),
        "residual": residual,
    }


__all__ = ["coefficients", "MODES", "MULTIPOLES"]
