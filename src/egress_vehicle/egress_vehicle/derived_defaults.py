"""Derivation of the coefficient matrices the egress paper does not give.

The egress paper (sections 3.4-3.6) gives the forms of the tyre, suspension and
powertrain relations but not their coefficient matrices. This module derives
them for the Table 1 vehicle from a small set of stated engineering
assumptions (the ``ASSUMED`` constants below) and textbook relations, so the
defaults in ``egress_msgs_py.params.wong`` can be reproduced::

    python -m egress_vehicle.derived_defaults

prints every derived parameter; ``tests/unit/vehicle/test_derived_defaults.py``
checks that the schema defaults equal what :func:`derive` returns.

Reference tyre ("tyre of record"), after Wong, *Theory of Ground Vehicles*,
4th ed. 2008, ch. 1-2:

* on a hard surface the footprint is bounded by the chord of the undeflected
  tread circle, length ``l0 = 2 sqrt(D δ - δ²)`` (the paper's l_t with
  c_lt = [1, 0, 0]), and, across the crown, by the chord of a crown of
  transverse diameter B (the section width), ``w = 2 sqrt(B δ - δ²)``;
  the footprint is the ellipse with these axes, ``A_e = π/4 l0 w``
  (crossed cylinders: A_e ≈ π sqrt(D B) δ, so the load is nearly linear
  in δ, as measured load-deflection curves of tyres are);
* the mean ground pressure is the inflation pressure plus the carcass
  stiffness pressure, ``p_g = p_inf + p_c`` (Wong's off-road tyre model),
  so the load is ``W(δ, p) = (p + p_c) A_e(δ)``;
* the inflation pressure is chosen (central tyre inflation) so that the
  equilibrium wheel load deflects the tyre by a design fraction of its
  section height.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

ASSUMED: dict[str, float] = {
    # tyre
    "tire_section_width_m": 0.43,
    "tire_carcass_pressure_pa": 40e3,
    "tire_design_deflection_ratio": 0.20,
    # suspension
    "ride_frequency_hz": 1.2,
    "ride_damping_ratio": 0.3,
    "gas_polytropic_exponent": 1.4,
    "horizontal_frequency_hz": 10.0,
    # powertrain
    "engine_power_w": 450e3,
    "driveline_efficiency": 0.85,
    "low_speed_tractive_ratio": 0.6,
    "tractive_fit_max_speed_mps": 6.0,
}
"""Engineering assumptions behind the derived defaults (see docs/vehicle.md for the reasoning)."""


def _constrained_lstsq(A: np.ndarray, b: np.ndarray, C: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Least squares min |A x - b| subject to C x = d, by the null-space method (Golub & Van Loan, *Matrix
    Computations*, 4th ed. 2013, sec. 6.2).

    The columns of A are scaled to unit norm first (a monomial Vandermonde's columns differ by orders of
    magnitude); a QR factorisation of C^T splits x into the part the constraints fix and the part in their
    null space, over which an SVD least squares minimises the residual. The condition number that enters is
    that of the scaled, reduced A (4.7e3 for the cylinder-force fit), not the square of the unscaled one
    that a normal-equations system would carry (3.9e13 there).
    """
    scale = np.linalg.norm(A, axis=0)
    a_s, c_s = A / scale, C / scale
    m = C.shape[0]
    q, r = np.linalg.qr(c_s.T, mode="complete")
    fixed = q[:, :m] @ np.linalg.solve(r[:m].T, d)
    null = q[:, m:]
    free = np.linalg.lstsq(a_s @ null, b - a_s @ fixed, rcond=None)[0]
    return (fixed + null @ free) / scale


# ---------------------------------------------------------------------------- tyre
def footprint_length(delta: np.ndarray, diameter: float) -> np.ndarray:
    """Chord of the undeflected tread circle at deflection δ, 2 sqrt(D δ - δ²) (Wong 2008, hard surface)."""
    delta = np.asarray(delta, dtype=float)
    return 2.0 * np.sqrt(np.maximum(diameter * delta - delta**2, 0.0))


def footprint_area(delta: np.ndarray, diameter: float, width: float) -> np.ndarray:
    """Elliptical footprint of the reference tyre, A_e = π/4 l0(δ) w(δ), m²."""
    return 0.25 * np.pi * footprint_length(delta, diameter) * footprint_length(delta, width)


