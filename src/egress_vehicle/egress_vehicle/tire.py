"""Wong tyre on a hard substrate: egress paper section 3.5 (after Wong, *Theory of Ground Vehicles*, 2008).

Every function works elementwise on numpy arrays over wheels. Symbols follow
the paper: d is the wheel-substrate overlap (normal to the surface), δ the tyre
deflection, p_inf the inflation pressure, D_w = 2 R_w. Where the printed
equation is not taken literally the docstring says so and docs/errata.md
names the test that pins the form used.

The wheel spin equation T_P + T_F - T_T = I_w,r dω/dt is advanced by
:func:`implicit_spin` (backward Euler solved to round-off), so that the
tractive force the tyre exerts at the end of the step balances the torques
exactly when the tread is stiff: the force does not depend on the step size.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from egress_msgs_py.compiled import elementwise, jit
from egress_msgs_py.errors import ConfigError

from .polynomial import horner, polyval

Array = np.ndarray


# ---------------------------------------------------------------------------- once per run (section 4.4)
def inflation_pressure(wheel_load_kg: float, c_pi: Array) -> float:
    """p_inf = Σ_{i=0}^{3} c_pi,i (m/8)^i, with m/8 the equilibrium wheel load in kg (section 3.5).

    Raises:
        ConfigError: the pressure is not positive (the load is below what the fit covers).
    """
    p = float(polyval(wheel_load_kg, c_pi))
    if not p > 0.0:
        raise ConfigError(f"tyre inflation pressure {p:g} Pa from the wheel load {wheel_load_kg:g} kg "
                          "(tire.c_pi) is not allowed: expected > 0")
    return p


def normal_rate(p_inf: float, c_kn: Array) -> float:
    """k_N = Σ_{i=0}^{2} c_kN,i p_inf^i (section 3.5; printed without the power i, see errata).

    Raises:
        ConfigError: the rate is not positive.
    """
    k = float(polyval(p_inf, c_kn))
    if not k > 0.0:
        raise ConfigError(f"tyre normal rate k_N {k:g} N/m at p_inf {p_inf:g} Pa (tire.c_kn) is not allowed: "
                          "expected > 0")
    return k


def equilibrium_deflection(vehicle_mass: float, n_wheels: int, gravity: float, k_n: float) -> float:
    """δ_eq = m g / (8 k_N) (section 3.5), with the wheel count n in place of 8."""
    return vehicle_mass * gravity / (n_wheels * k_n)


# ---------------------------------------------------------------------------- contact patch
# The per-wheel formulas below are compiled (``egress_msgs_py.compiled.jit``) and called on float arrays or
# floats: :func:`patch` runs them all over the wheels in one kernel call per step. The functions that take a
# fit's coefficients convert them (and a list or a number of deflections) to arrays first, then call their
# compiled form.
def _floats(x: Array | float) -> Array:
    return np.asarray(x, dtype=float)


@jit
def deflection(d: Array, max_deflection: float) -> Array:
    """δ = d for d <= δ_max, else δ_max (section 3.5); 0 without overlap."""
    return np.minimum(np.maximum(d, 0.0), max_deflection)


def mass_load_coefficients(p_inf: float, c_ml: Array) -> tuple[float, float, float]:
    """a_i = Σ_{j=0}^{3} c_mL,ij p_inf^j (i = 1..3), so that m_L = Σ_{i=1}^{3} a_i δ^i at this pressure.

    Args:
        c_ml: 12 coefficients, row-major (i = 1..3, j = 0..3).
    """
    a = np.asarray(c_ml, dtype=float).reshape(3, 4) @ (p_inf ** np.arange(4.0))
    return float(a[0]), float(a[1]), float(a[2])


def mass_load(delta: Array, p_inf: float, c_ml: Array,
              a: tuple[float, float, float] | None = None) -> Array:
    """Effective mass load m_L = Σ_{i=1}^{3} Σ_{j=0}^{3} c_mL,ij p_inf^j δ^i, kg (:func:`_mass_load`).

    The printed form, Σ_i Σ_j 10^(c_ij p^j) d^i with j = 1..3, is read as this
    bivariate polynomial of the stated 3x4 matrix (row i: δ^i, column j: p^j), in
    δ, which is limited at δ_max, rather than d (see errata).

    Args:
        c_ml: 12 coefficients, row-major (i = 1..3, j = 0..3).
        a: :func:`mass_load_coefficients` of ``p_inf`` and ``c_ml``, if computed once beforehand.
    """
    return _mass_load(_floats(delta), *(mass_load_coefficients(p_inf, c_ml) if a is None else a))


@jit
def _mass_load(delta: Array, a0: float, a1: float, a2: float) -> Array:
    """m_L = δ (a_1 + δ (a_2 + δ a_3)) with the :func:`mass_load_coefficients` a_i."""
    return delta * (a0 + delta * (a1 + delta * a2))


def mass_load_rate(delta: Array, p_inf: float, c_ml: Array,
                   a: tuple[float, float, float] | None = None) -> Array:
    """d m_L / d δ, kg/m (``a`` as in :func:`mass_load`; :func:`_mass_load_rate`)."""
    return _mass_load_rate(_floats(delta), *(mass_load_coefficients(p_inf, c_ml) if a is None else a))


@jit
def _mass_load_rate(delta: Array, a0: float, a1: float, a2: float) -> Array:
    """d m_L / d δ = a_1 + δ (2 a_2 + 3 δ a_3) with the :func:`mass_load_coefficients` a_i."""
    return a0 + delta * (2.0 * a1 + 3.0 * delta * a2)


def contact_length(delta: Array, radius: float, c_lt: Array) -> Array:
    """l_t = 2 sqrt(D_w δ - δ²) Σ_{i=0}^{2} c_lt,i δ^i (printed with d² under the root, see errata;
    :func:`_contact_length`)."""
    return _contact_length(_floats(delta), radius, _floats(c_lt))


@jit
def _contact_length(delta: Array, radius: float, c_lt: Array) -> Array:
    """l_t of :func:`contact_length`, compiled."""
    chord = 2.0 * np.sqrt(np.maximum(2.0 * radius * delta - delta**2, 0.0))
    return chord * horner(delta, c_lt)


def width(delta: Array, c_b: Array) -> Array:
    """Tyre (footprint) width b_ti = Σ_{i=0}^{2} c_b,i δ^i."""
    return polyval(delta, c_b)


@jit
def min_dimension(length: Array, tyre_width: Array) -> Array:
    """Contact patch minimum dimension b = min(l_t, b_ti) (Wong 2008)."""
    return np.minimum(length, tyre_width)


def half_angle(delta: Array, radius: float, c_thetac: Array) -> Array:
    """Compression half-angle θ_c = acos(1 - δ/R_w) Σ_{i=0}^{2} c_θc,i δ^i, rad (:func:`_half_angle`)."""
    return _half_angle(_floats(delta), radius, _floats(c_thetac))


@jit
def _half_angle(delta: Array, radius: float, c_thetac: Array) -> Array:
    """θ_c of :func:`half_angle`, compiled."""
    return np.arccos(np.minimum(np.maximum(1.0 - delta / radius, -1.0), 1.0)) * horner(delta, c_thetac)


@jit
def motion_resistance_parameter(delta: Array, section_height: float, k_e: float) -> Array:
    """ε = 1 - exp(-k_e δ / h), k_e = 7 radial, 15 bias ply (Wong 2008)."""
    return 1.0 - np.exp(-k_e * delta / section_height)


@jit
def footprint_area(delta: Array, c_a0: float, c_a1: float) -> Array:
    """A_fp = c_A0 δ^c_A1, m²."""
    return c_a0 * np.power(np.maximum(delta, 0.0), c_a1)


# ---------------------------------------------------------------------------- forces
@jit
def normal_force(d: Array, delta: Array, m_l: Array, k_n: float, gravity: float) -> Array:
    """F_N = m_L g + k_N (d - δ): the second term carries the load beyond δ_max (section 3.5)."""
    return m_l * gravity + k_n * (d - delta)


def normal_force_rate(d: Array, max_deflection: float, p_inf: float, c_ml: Array, k_n: float,
                      gravity: float, a: tuple[float, float, float] | None = None) -> Array:
    """dF_N/dd: g dm_L/dδ while d < δ_max, k_N beyond (the linearisation sent to the 6DOF side).

    ``a`` as in :func:`mass_load` (:func:`_normal_force_rate`).
    """
    a0, a1, a2 = mass_load_coefficients(p_inf, c_ml) if a is None else a
    return _normal_force_rate(_floats(d), max_deflection, a0, a1, a2, k_n, gravity)


@jit
def _normal_force_rate(d: Array, max_deflection: float, a0: float, a1: float, a2: float, k_n: float,
                       gravity: float) -> Array:
    """dF_N/dd of :func:`normal_force_rate` with the :func:`mass_load_coefficients` a_i."""
    return np.where(d < max_deflection, gravity * _mass_load_rate(deflection(d, max_deflection), a0, a1, a2), k_n)


@jit
def ground_pressure(f_n: Array, area: Array) -> Array:
    """p_g = F_N / A_fp (Wong 2008); 0 where there is no footprint."""
    return np.where(area > 0.0, f_n / np.where(area > 0.0, area, 1.0), 0.0)


@jit
def rolling_resistance(tyre_width: Array, radius: float, p_g: Array, eps: Array, theta_c: Array,
                       delta: Array) -> Array:
    """F_R = 3.581 b_ti D_w² p_g ε (0.0349 θ_c,deg - sin 2θ_c) / (2 θ_c,deg (R_w - δ)) (Wong 2008).

    Magnitude only (N, >= 0); 0 where θ_c = 0.
    """
    theta_deg = np.degrees(theta_c)
    num = 3.581 * tyre_width * (2.0 * radius) ** 2 * p_g * eps * (0.0349 * theta_deg - np.sin(2.0 * theta_c))
    den = 2.0 * theta_deg * (radius - delta)
    return np.where(theta_deg > 0.0, num / np.where(theta_deg > 0.0, den, 1.0), 0.0)


def slip(omega: Array, u: Array, radius: float, speed_floor: float) -> Array:
    """Signed longitudinal slip, i = (R_w ω - u) / max(|R_w ω|, |u|, v_0), clipped to [-1, 1].

    For driving (R_w ω >= |u| >= v_0) this is the paper's i = 1 - u / (R_w ω);
    for braking (|u| > |R_w ω|) it is minus Wong's skid 1 - R_w ω / u, so one
    traction curve serves both, odd in the slip. The floor v_0 keeps the slip
    finite at standstill (where the tyre force becomes a bounded damper).
    """
    u = np.asarray(u, dtype=float)
    return _slip_of(radius * np.asarray(omega, dtype=float), u, np.maximum(np.abs(u), speed_floor))


@jit
def _slip(peripheral: float, u: float, u_scale: float) -> float:
    """:func:`slip` from R_w ω, u and max(|u|, v_0) (the part of the scale that does not depend on ω), one
    wheel: compiled, as it is on the spin solver's inner loop (:func:`_wheel_traction`)."""
    return min(max((peripheral - u) / max(abs(peripheral), u_scale), -1.0), 1.0)


