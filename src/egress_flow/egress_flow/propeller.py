"""Propellers as actuator discs: Wageningen B-series open water, Goldstein radial loading, 2-D reduction.

Egress paper section 3.2: unducted Wageningen B-series propellers modelled as actuator
(virtual) discs whose thrust and torque come from open-water K_T(J), K_Q(J) at the advance
speed, distributed over the radius after Goldstein's optimum.

Open water (Oosterveld & van Oossanen 1975, "Further Computer-Analyzed Data of the
Wageningen B-Screw Series", Int. Shipbuilding Progress 22(251); tables reprinted by
Bernitsas, Ray & Kinley 1981, Univ. Michigan NAME report 237)::

    K_T = sum C (J)^s (P/D)^t (AE/A0)^u Z^v,   K_Q alike,  at Rn = 2e6,
    K_T(Rn) = K_T + dK_T(J, P/D, AE/A0, Z, log10 Rn - 0.301),  K_Q alike,
    eta_0 = J K_T / (2 pi K_Q),   J = V_A / (n D),
    T = K_T rho n^2 D^4,   Q = K_Q rho n^2 D^5   (n in rev/s).

Operating rules of :func:`disc_loads` (the polynomials are fitted for 0 <= J <= J(K_T = 0)):

- n = 0 gives T = Q = 0 (a stopped disc; its drag belongs to the body, not the disc);
  n < 0 (astern rotation) is refused.
- V_A < 0 (flow from astern) is evaluated at J = 0, the bollard point.
- J beyond zero thrust is held at J_0 = J(K_T = 0): no thrust (never negative) and the
  torque K_Q(J_0) rho n^2 D^5, continuous at J_0 and vanishing as n -> 0.
- Wetting: the caller passes the water fraction seen by the disc, phi in [0, 1], the
  Goldstein-weighted mean of the VOF fraction over the disc (:func:`wetted_fraction`);
  thrust and torque scale with phi, so a disc out of the water gives nothing. Air, 1/845
  as dense, contributes nothing: the polynomials describe a fully wetted propeller.

Radial loading: the Goldstein-optimum actuator-disc distribution of Hough & Ordway (1965,
"The generalized actuator disk", Developments in Theoretical and Applied Mechanics 2), as
used by CFD virtual-disc models (STAR-CCM+'s "Goldstein optimum"), with r' = r / R,
r'_h = r_hub / R and r* = (r' - r'_h) / (1 - r'_h)::

    thrust per unit disc area      f_T(r) = A_T r* sqrt(1 - r*)
    tangential force per unit area f_Q(r) = A_Q r* sqrt(1 - r*) / r'

The constants follow from int f_T dA = T and int f_Q r dA = Q over the annulus,
dA = 2 pi r dr, with int_0^1 r* sqrt(1 - r*) dr* = 4/15 and int_0^1 r*^2 sqrt(1 - r*) dr* =
16/105: A_T = 105 T / (8 pi R^2 (1 - r'_h)(3 r'_h + 4)), A_Q = 105 Q / (8 pi R^3 (1 - r'_h)
(3 r'_h + 4)). The distribution does not depend on the blade count (light-loading limit).

2-D reduction (vertical x-z plane, forces per unit span): each 2-D height z stands for
everything at that height across the span, so a disc is the segment |z - z_axis| <= R
through its shaft axis carrying the disc's load integrated across y, the Abel projection
lambda(z) = int f_T(sqrt(z^2 + y^2)) dy / T, which integrates to 1 over the segment
(:func:`projected_weight`, :func:`segment_fractions`). The solver's span is the hull beam B
(the 2-D hull is the 3-D hull per unit beam), so the two propellers, which share x and z,
add to one segment with force per unit span F' = (T_port + T_starboard) / B
(:func:`span_reduction`). The tangential (swirl) force integrates to zero across y on
every height (its z-component is odd in y), so it has no 2-D counterpart; the two discs'
torques load the shafts (reported to the vehicle node) and, turning in opposite senses,
give no net roll moment.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping
from importlib import resources
from typing import Any

import numpy as np

from egress_msgs_py.errors import StepInputError

#: Reynolds number of the base polynomials (Oosterveld & van Oossanen 1975).
RN_REFERENCE = 2.0e6
#: Chord at 0.75 R of a B-series blade: c = 2.073 (AE/A0) D / Z (Bernitsas et al. 1981).
CHORD_075_FACTOR = 2.073

_RANGES = {"z": (2, 7), "ae_a0": (0.30, 1.05), "p_d": (0.5, 1.4)}


def _load(name: str) -> dict[str, np.ndarray]:
    """Read a coefficient table of the package data: quantity -> (terms, 6) [C, s, t, u, v, w]."""
    text = resources.files("egress_flow").joinpath("data", name).read_text()
    table: dict[str, list[list[float]]] = {}
    for row in csv.DictReader(text.splitlines()):
        w = float(row.get("w_L_log10Rn_minus_0.301", 0.0))
        table.setdefault(row["quantity"], []).append(
            [float(row["coefficient"]), float(row["s_J"]), float(row["t_PD"]), float(row["u_AEA0"]), float(row["v_Z"]), w]
        )
    return {k: np.array(v) for k, v in table.items()}


_BASE = _load("wageningen_b_series.csv")
_RN = _load("wageningen_b_series_rn_correction.csv")


class OpenWater:
    """Open-water K_T(J), K_Q(J) of one Wageningen B-series propeller (Oosterveld & van Oossanen 1975).

    Args:
        p_d: pitch-diameter ratio P/D, 0.5..1.4.
        ae_a0: expanded blade-area ratio AE/A0, 0.30..1.05.
        z: number of blades, 2..7.
        rn: blade-section Reynolds number at 0.75 R (:func:`reynolds_075`); above 2e6 the
            Reynolds-number correction is added, at 2e6 the base polynomials hold.

    Raises:
        ValueError: a value outside the series' validity range.
    """

    def __init__(self, p_d: float, ae_a0: float, z: int, rn: float = RN_REFERENCE):
        if isinstance(z, bool) or not isinstance(z, (int, np.integer)) or not _RANGES["z"][0] <= z <= _RANGES["z"][1]:
            raise ValueError(f"blade count Z = {z!r} is not allowed: expected an integer in [2, 7] (B-series range)")
        for name, value in (("p_d", p_d), ("ae_a0", ae_a0)):
            lo, hi = _RANGES[name]
            if not (np.isfinite(value) and lo <= value <= hi):
                label = {"p_d": "pitch ratio P/D", "ae_a0": "blade-area ratio AE/A0"}[name]
                raise ValueError(f"{label} = {value!r} is not allowed: expected in [{lo:g}, {hi:g}] (B-series range)")
        if not (np.isfinite(rn) and rn >= RN_REFERENCE):
            raise ValueError(f"Reynolds number Rn = {rn!r} is not allowed: expected >= 2e6 (the correction covers Rn above 2e6)")
        self.p_d, self.ae_a0, self.z, self.rn = float(p_d), float(ae_a0), int(z), float(rn)
        self._kt = self._collapse(_BASE["KT"], _RN["dKT"])
        self._kq = self._collapse(_BASE["KQ"], _RN["dKQ"])
        self._j0 = self._find_j0()

    @classmethod
    def from_params(cls, values: Mapping[str, Any], nu: float) -> OpenWater:
        """The vehicle's propeller from the ``propeller.*`` parameters; ``nu`` is the water's kinematic viscosity.

        With ``propeller.reynolds_correction`` the correction is taken at the rated speed and
        V_A = 0 (V_A of a few m/s against 0.75 pi n D = 35 m/s changes Rn by < 0.5 %).
        """
        p_d, ae_a0, z = values["propeller.pitch_ratio"], values["propeller.blade_area_ratio"], values["propeller.blade_count"]
        rn = RN_REFERENCE
        if values["propeller.reynolds_correction"]:
            n = values["propeller.speed_rpm"] / 60.0
            rn = max(RN_REFERENCE, reynolds_075(2.0 * values["propeller.tip_radius_m"], ae_a0, z, n, 0.0, nu))
        return cls(p_d, ae_a0, z, rn=rn)

    def _collapse(self, base: np.ndarray, corr: np.ndarray) -> np.ndarray:
        """Sum the terms for this propeller into polynomial coefficients in J (index = power)."""
        def fold(tab: np.ndarray, log_rn: float) -> np.ndarray:
            c, s, t, u, v, w = tab.T
            factor = c * self.p_d**t * self.ae_a0**u * float(self.z) ** v * log_rn**w
            out = np.zeros(int(s.max()) + 1)
            np.add.at(out, s.astype(int), factor)
            return out

        poly = fold(base, 1.0)
        if self.rn > RN_REFERENCE:
            dp = fold(corr, np.log10(self.rn) - 0.301)
            poly = np.pad(poly, (0, max(0, len(dp) - len(poly)))) + np.pad(dp, (0, max(0, len(poly) - len(dp))))
        return poly

    def _find_j0(self) -> float:
        roots = np.roots(self._kt[::-1])
        real = np.sort(roots[(np.abs(roots.imag) < 1e-10) & (roots.real > 0.0)].real)
        if not len(real) or np.polyval(self._kt[::-1], 0.0) <= 0.0:
            raise ValueError(f"B{self.z}-{self.ae_a0:g} at P/D {self.p_d:g} has no positive zero-thrust advance ratio")
        return float(real[0])

    def kt(self, j: np.ndarray) -> np.ndarray:
        """Thrust coefficient K_T at advance ratio J (vectorised)."""
        return np.polyval(self._kt[::-1], np.asarray(j, dtype=float))

    def kq(self, j: np.ndarray) -> np.ndarray:
        """Torque coefficient K_Q at advance ratio J (vectorised)."""
        return np.polyval(self._kq[::-1], np.asarray(j, dtype=float))

    def eta0(self, j: np.ndarray) -> np.ndarray:
        """Open-water efficiency eta_0 = J K_T / (2 pi K_Q)."""
        j = np.asarray(j, dtype=float)
        return j * self.kt(j) / (2.0 * np.pi * self.kq(j))

    def j_zero_thrust(self) -> float:
        """Advance ratio J_0 > 0 where K_T first reaches zero: the end of the validity range."""
        return self._j0


def chord_075(diameter: float, ae_a0: float, z: int) -> float:
    """Blade chord at 0.75 R of a B-series propeller, c = 2.073 (AE/A0) D / Z (m)."""
    return CHORD_075_FACTOR * ae_a0 * diameter / z


def reynolds_075(diameter: float, ae_a0: float, z: int, n: float, v_a: float, nu: float) -> float:
    """Blade-section Reynolds number at 0.75 R: c sqrt(V_A^2 + (0.75 pi n D)^2) / nu."""
    if not nu > 0.0:
        raise ValueError(f"kinematic viscosity nu = {nu!r} m^2/s is not allowed: expected a positive number")
    return chord_075(diameter, ae_a0, z) * float(np.hypot(v_a, 0.75 * np.pi * n * diameter)) / nu


def disc_loads(
    open_water: OpenWater, n: np.ndarray, v_a: np.ndarray, diameter: float, rho: float, wetted: np.ndarray = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Thrust T and shaft torque Q of actuator discs (rules in the module docstring).

    Args:
        open_water: the propeller's open-water curves.
        n: rotational speed (rev/s), >= 0.
        v_a: advance speed (m/s): the disc's speed into the undisturbed water along its axis.
        diameter: propeller diameter D (m).
        rho: water density (kg/m^3).
        wetted: water fraction phi seen by the disc, in [0, 1].

    Returns:
        (T, Q) in N and N m, broadcast over the inputs.

    Raises:
        StepInputError: a speed, advance speed or wetted fraction outside what is allowed.
        ValueError: a diameter or density that is not positive.
    """
    n, v_a, phi = (np.asarray(a, dtype=float) for a in (n, v_a, wetted))
    bad_n = n[~(np.isfinite(n) & (n >= 0.0))]
    if bad_n.size:
        raise StepInputError(f"propeller speed n = {float(bad_n.flat[0]):g} rev/s is not allowed: "
                             "expected finite and >= 0 (astern not modelled)")
    bad_v = v_a[~np.isfinite(v_a)]
    if bad_v.size:
        raise StepInputError(f"advance speed V_A = {float(bad_v.flat[0]):g} m/s is not allowed: expected a finite number")
    bad_phi = phi[~((phi >= 0.0) & (phi <= 1.0))]
    if bad_phi.size:
        raise StepInputError(f"wetted fraction {float(bad_phi.flat[0]):g} is not allowed: expected in [0, 1]")
    if not (diameter > 0.0 and rho > 0.0):
        raise ValueError(f"diameter {diameter!r} m and rho {rho!r} kg/m^3 must be positive")
    j0 = open_water.j_zero_thrust()
    spinning = n > 0.0
    j = np.where(spinning, np.clip(v_a / (np.where(spinning, n, 1.0) * diameter), 0.0, j0), j0)
    scale = phi * rho * n**2
    thrust = np.maximum(open_water.kt(j), 0.0) * scale * diameter**4
    torque = open_water.kq(j) * scale * diameter**5
    return thrust, torque


