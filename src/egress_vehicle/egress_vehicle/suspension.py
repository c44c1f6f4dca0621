"""Nonlinear suspension of the egress paper, section 3.4 (vertical and horizontal wheel-hull forces).

Every force here acts on the wheel, along the hull axes; the hull gets the
opposite (equal and opposite pairing, section 3.4 assumption 6). Δz is the
vertical wheel-hull travel (0 at full rebound, Δz_r at equilibrium, Δz_r + Δz_j
at full jounce), Δw = dΔz/dt its rate (wheel moving up relative to the hull),
Δx the wheel's forward displacement from its hull equilibrium position and Δu
its rate. Each function returns the force and its local rates
``k = -dF/d(travel)`` and ``c = -dF/d(rate)``, which the 6DOF side uses to
integrate the stiff couplings implicitly (section 4.5).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from egress_msgs_py.compiled import jit

from .polynomial import horner

Array = np.ndarray


def limiter_damping_rate(zeta: float, wheel_mass: float, stiffness: float) -> float:
    """β = 2 ζ sqrt(m_w k): the damping rate of ratio ζ (printed sqrt(2 ζ m_w k), see errata)."""
    return 2.0 * zeta * np.sqrt(wheel_mass * stiffness)


def cylinder_spring(dz: Array, c_fcyl: Array, full_travel: float, dc_fcyl: Array | None = None
                    ) -> tuple[Array, Array]:
    """F_S,spring,cyl = -Σ_{i=0}^{6} c_Fcyl,i Δz^i, held at its end values outside 0 < Δz <= Δz_r + Δz_j
    (:func:`_cylinder_spring`).

    Args:
        dc_fcyl: the coefficients of the polynomial's derivative, if computed once beforehand.

    Returns:
        (force on the wheel along hull z, N; -dF/dΔz, N/m).
    """
    c_fcyl = np.asarray(c_fcyl, dtype=float)
    dc_fcyl = np.polynomial.polynomial.polyder(c_fcyl) if dc_fcyl is None else dc_fcyl
    return _cylinder_spring(np.asarray(dz, dtype=float), c_fcyl, full_travel, np.asarray(dc_fcyl, dtype=float))


@jit
def _cylinder_spring(dz: Array, c_fcyl: Array, full_travel: float, dc_fcyl: Array) -> tuple[Array, Array]:
    """:func:`cylinder_spring` with the derivative's coefficients given, compiled."""
    z = np.minimum(np.maximum(dz, 0.0), full_travel)
    inside = (dz > 0.0) & (dz <= full_travel)
    return -horner(z, c_fcyl), np.where(inside, horner(z, dc_fcyl), 0.0)


@jit
def rebound_limiter(dz: Array, dw: Array, k_rl: float, beta_rl: float) -> tuple[Array, Array, Array]:
    """Rebound limiter: spring -k_rl Δz and one-sided damping -β_rl Δw for Δz <= 0, damping only while Δw <= 0.

    Returns:
        (force on the wheel, N; -dF/dΔz, N/m; -dF/dΔw, N s/m).
    """
    active = dz <= 0.0
    k = k_rl * active
    c = beta_rl * (active & (dw <= 0.0))
    return -k * dz - c * dw, k, c


@jit
def jounce_limiter(dz: Array, dw: Array, k_jl: float, beta_jl: float, full_travel: float
                   ) -> tuple[Array, Array, Array]:
    """Jounce limiter (bump stop): -k_jl (Δz - Δz_r - Δz_j) and -β_jl Δw for Δz >= Δz_r + Δz_j.

    The damping acts only while Δw >= 0 (compressing the stop).

    Returns:
        (force on the wheel, N; -dF/dΔz, N/m; -dF/dΔw, N s/m).
    """
    active = dz >= full_travel
    k = k_jl * active
    c = beta_jl * (active & (dw >= 0.0))
    return -k * (dz - full_travel) - c * dw, k, c