_slip_of = elementwise(_slip)


@jit
def target_peripheral_speed(u: Array, target_slip: float, speed_floor: float) -> Array:
    """R_w ω at which :func:`slip` equals ``target_slip`` (0 < target < 1) for hull speed u.

    R_w ω = u / (1 - i_tar) once u >= (1 - i_tar) v_0 (the paper's slip), else
    u + i_tar max(|u|, v_0) (the floored slip); continuous in u.
    """
    return np.where(u >= (1.0 - target_slip) * speed_floor, u / (1.0 - target_slip),
                    u + target_slip * np.maximum(np.abs(u), speed_floor))


@jit
def critical_slip(f_n: Array, length: Array, k_t: float, mu_p: float) -> Array:
    """i_c = μ_p F_N / (k_t l_t²) (Wong 2008; printed without μ_p, see errata); 1 without a patch.

    With μ_p the linear (adhesion) branch 0.5 k_t l_t² i meets the sliding branch
    at i = i_c, so F_T is continuous there.
    """
    l2 = length**2
    return np.where(l2 > 0.0, mu_p * f_n / np.where(l2 > 0.0, k_t * l2, 1.0), 1.0)


@dataclass(frozen=True)
class TractionCurve:
    """F_T(i) of section 3.5 for fixed normal loads and patches, its slip-independent factors computed once.

    With a = |i| and the critical slip i_c (at most 1)::

        F_T* = 0.5 k_t l_t² a                                              a <= i_c
        F_T* = F_N [μ_p (1 - μ_p F_N / (2 k_t l_t² a)) (1 - a) + μ_s (a - i_c)] / (1 - i_c)    a > i_c

    (the printed l_i is l_t), which tends to μ_s F_N as a -> 1, signed by i; F_T is F_T* limited in
    magnitude by the ceiling μ_L F_N. F_T* >= 0 for a >= 0 (the sliding branch has 1 - μ_p F_N /
    (2 k_t l_t² a) >= 1/2 there), so the ceiling applies to the magnitude.
    """

    half_kl2: Array
    """0.5 k_t l_t², N."""
    critical: Array
    """i_c, at most 1."""
    adhesion: Array
    """μ_p F_N / (1 - i_c), N."""
    adhesion_slip: Array
    """μ_p F_N / (2 k_t l_t²) (the slip below which the adhesion part would vanish)."""
    sliding: Array
    """μ_s F_N / (1 - i_c), N."""
    ceiling: Array
    """μ_L F_N, N."""

    @classmethod
    def of(cls, f_n: Array, length: Array, k_t: float, mu_p: float, mu_s: float, mu_l: float,
           i_c: Array | None = None) -> TractionCurve:
        """The curve for normal forces ``f_n`` and contact lengths ``length`` (arrays over wheels).

        Args:
            i_c: their :func:`critical_slip`, if computed beforehand.
        """
        f_n, length = _floats(f_n), _floats(length)
        return cls(*_curve(f_n, length, critical_slip(f_n, length, k_t, mu_p) if i_c is None else i_c,
                           k_t, mu_p, mu_s, mu_l))

    def unlimited(self, a: Array) -> Array:
        """F_T* at the slip magnitude ``a`` = |i| (>= 0)."""
        return _unlimited_of(a, self.half_kl2, self.critical, self.adhesion, self.adhesion_slip, self.sliding)

    def force(self, i: Array) -> Array:
        """F_T at the signed slip ``i``: F_T* signed by i, its magnitude limited at μ_L F_N."""
        return _force_of(i, self.half_kl2, self.critical, self.adhesion, self.adhesion_slip, self.sliding, self.ceiling)