def derive_tire(radius: float, section_height: float, max_deflection: float, wheel_load_kg: float,
                gravity: float) -> dict[str, Any]:
    """Tyre coefficient matrices of section 3.5 for the reference tyre.

    Args:
        radius: R_w, m.
        section_height: h, m.
        max_deflection: δ_max, m (upper end of the fit ranges).
        wheel_load_kg: equilibrium wheel load m/n, kg.
        gravity: g, m/s².

    Returns:
        Parameter name -> value for the ``tire.*`` coefficient rows.
    """
    D = 2.0 * radius
    B = ASSUMED["tire_section_width_m"]
    p_c = ASSUMED["tire_carcass_pressure_pa"]
    d_eq = ASSUMED["tire_design_deflection_ratio"] * section_height
    A_eq = float(footprint_area(d_eq, D, B))
    # p_inf(W) = W g / A_e(δ_eq) - p_c: linear in the wheel load (kg).
    c_pi = [-p_c, gravity / A_eq, 0.0, 0.0]
    # k_N(p) = secant rate at the design deflection, (p + p_c) A_e(δ_eq) / δ_eq.
    c_kn = [p_c * A_eq / d_eq, A_eq / d_eq, 0.0]
    # A_e(δ) as a cubic without constant term, exact at δ_eq, fitted over (0, δ_max].
    dd = np.linspace(max_deflection / 200.0, max_deflection, 200)
    V = np.stack([dd, dd**2, dd**3], axis=1)
    alpha = _constrained_lstsq(V, footprint_area(dd, D, B), np.array([[d_eq, d_eq**2, d_eq**3]]), np.array([A_eq]))
    # m_L(δ, p) = (p + p_c) A_e(δ) / g  ->  row i (δ^i), columns j = 0..3 (p^j).
    c_ml = []
    for a in alpha:
        c_ml += [p_c * a / gravity, a / gravity, 0.0, 0.0]
    # Equivalent rectangular width b_ti = π/4 w(δ) (so l_t b_ti = A_e) as a quadratic in δ.
    df = np.linspace(max_deflection / 10.0, max_deflection, 100)
    c_b = np.polynomial.polynomial.polyfit(df, 0.25 * np.pi * footprint_length(df, B), 2)
    # A_fp = c_A0 δ^c_A1: power law fitted to A_e in log-log.
    c_a1, log_c_a0 = np.polyfit(np.log(df), np.log(footprint_area(df, D, B)), 1)
    return {
        "tire.c_pi": [float(c) for c in c_pi],
        "tire.c_kn": [float(c) for c in c_kn],
        "tire.c_ml": [float(c) for c in c_ml],
        "tire.c_b": [float(c) for c in c_b],
        "tire.c_a0": float(math.exp(log_c_a0)),
        "tire.c_a1": float(c_a1),
    }


# ---------------------------------------------------------------------------- suspension
def gas_spring_force(dz: np.ndarray, sprung_weight: float, stiffness: float, rebound_stroke: float) -> np.ndarray:
    """Reference hydropneumatic cylinder: F = W (L / (L - (Δz - Δz_r)))^n with L = n W / k.

    A polytropic gas column of length L carries the sprung weight W at Δz = Δz_r
    with rate k there (a gas spring's rate is n W / L).
    """
    n = ASSUMED["gas_polytropic_exponent"]
    L = n * sprung_weight / stiffness
    return sprung_weight * (L / (L - (np.asarray(dz, dtype=float) - rebound_stroke))) ** n


def derive_suspension(sprung_mass: float, wheel_mass: float, rebound_stroke: float, jounce_stroke: float,
                      gravity: float) -> dict[str, Any]:
    """Suspension coefficients of section 3.4.

    Args:
        sprung_mass: hull mass per wheel, kg.
        wheel_mass: m_w, kg.
        rebound_stroke: Δz_r, m (equilibrium travel).
        jounce_stroke: Δz_j, m.
        gravity: g, m/s².
    """
    W = sprung_mass * gravity
    k = (2.0 * np.pi * ASSUMED["ride_frequency_hz"]) ** 2 * sprung_mass
    column = ASSUMED["gas_polytropic_exponent"] * W / k
    if column <= jounce_stroke:
        raise ValueError(f"ride frequency {ASSUMED['ride_frequency_hz']:g} Hz is not allowed: its gas column "
                         f"{column:.3f} m must exceed the jounce stroke {jounce_stroke:g} m")
    z = np.linspace(0.0, rebound_stroke + jounce_stroke, 301)
    V = np.vander(z, 7, increasing=True)
    zr = rebound_stroke
    C = np.array([[zr**i for i in range(7)], [i * zr ** (i - 1) if i else 0.0 for i in range(7)]])
    c_f = _constrained_lstsq(V, gas_spring_force(z, W, k, zr), C, np.array([W, k]))
    beta = 2.0 * ASSUMED["ride_damping_ratio"] * math.sqrt(k * sprung_mass)
    k_hor = (2.0 * np.pi * ASSUMED["horizontal_frequency_hz"]) ** 2 * wheel_mass
    return {
        "suspension.c_fcyl": [float(c) for c in c_f],
        "suspension.c_betacyl": [float(beta), 0.0, 0.0, 0.0],
        "suspension.k_hor": float(k_hor),
    }