def cylinder_damping(dw: Array, c_betacyl: Array, dc_betacyl: Array | None = None) -> tuple[Array, Array]:
    """F_S,damping,cyl = -β_cyl Δw with β_cyl = Σ_{i=0}^{3} c_βcyl,i Δw^i, β_cyl kept >= 0 (a damper only dissipates;
    :func:`_cylinder_damping`).

    Args:
        dc_betacyl: the coefficients of dβ/dΔw, if computed once beforehand.

    Returns:
        (force on the wheel, N; -dF/dΔw = β + Δw dβ/dΔw, N s/m).
    """
    c_betacyl = np.asarray(c_betacyl, dtype=float)
    dc_betacyl = np.polynomial.polynomial.polyder(c_betacyl) if dc_betacyl is None else dc_betacyl
    return _cylinder_damping(np.asarray(dw, dtype=float), c_betacyl, np.asarray(dc_betacyl, dtype=float))


@jit
def _cylinder_damping(dw: Array, c_betacyl: Array, dc_betacyl: Array) -> tuple[Array, Array]:
    """:func:`cylinder_damping` with the derivative's coefficients given, compiled."""
    beta_raw = horner(dw, c_betacyl)
    positive = beta_raw > 0.0
    beta = np.where(positive, beta_raw, 0.0)
    dbeta = np.where(positive, horner(dw, dc_betacyl), 0.0)
    return -beta * dw, beta + dw * dbeta


@jit
def horizontal(dx: Array, du: Array, k_hor: float, beta_hor: float) -> tuple[Array, Array, Array]:
    """F_SH = -k_hor Δx - β_hor Δu (section 3.4), β_hor = 2 ζ_hor sqrt(m_w k_hor).

    Returns:
        (force on the wheel along hull x, N; k_hor; β_hor).
    """
    return -k_hor * dx - beta_hor * du, np.full_like(dx, k_hor), np.full_like(dx, beta_hor)


@jit
def vertical(dz: Array, dw: Array, c_fcyl: Array, dc_fcyl: Array, full_travel: float, c_betacyl: Array,
             dc_betacyl: Array, k_rl: float, beta_rl: float, k_jl: float, beta_jl: float
             ) -> tuple[Array, Array, Array]:
    """F_SV, the sum of the six vertical terms (cylinder spring and damping, rebound and jounce limiters), with
    its rates (-dF/dΔz, -dF/dΔw)."""
    f_s, k_s = _cylinder_spring(dz, c_fcyl, full_travel, dc_fcyl)
    f_d, c_d = _cylinder_damping(dw, c_betacyl, dc_betacyl)
    f_r, k_r, c_r = rebound_limiter(dz, dw, k_rl, beta_rl)
    f_j, k_j, c_j = jounce_limiter(dz, dw, k_jl, beta_jl, full_travel)
    return f_s + f_d + f_r + f_j, k_s + k_r + k_j, c_d + c_r + c_j


@jit
def _loads(travel: Array, rate: Array, c_fcyl: Array, dc_fcyl: Array, full_travel: float, c_betacyl: Array,
           dc_betacyl: Array, k_rl: float, beta_rl: float, k_jl: float, beta_jl: float, k_hor: float,
           beta_hor: float) -> tuple[Array, Array, Array]:
    """The (n, 2) force, stiffness and damping of :meth:`Suspension.loads`: :func:`horizontal` in column 0,
    :func:`vertical` in column 1."""
    fx, kx, cx = horizontal(travel[:, 0], rate[:, 0], k_hor, beta_hor)
    fz, kz, cz = vertical(travel[:, 1], rate[:, 1], c_fcyl, dc_fcyl, full_travel, c_betacyl, dc_betacyl,
                          k_rl, beta_rl, k_jl, beta_jl)
    force, stiffness, damping = np.empty((fx.shape[0], 2)), np.empty((fx.shape[0], 2)), np.empty((fx.shape[0], 2))
    force[:, 0], stiffness[:, 0], damping[:, 0] = fx, kx, cx
    force[:, 1], stiffness[:, 1], damping[:, 1] = fz, kz, cz
    return force, stiffness, damping