@jit
def _curve(f_n: Array, length: Array, i_c: Array, k_t: float, mu_p: float, mu_s: float, mu_l: float
           ) -> tuple[Array, Array, Array, Array, Array, Array]:
    """The factors of :class:`TractionCurve` (its fields, in order) for normal forces, contact lengths and
    critical slips (limited here at 1)."""
    kl2 = k_t * length**2
    i_c = np.minimum(i_c, 1.0)
    one_m_ic = np.maximum(1.0 - i_c, 1e-12)
    return (0.5 * kl2, i_c, mu_p * f_n / one_m_ic, mu_p * f_n / (2.0 * np.where(kl2 > 0.0, kl2, 1.0)),
            mu_s * f_n / one_m_ic, mu_l * f_n)


@jit
def _unlimited(a: float, half_kl2: float, critical: float, adhesion: float, adhesion_slip: float,
               sliding: float) -> float:
    """F_T* of :class:`TractionCurve` at the slip magnitude ``a`` from the curve's factors, one wheel (compiled:
    the spin solver evaluates it a dozen times a step)."""
    if a <= critical:
        return half_kl2 * a
    return adhesion * (1.0 - adhesion_slip / max(a, critical)) * (1.0 - a) + sliding * (a - critical)


@jit
def _force(i: float, half_kl2: float, critical: float, adhesion: float, adhesion_slip: float, sliding: float,
           ceiling: float) -> float:
    """F_T of :class:`TractionCurve` at the signed slip ``i``, one wheel (compiled)."""
    magnitude = min(_unlimited(abs(i), half_kl2, critical, adhesion, adhesion_slip, sliding), ceiling)
    return magnitude if i > 0.0 else (-magnitude if i < 0.0 else 0.0 * magnitude)