# ------------------------------------------------------------------ radial loading


def _check_radii(r_hub: float, r_tip: float) -> None:
    if not (0.0 <= r_hub < r_tip and np.isfinite(r_tip)):
        raise ValueError(f"hub radius {r_hub!r} m and tip radius {r_tip!r} m are not allowed: expected 0 <= r_hub < r_tip")


def _goldstein_shape(r: np.ndarray, r_hub: float, r_tip: float) -> np.ndarray:
    """f(r*) = r* sqrt(1 - r*) on the blade span, zero off it."""
    rs = (np.asarray(r, dtype=float) - r_hub) / (r_tip - r_hub)
    inside = (rs > 0.0) & (rs < 1.0)
    return np.where(inside, np.clip(rs, 0.0, 1.0) * np.sqrt(np.clip(1.0 - rs, 0.0, 1.0)), 0.0)


def goldstein_weights(r: np.ndarray, r_hub: float, r_tip: float) -> tuple[np.ndarray, np.ndarray]:
    """Goldstein-optimum radial weights of thrust and tangential force (Hough & Ordway 1965).

    Args:
        r: radii (m), any shape.
        r_hub: hub radius (m).
        r_tip: tip radius R (m).

    Returns:
        (w_T, w_Q): thrust per unit disc area is T w_T(r) (w_T in 1/m^2, int w_T dA = 1) and
        tangential force per unit disc area is Q w_Q(r) (w_Q in 1/m^3, int w_Q r dA = 1);
        both vanish at the hub and at the tip.
    """
    _check_radii(r_hub, r_tip)
    rh = r_hub / r_tip
    shape = _goldstein_shape(r, r_hub, r_tip)
    a_t = 105.0 / (8.0 * np.pi * r_tip**2 * (1.0 - rh) * (3.0 * rh + 4.0))
    r_prime = np.maximum(np.asarray(r, dtype=float) / r_tip, rh)
    return a_t * shape, a_t * shape / (r_tip * np.where(r_prime > 0.0, r_prime, 1.0))