@dataclass(frozen=True)
class SuspensionLoads:
    """Suspension forces on the wheels and their rates, arrays (n, 2) along hull (x, z)."""

    force: Array
    stiffness: Array
    damping: Array


@dataclass(frozen=True)
class SuspensionConfig:
    """The section-3.4 suspension's parameters (``suspension.*``, ``vehicle.wheel_mass_kg``), SI."""

    wheel_mass_kg: float
    """m_w, the mass the limiters' and the horizontal spring's damping ratios refer to."""
    rebound_stroke_m: float
    """Δz_r (equilibrium travel)."""
    jounce_stroke_m: float
    """Δz_j."""
    c_fcyl: tuple[float, ...]
    """Cylinder spring force F(z), N/m^i, c_0 first."""
    c_betacyl: tuple[float, ...]
    """Cylinder damping rate β(Δw), N s/m^(i+1), c_0 first."""
    k_rl: float
    """Rebound limiter stiffness, N/m."""
    zeta_rl: float
    """Rebound limiter damping ratio."""
    k_jl: float
    """Jounce limiter stiffness, N/m."""
    zeta_jl: float
    """Jounce limiter damping ratio."""
    k_hor: float
    """Horizontal stiffness, N/m."""
    zeta_hor: float
    """Horizontal damping ratio."""

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> SuspensionConfig:
        """The suspension of a validated parameter dict."""
        return cls(wheel_mass_kg=p["vehicle.wheel_mass_kg"], rebound_stroke_m=p["suspension.rebound_stroke_m"],
                   jounce_stroke_m=p["suspension.jounce_stroke_m"], c_fcyl=tuple(p["suspension.c_fcyl"]),
                   c_betacyl=tuple(p["suspension.c_betacyl"]), k_rl=p["suspension.k_rl"],
                   zeta_rl=p["suspension.zeta_rl"], k_jl=p["suspension.k_jl"], zeta_jl=p["suspension.zeta_jl"],
                   k_hor=p["suspension.k_hor"], zeta_hor=p["suspension.zeta_hor"])


class Suspension:
    """The section-3.4 suspension, identical at every wheel (assumption 7 with one parameter set)."""

    def __init__(self, config: SuspensionConfig):
        c = config
        m_w = c.wheel_mass_kg
        self.full_travel = c.rebound_stroke_m + c.jounce_stroke_m
        self.c_fcyl = np.asarray(c.c_fcyl, dtype=float)
        self.c_betacyl = np.asarray(c.c_betacyl, dtype=float)
        self.dc_fcyl = np.polynomial.polynomial.polyder(self.c_fcyl)
        self.dc_betacyl = np.polynomial.polynomial.polyder(self.c_betacyl)
        self.k_rl, self.k_jl, self.k_hor = c.k_rl, c.k_jl, c.k_hor
        self.beta_rl = limiter_damping_rate(c.zeta_rl, m_w, self.k_rl)
        self.beta_jl = limiter_damping_rate(c.zeta_jl, m_w, self.k_jl)
        self.beta_hor = limiter_damping_rate(c.zeta_hor, m_w, self.k_hor)
        self._vertical_constants = (self.c_fcyl, self.dc_fcyl, self.full_travel, self.c_betacyl, self.dc_betacyl,
                                    self.k_rl, self.beta_rl, self.k_jl, self.beta_jl)

    def vertical(self, dz: Array, dw: Array) -> tuple[Array, Array, Array]:
        """F_SV with its rates (:func:`vertical`) for this suspension."""
        return vertical(np.asarray(dz, dtype=float), np.asarray(dw, dtype=float), *self._vertical_constants)

    def loads(self, travel: Array, rate: Array) -> SuspensionLoads:
        """Forces on the wheels for travel (n, 2) = (Δx, Δz) and rate (n, 2) = (Δu, Δw)."""
        travel, rate = np.atleast_2d(np.asarray(travel, dtype=float)), np.atleast_2d(np.asarray(rate, dtype=float))
        force, stiffness, damping = _loads(travel, rate, *self._vertical_constants, self.k_hor, self.beta_hor)
        return SuspensionLoads(force=force, stiffness=stiffness, damping=damping)