_unlimited_of, _force_of = elementwise(_unlimited), elementwise(_force)


def tractive_force_unlimited(i: Array, f_n: Array, length: Array, k_t: float, mu_p: float, mu_s: float) -> Array:
    """F_T* of section 3.5 as a function of |i|, signed by i (:class:`TractionCurve`)."""
    curve = TractionCurve.of(f_n, length, k_t, mu_p, mu_s, 0.0)  # the ceiling plays no part here
    return np.sign(i) * curve.unlimited(np.abs(np.asarray(i, dtype=float)))


def tractive_force(i: Array, f_n: Array, length: Array, k_t: float, mu_p: float, mu_s: float,
                   mu_l: float) -> Array:
    """F_T = F_T* limited in magnitude by the ceiling μ_L F_N (section 3.5, :class:`TractionCurve`)."""
    return TractionCurve.of(f_n, length, k_t, mu_p, mu_s, mu_l).force(i)


def tractive_torque(f_t: Array, radius: float, delta: Array) -> Array:
    """T_T = (R_w - δ) F_T, with F_T already at the μ_L ceiling.

    The printed T_T applies the ceiling ratio μ_L F_N / F_T* to T_T* = (R_w - δ) F_T
    (naming μ_c once); applied once, as here, torque and force obey the same ceiling (see errata).
    """
    return (radius - np.asarray(delta, dtype=float)) * f_t