# ---------------------------------------------------------------------------- powertrain
def tractive_effort(v: np.ndarray, vehicle_mass: float, gravity: float) -> np.ndarray:
    """Reference tractive-effort curve: min(F_max, η P / v) (Wong 2008, ch. 3: ideal traction hyperbola)."""
    v = np.asarray(v, dtype=float)
    f_max = ASSUMED["low_speed_tractive_ratio"] * vehicle_mass * gravity
    power = ASSUMED["driveline_efficiency"] * ASSUMED["engine_power_w"]
    return np.minimum(f_max, power / np.maximum(v, 1e-12))


def derive_powertrain(vehicle_mass: float, gravity: float) -> dict[str, Any]:
    """C_APF of section 3.6: cubic in v_eq fitted to :func:`tractive_effort`, exact at v = 0."""
    v_max = ASSUMED["tractive_fit_max_speed_mps"]
    v = np.linspace(0.0, v_max, 241)
    f0 = float(tractive_effort(0.0, vehicle_mass, gravity))
    c = _constrained_lstsq(np.vander(v, 4, increasing=True), tractive_effort(v, vehicle_mass, gravity),
                           np.array([[1.0, 0.0, 0.0, 0.0]]), np.array([f0]))
    return {"powertrain.c_apf": [float(x) for x in c], "powertrain.apf_max_speed_mps": v_max}


@dataclass(frozen=True)
class VehicleData:
    """The Table 1 and core values the derivations start from, SI."""

    n_wheels: int
    """Number of wheels (the length of ``vehicle.wheel_x_m``)."""
    hull_mass_kg: float
    """Hull mass without the wheels."""
    wheel_mass_kg: float
    """Mass of one wheel assembly."""
    wheel_radius_m: float
    """Undeflected tyre radius R_w."""
    section_height_m: float
    """Tyre section height h."""
    max_deflection_m: float
    """δ_max."""
    rebound_stroke_m: float
    """Δz_r."""
    jounce_stroke_m: float
    """Δz_j."""
    gravity_mps2: float
    """g."""

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> VehicleData:
        """The values of a validated parameter dict."""
        return cls(n_wheels=len(p["vehicle.wheel_x_m"]), hull_mass_kg=p["vehicle.hull_mass_kg"],
                   wheel_mass_kg=p["vehicle.wheel_mass_kg"], wheel_radius_m=p["vehicle.wheel_radius_m"],
                   section_height_m=p["tire.section_height_m"], max_deflection_m=p["tire.max_deflection_m"],
                   rebound_stroke_m=p["suspension.rebound_stroke_m"], jounce_stroke_m=p["suspension.jounce_stroke_m"],
                   gravity_mps2=p["sim.gravity_mps2"])


def derive(vehicle: VehicleData | None = None) -> dict[str, Any]:
    """Every derived default, from the Table 1 and core values of ``vehicle`` (the schema defaults' if None)."""
    if vehicle is None:
        from egress_msgs_py.params import SCHEMA

        vehicle = VehicleData.from_params(SCHEMA.defaults())
    v = vehicle
    n, g, m_w = v.n_wheels, v.gravity_mps2, v.wheel_mass_kg
    m = v.hull_mass_kg + n * m_w
    out = derive_tire(v.wheel_radius_m, v.section_height_m, v.max_deflection_m, m / n, g)
    out.update(derive_suspension(v.hull_mass_kg / n, m_w, v.rebound_stroke_m, v.jounce_stroke_m, g))
    out.update(derive_powertrain(m, g))
    return out


if __name__ == "__main__":
    for name, value in derive().items():
        print(f"{name} = {value!r}")