_GL_X, _GL_W = np.polynomial.legendre.leggauss(24)


def _gauss(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights mapped onto [a, b] (broadcast over a, b)."""
    half = 0.5 * (b - a)[..., None]
    return 0.5 * (a + b)[..., None] + half * _GL_X, half * _GL_W


def projected_weight(z: np.ndarray, r_hub: float, r_tip: float) -> np.ndarray:
    """Thrust weight over the segment's height: lambda(z) = int w_T(sqrt(z^2 + y^2)) dy (1/m).

    z is measured from the shaft axis; int_{-R}^{R} lambda dz = 1. With y = s, the integral
    runs over s from sqrt(max(r_hub^2 - z^2, 0)) to sqrt(R^2 - z^2), both signs of y, with
    the substitution s = s_b - (s_b - s_a) v^2 that removes the sqrt(1 - r*) tip behaviour.
    """
    _check_radii(r_hub, r_tip)
    z = np.abs(np.asarray(z, dtype=float))
    zc = np.minimum(z, r_tip)
    s_a = np.sqrt(np.maximum(r_hub**2 - zc**2, 0.0))
    s_b = np.sqrt(r_tip**2 - zc**2)
    v, wv = _gauss(np.zeros_like(zc), np.ones_like(zc))
    s = s_b[..., None] - (s_b - s_a)[..., None] * v**2
    ds_dv = 2.0 * (s_b - s_a)[..., None] * v
    w_t, _ = goldstein_weights(np.sqrt(zc[..., None] ** 2 + s**2), r_hub, r_tip)
    lam = 2.0 * np.sum(w_t * ds_dv * wv, axis=-1)
    return np.where(z < r_tip, lam, 0.0)


def cumulative_weight(z: np.ndarray, r_hub: float, r_tip: float) -> np.ndarray:
    """Share of the thrust below height z (from the shaft axis): W(z) = int_{-R}^{z} lambda dz.

    Computed over the annulus in polar form: the part of the circle of radius r below z is
    1/2 + arcsin(clip(z/r, -1, 1)) / pi, so W(z) = int w_T(r) 2 pi r (1/2 + arcsin(z/r)/pi) dr,
    integrated in u with r* = 1 - u^2 (which makes the integrand smooth at the tip) and
    split at r = |z| where arcsin has its kink. W(-R) = 0 and W(R) = 1 exactly: the full
    integrand is a polynomial of degree 6 in u, which the quadrature integrates exactly.
    """
    _check_radii(r_hub, r_tip)
    z = np.asarray(z, dtype=float)
    span = r_tip - r_hub
    # u of the kink at r = |z| (r* = (|z| - r_hub)/span), clipped into [0, 1]
    u_k = np.sqrt(np.clip(1.0 - (np.abs(z) - r_hub) / span, 0.0, 1.0))
    total = np.zeros(z.shape)
    for a, b in ((np.zeros_like(u_k), u_k), (u_k, np.ones_like(u_k))):
        u, wu = _gauss(a, b)
        r = r_hub + span * (1.0 - u**2)
        w_t, _ = goldstein_weights(r, r_hub, r_tip)
        below = 0.5 + np.arcsin(np.clip(z[..., None] / r, -1.0, 1.0)) / np.pi
        total = total + np.sum(w_t * 2.0 * np.pi * r * below * span * 2.0 * u * wu, axis=-1)
    return np.where(z >= r_tip, 1.0, np.where(z <= -r_tip, 0.0, total))


def segment_fractions(z_edges: np.ndarray, r_hub: float, r_tip: float) -> np.ndarray:
    """Exact share of the disc's thrust in each cell [z_k, z_k+1] of a column (edges from the axis).

    The shares sum to 1 when the edges span the segment [-R, R], on any grid.
    """
    edges = np.asarray(z_edges, dtype=float)
    if edges.ndim != 1 or len(edges) < 2 or np.any(np.diff(edges) <= 0.0):
        raise ValueError("z_edges must be a 1-D strictly increasing array of at least 2 cell edges")
    return np.diff(cumulative_weight(edges, r_hub, r_tip))


def disc_area_fractions(z_edges: np.ndarray, r_tip: float) -> np.ndarray:
    """Share of a disc's area of radius R in each height band [z_k, z_k+1] (edges from the axis).

    The area below z is (z sqrt(R^2 - z^2) + R^2 arcsin(z/R)) / (pi R^2) + 1/2: the weights
    with which a 2-D field sampled over a segment gives the disc-area mean (advance speed).
    """
    _check_radii(0.0, r_tip)
    zc = np.clip(np.asarray(z_edges, dtype=float), -r_tip, r_tip)
    if zc.ndim != 1 or len(zc) < 2 or np.any(np.diff(np.asarray(z_edges, dtype=float)) <= 0.0):
        raise ValueError("z_edges must be a 1-D strictly increasing array of at least 2 cell edges")
    below = (zc * np.sqrt(r_tip**2 - zc**2) + r_tip**2 * np.arcsin(zc / r_tip)) / (np.pi * r_tip**2) + 0.5
    return np.diff(below)


def wetted_fraction(fractions: np.ndarray, alpha: np.ndarray) -> float:
    """Disc water fraction phi = sum f_k alpha_k / sum f_k: the Goldstein-weighted VOF mean.

    Args:
        fractions: thrust shares of the cells (:func:`segment_fractions`).
        alpha: water volume fraction of the same cells, in [0, 1].
    """
    f, a = np.asarray(fractions, dtype=float), np.asarray(alpha, dtype=float)
    if f.shape != a.shape or not np.sum(f) > 0.0:
        raise ValueError(f"fractions {f.shape} and alpha {a.shape} must match and carry a positive total")
    if np.any(~(a >= 0.0)) or np.any(~(a <= 1.0)):
        raise ValueError(f"water fraction alpha in [{a.min():g}, {a.max():g}] is not allowed: expected in [0, 1]")
    return float(np.sum(f * a) / np.sum(f))


def span_reduction(thrusts: np.ndarray, span: float, z: np.ndarray, r_hub: float, r_tip: float) -> tuple[float, np.ndarray]:
    """Map the 3-D thrusts of discs that share x and z to the 2-D solver's segment load.

    Args:
        thrusts: thrust of each disc on that segment (N), e.g. [T_port, T_starboard].
        span: the solver's span, the hull beam B (m).
        z: heights from the shaft axis at which to evaluate the weight (m).
        r_hub, r_tip: hub and tip radius (m).

    Returns:
        (F', lambda(z)): force per unit span F' = sum T / B (N/m) and its weight over the
        segment (1/m, integrating to 1), so the force per unit span and unit height is
        F' lambda(z) and int F' lambda dz * B = sum T.
    """
    t = np.asarray(thrusts, dtype=float)
    if not span > 0.0:
        raise ValueError(f"span = {span!r} m is not allowed: expected the positive hull beam")
    return float(t.sum()) / span, projected_weight(z, r_hub, r_tip)