def equivalent_speed(omega: Array, radius: float, delta_eq: float) -> Array:
    """v_eq = ω (R_w - δ_eq) (section 3.5)."""
    return np.asarray(omega, dtype=float) * (radius - delta_eq)


# ---------------------------------------------------------------------------- wheel spin
def implicit_spin_one(omega0: float, dt: float, inertia: float, torque: float,
                      tractive_torque_of: Callable[[float], float], bound: float,
                      tol: float = 1e-12, max_iter: int = 100) -> float:
    """Backward-Euler step of one spin equation I dω/dt = T - T_T(ω).

    Solves I (ω - ω0)/dt + T_T(ω) - T = 0 by the Illinois (modified regula
    falsi) method on a bracket that |T_T| <= ``bound`` guarantees. Backward
    Euler is L-stable, so a stiff tread (large dT_T/dω) needs no small step, and
    as I/dt -> 0 the result tends to the quasi-static balance T_T(ω) = T: the
    tyre force does not depend on the step size. Scalar arithmetic: the
    equation is one number, and numpy's per-call cost would dominate.

    Args:
        omega0: spin rate at the start of the step, rad/s.
        dt: step, s.
        inertia: spin inertia of the equation, kg m².
        torque: driving torque T (powertrain plus flow), held over the step, N m.
        tractive_torque_of: T_T(ω), N m.
        bound: upper bound on |T_T|, N m.
    """
    c = inertia / dt

    def resid(w: float) -> float:
        return c * (w - omega0) + tractive_torque_of(w) - torque

    reach = (abs(torque) + bound) / c + 1e-9 * (1.0 + abs(omega0))
    lo, hi = omega0 - reach, omega0 + reach
    f_lo, f_hi = resid(lo), resid(hi)
    side = 0
    w = 0.5 * (lo + hi)
    for _ in range(max_iter):
        w = (lo * f_hi - hi * f_lo) / (f_hi - f_lo) if f_hi != f_lo else math.nan
        if not math.isfinite(w):
            w = 0.5 * (lo + hi)
        f = resid(w)
        if f > 0.0:
            hi, f_hi = w, f
            if side == 1:       # Illinois: halve the retained end
                f_lo *= 0.5
            side = 1
        else:
            lo, f_lo = w, f
            if side == -1:
                f_hi *= 0.5
            side = -1
        if hi - lo <= tol * (1.0 + abs(w)) or f == 0.0:
            break
    return w


def implicit_spin(omega0: Array, dt: float, inertia: Array, torque: Array,
                  tractive_torque_of: Callable[[Array], Array], bound: Array,
                  tol: float = 1e-12, max_iter: int = 100) -> Array:
    """Backward-Euler step of I dω/dt = T - T_T(ω) for independent spin equations (:func:`implicit_spin_one`).

    Args:
        omega0: spin rates at the start of the step, rad/s.
        dt: step, s.
        inertia: spin inertia of each equation, kg m².
        torque: driving torques T (powertrain plus flow), held over the step, N m.
        tractive_torque_of: T_T(ω) for the array of spin rates (same shape as ``omega0``); entry j
            depends on ω_j only.
        bound: upper bound on |T_T|, N m.
    """
    omega0 = np.asarray(omega0, dtype=float)
    inertia, torque, bound = (np.broadcast_to(np.asarray(x, dtype=float), omega0.shape)
                              for x in (inertia, torque, bound))
    omega = omega0.copy()
    for j in range(omega0.size):
        def entry(w: float, j: int = j) -> float:
            trial = omega.copy()
            trial[j] = w
            return float(tractive_torque_of(trial)[j])

        omega[j] = implicit_spin_one(float(omega0[j]), dt, float(inertia[j]), float(torque[j]), entry,
                                     float(bound[j]), tol, max_iter)
    return omega


@dataclass(frozen=True)
class TireState:
    """Every per-wheel quantity of section 3.5 at one step (arrays over wheels)."""

    deflection: Array
    mass_load: Array
    contact_length: Array
    width: Array
    min_dimension: Array
    half_angle: Array
    motion_resistance: Array
    footprint_area: Array
    normal_force: Array
    normal_rate: Array
    ground_pressure: Array
    rolling_resistance: Array
    critical_slip: Array
    traction: TractionCurve


@jit
def patch(d: Array, in_contact: Array, max_deflection: float, radius: float, a_ml: tuple[float, float, float],
          c_lt: Array, c_b: Array, c_thetac: Array, c_a0: float, c_a1: float, k_n: float, gravity: float,
          section_height: float, k_e: float, k_t: float, mu_p: float, mu_s: float, mu_l: float) -> tuple:
    """The fields of :class:`TireState` (in order, the traction curve as the tuple of :func:`_curve`) for
    overlaps ``d`` of the wheels ``in_contact``, by the formulas above in one compiled call (section 3.5;
    the parameters as in :class:`Tire`). Wheels without contact get zeros."""
    d = np.where(in_contact, d, 0.0)
    a0, a1, a2 = a_ml
    delta = deflection(d, max_deflection)
    m_l = _mass_load(delta, a0, a1, a2)
    length = _contact_length(delta, radius, c_lt)
    b_ti = horner(delta, c_b) * (delta > 0.0)     # width
    theta = _half_angle(delta, radius, c_thetac)
    area = footprint_area(delta, c_a0, c_a1)
    f_n = np.maximum(normal_force(d, delta, m_l, k_n, gravity), 0.0) * in_contact
    rate = _normal_force_rate(d, max_deflection, a0, a1, a2, k_n, gravity) * in_contact
    p_g = ground_pressure(f_n, area)
    eps = motion_resistance_parameter(delta, section_height, k_e)
    i_c = critical_slip(f_n, length, k_t, mu_p)
    return (delta, m_l, length, b_ti, min_dimension(length, b_ti), theta, eps, area, f_n, rate, p_g,
            rolling_resistance(b_ti, radius, p_g, eps, theta, delta), i_c,
            _curve(f_n, length, i_c, k_t, mu_p, mu_s, mu_l))


@dataclass(frozen=True)
class TireConfig:
    """The section-3.5 tyre's parameters (``tire.*``, ``substrate.mu_*``, ``vehicle.wheel_radius_m``,
    ``sim.gravity_mps2``), SI. The fits' coefficients are c_0 first, for δ in m and p_inf in Pa."""

    radius_m: float
    """Undeflected radius R_w."""
    gravity_mps2: float
    """g."""
    section_height_m: float
    """Section height h."""
    k_t: float
    """Tread longitudinal stiffness k_t, N/m²."""
    k_e: float
    """Motion-resistance exponent k_e (7 radial, 15 bias ply)."""
    max_deflection_m: float
    """δ_max."""
    c_pi: tuple[float, ...]
    """p_inf(m/8), Pa/kg^i."""
    c_kn: tuple[float, ...]
    """k_N(p_inf), N/(m Pa^i)."""
    c_ml: tuple[float, ...]
    """m_L(δ, p_inf), 12 coefficients row-major (δ^1..3, p^0..3)."""
    c_lt: tuple[float, ...]
    """Contact-length factor, 1/m^i."""
    c_b: tuple[float, ...]
    """Width b_ti(δ), m/m^i."""
    c_thetac: tuple[float, ...]
    """Half-angle factor, 1/m^i."""
    c_a0: float
    """Footprint area A_fp = c_A0 δ^c_A1, m^(2 - c_A1)."""
    c_a1: float
    """Footprint area exponent."""
    mu_p: float
    """Peak coefficient of adhesion."""
    mu_s: float
    """Sliding coefficient of adhesion."""
    mu_l: float
    """Limiting (ceiling) coefficient of adhesion."""
    slip_speed_floor_mps: float
    """v_0 of :func:`slip`."""

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> TireConfig:
        """The tyre of a validated parameter dict."""
        return cls(
            radius_m=p["vehicle.wheel_radius_m"], gravity_mps2=p["sim.gravity_mps2"],
            section_height_m=p["tire.section_height_m"], k_t=p["tire.k_t"], k_e=p["tire.k_e"],
            max_deflection_m=p["tire.max_deflection_m"], c_pi=tuple(p["tire.c_pi"]), c_kn=tuple(p["tire.c_kn"]),
            c_ml=tuple(p["tire.c_ml"]), c_lt=tuple(p["tire.c_lt"]), c_b=tuple(p["tire.c_b"]),
            c_thetac=tuple(p["tire.c_thetac"]), c_a0=p["tire.c_a0"], c_a1=p["tire.c_a1"],
            mu_p=p["substrate.mu_p"], mu_s=p["substrate.mu_s"], mu_l=p["substrate.mu_l"],
            slip_speed_floor_mps=p["tire.slip_speed_floor_mps"])


class Tire:
    """The section-3.5 tyre of one vehicle, its run constants set up as section 4.4 items 1-3 say.

    Args:
        config: the tyre's parameters.
        vehicle_mass: total vehicle mass m, kg.
        n_wheels: number of wheels sharing it at rest (8 in the paper).

    Raises:
        ConfigError: p_inf or k_N is not positive for this load.
    """

    def __init__(self, config: TireConfig, vehicle_mass: float, n_wheels: int):
        c = config
        self.radius = c.radius_m
        self.gravity = c.gravity_mps2
        self.h = c.section_height_m
        self.k_t = c.k_t
        self.k_e = c.k_e
        self.max_deflection = c.max_deflection_m
        self.c_ml = np.asarray(c.c_ml, dtype=float)
        self.c_lt = np.asarray(c.c_lt, dtype=float)
        self.c_b = np.asarray(c.c_b, dtype=float)
        self.c_thetac = np.asarray(c.c_thetac, dtype=float)
        self.c_a0, self.c_a1 = c.c_a0, c.c_a1
        self.mu_p, self.mu_s, self.mu_l = c.mu_p, c.mu_s, c.mu_l
        self.speed_floor = c.slip_speed_floor_mps
        self.p_inf = inflation_pressure(vehicle_mass / n_wheels, c.c_pi)
        self.k_n = normal_rate(self.p_inf, c.c_kn)
        self.delta_eq = equilibrium_deflection(vehicle_mass, n_wheels, self.gravity, self.k_n)
        self.a_ml = mass_load_coefficients(self.p_inf, self.c_ml)

    def state(self, d: Array, in_contact: Array) -> TireState:
        """Patch geometry and normal load for overlaps ``d`` (the middle section's first two steps, 4.5):
        :func:`patch`.

        Wheels without contact get zeros throughout.
        """
        *fields, curve = patch(_floats(d), np.asarray(in_contact, dtype=bool), self.max_deflection, self.radius,
                               self.a_ml, self.c_lt, self.c_b, self.c_thetac, self.c_a0, self.c_a1, self.k_n,
                               self.gravity, self.h, self.k_e, self.k_t, self.mu_p, self.mu_s, self.mu_l)
        return TireState(*fields, traction=TractionCurve(*curve))

    def slip(self, omega: Array, u: Array) -> Array:
        """Signed slip of :func:`slip` with this tyre's radius and speed floor."""
        return slip(omega, u, self.radius, self.speed_floor)

    def tractive_force(self, i: Array, st: TireState) -> Array:
        """F_T at slip ``i`` under the normal loads of ``st``."""
        return st.traction.force(i)

    def traction(self, u: Array, st: TireState) -> WheelTraction:
        """T_T(ω) of the wheels at slip speeds ``u`` under the loads of ``st``."""
        u = np.asarray(u, dtype=float)
        return WheelTraction(st.traction, u, np.maximum(np.abs(u), self.speed_floor), self.radius,
                             self.radius - st.deflection)

    def tractive_torque(self, omega: Array, u: Array, st: TireState) -> Array:
        """T_T(ω) = (R_w - δ) F_T(i(ω, u))."""
        return self.traction(u, st).torque(omega)

    def max_slip_damping(self) -> float:
        """The largest dF_T/du of one tyre, k_t l_t(δ_max)² / (2 v_0), N s/m.

        The traction curve is steepest on its linear branch, dF_T/di = 0.5 k_t l_t², the slip changes by
        at most 1/v_0 per unit of u, and l_t is longest at δ_max.
        """
        length = float(contact_length(self.max_deflection, self.radius, self.c_lt))
        return self.k_t * length**2 / (2.0 * self.speed_floor)

    def torque_bound(self, st: TireState) -> Array:
        """An upper bound on |T_T| (brackets the implicit spin solve)."""
        return self.radius * max(self.mu_p, self.mu_s, self.mu_l) * st.normal_force


@dataclass(frozen=True)
class WheelTraction:
    """Slip, F_T and T_T of every wheel as functions of the spin rates, over one step (tyre loads and u held).

    Attributes:
        curve: the traction curve of the step's normal loads.
        u: slip speed of each wheel, m/s.
        u_scale: max(|u|, v_0), with the speed floor v_0 of :func:`slip`, m/s.
        radius: R_w, m.
        lever: R_w - δ of each wheel, m.
    """

    curve: TractionCurve
    u: Array
    u_scale: Array
    radius: float
    lever: Array

    def at(self, omega: Array | float) -> Array:
        """Rows: signed slip (:func:`slip`), F_T (N) and T_T = (R_w - δ) F_T (:func:`tractive_torque`, N m) at
        spin rates ``omega`` (one rate for all wheels, or one each), (3, n): :func:`_wheel_traction`, one
        compiled call."""
        return _wheel_traction(np.asarray(omega, dtype=float).ravel(), self.radius, self._table)

    @cached_property
    def _table(self) -> Array:
        """The rows of :func:`_wheel_traction`: u, max(|u|, v_0), R_w - δ and the curve's factors, (9, n)."""
        c = self.curve
        return np.array([self.u, self.u_scale, self.lever, c.half_kl2, c.critical, c.adhesion, c.adhesion_slip,
                         c.sliding, c.ceiling], dtype=float)

    def slip(self, omega: Array | float) -> Array:
        """Signed slip (:func:`slip`) at spin rates ``omega``."""
        return self.at(omega)[0]

    def force(self, omega: Array | float) -> Array:
        """F_T at spin rates ``omega``, N."""
        return self.at(omega)[1]

    def torque(self, omega: Array | float) -> Array:
        """T_T at spin rates ``omega``, N m (the spin solver evaluates it a dozen times a step)."""
        return self.at(omega)[2]


@jit
def _wheel_traction(omega: Array, radius: float, table: Array) -> Array:
    """:meth:`WheelTraction.at` in one loop over the wheels: the slip :func:`_slip` of R_w ω, F_T by
    :func:`_force` at that slip and the lever R_w - δ times F_T (``omega`` holds one rate for all wheels or
    one each; ``table`` the rows u, max(|u|, v_0), R_w - δ, then the fields of :class:`TractionCurve` in
    order, one column a wheel). The same kernels and operations as over arrays, without numpy's per-call cost
    on a few wheels. Returns the rows slip, F_T, T_T, (3, n) (one array, not three: each array returned to
    Python is boxed on its own)."""
    n = table.shape[1]
    out = np.empty((3, n))
    for j in range(n):
        w = omega[0] if omega.size == 1 else omega[j]
        out[0, j] = _slip(radius * w, table[0, j], table[1, j])
        out[1, j] = _force(out[0, j], table[3, j], table[4, j], table[5, j], table[6, j], table[7, j], table[8, j])
        out[2, j] = table[2, j] * out[1, j]
    return out
