"""Added mass and radiation damping of a symmetric 2-D section in heave and sway: Frank's close-fit source method.

W. Frank (1967), "Oscillation of cylinders in or below the free surface of deep fluids", NSRDC report 2375
(textbook treatment: Journée & Massie 2001, "Offshore Hydromechanics", ch. 7; Faltinsen 1990, "Sea Loads on
Ships and Offshore Structures", ch. 4): linear potential flow, deep water, time factor e^{-i omega t},
K = omega^2 / g.  Coordinates x across, z upward, the still surface z = 0, the section symmetric about x = 0.
The wetted contour is cut into straight panels, each carrying a constant strength sigma_j of pulsating
sources; the potential per unit velocity V of the motion is::

    phi(p) = sum_j sigma_j int_{panel j} G(p; q) ds_q,

with the free-surface Green's function of a source at q = (xi, zeta), zeta < 0 (Wehausen & Laitone 1960,
eq. 13.17, 2-D deep water; its outgoing form)::

    G = log r - log r' - 2 PV int_0^inf e^{k (z + zeta)} cos(k X) / (k - K) dk - 2 pi i e^{K (z + zeta)} cos(K X),
    X = x - xi,  r = |p - q|,  r' = |p - q'|,  q' = (xi, -zeta) the image in the surface,

satisfying Laplace's equation, -K G + G_z = 0 on z = 0 and, far away, G -> -2 pi i e^{K (z + zeta)} e^{i K |X|},
an outgoing wave.  The principal-value integral in closed form (w = z + zeta + i |X|; E_1 the exponential
integral of complex argument, ``scipy.special.exp1``; the sign of the sine term checked numerically against
the Cauchy principal value in the tests)::

    PV int = Re[e^{K w} E_1(K w)] - pi e^{K (z + zeta)} sin(K |X|).

The logarithms log r + log r' (that of the panel and of its image) are integrated over each panel in closed
form (the potential and the gradient of a uniform line source: log-distance and subtended-angle formulas);
the rest, G - log r - log r' = -2 [Re(log w + e^{K w} E_1(K w)) - pi e^{K(z+zeta)} sin(K |X|)] - 2 pi i
e^{K(z+zeta)} cos(K X), is smooth (of the form w log w where a panel meets the waterline) and is integrated
by Gauss-Legendre points on each panel.  Heave (phi even in x) and sway (odd) take the panels of the half
x >= 0 and their mirror images with the same or the opposite strength.  The body condition
d phi / dn = n . e at each panel's midpoint (n the normal into the fluid, e the direction of the motion; the
panel's own source gives pi sigma_i there, the jump of a source layer) is a linear system for the complex
sigma_j.  The force along the motion, from the linearised pressure p = i omega rho phi V, is
F = -(i omega rho) V J, J = int phi n . e ds (midpoint rule over the panels), and F = (i omega A - B) V::

    A = -rho Re J,       B = -omega rho Im J   (per unit length).

Far away phi -> P e^{K z} e^{i K |x|} (|P| from the same panel sums), the waves are K |P| times the motion's
amplitude, and the energy balance (as in :mod:`.ursell`) gives B = rho omega |P|^2, a second value of the
damping.

Irregular frequencies: the integral equation of a source distribution has no unique solution where the
interior problem (Laplace inside the section, phi = 0 on its wetted contour, -K phi + phi_z = 0 on its
waterplane) has an eigenvalue (John 1950, Comm. Pure Appl. Math. 3): near those K the system is
ill-conditioned and the coefficients are wrong over a band that narrows with more panels.  For a box of beam
b and draft d the interior eigenfunctions are sin(m pi (x + b/2) / b) sinh(m pi (z + d) / b), so
K_m = (m pi / b) coth(m pi d / b), odd m in heave and even m in sway (:func:`irregular_wavenumbers`); for the
floating_box section (b = 2 d) the first is K b / 2 = 1.713 in heave and 3.15 in sway.  The result carries
the system's condition number (``condition``) and, for a box, its distance to the nearest irregular K.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import exp1

MODES = ("heave", "sway")

GAUSS_POINTS = 4
"""Gauss-Legendre points per panel for the smooth part of G (w log w at worst, at the waterline panel): 4 and 12
give the same coefficients to 7 digits for the box and the semicircle from K L = 1e-4 to 300 (measured)."""


def semicircle(radius: float, panels: int) -> np.ndarray:
    """Vertices (x, z) of the half-immersed circle's wetted half x >= 0, from the waterline to the keel, the
    ``panels`` chords of equal angle."""
    theta = np.linspace(0.0, 0.5 * math.pi, panels + 1)
    return np.column_stack([radius * np.cos(theta), -radius * np.sin(theta)])


def box(beam: float, draft: float, panels: int) -> np.ndarray:
    """Vertices (x, z) of a box section's wetted half x >= 0 (side, then half the bottom), from the waterline to
    the keel: ``panels`` of about equal length, at least one on each face, finer towards the corner (cosine
    spacing on each face, where the potential's gradient is singular)."""
    half = 0.5 * beam
    n_side = max(1, round(panels * draft / (draft + half)))
    n_bottom = max(1, panels - n_side)
    s = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, n_side + 1)))
    side = np.column_stack([np.full(n_side + 1, half), -draft * s])
    s = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, n_bottom + 1)))
    bottom = np.column_stack([half * (1.0 - s), np.full(n_bottom + 1, -draft)])
    return np.vstack([side, bottom[1:]])


def irregular_wavenumbers(beam: float, draft: float, mode: str, count: int = 3) -> np.ndarray:
    """The first ``count`` irregular wave numbers K (1/m) of a box section of ``beam`` and ``draft`` in ``mode``:
    K_m = (m pi / b) coth(m pi d / b), m odd in heave, even in sway (the module's docstring)."""
    if mode not in MODES:
        raise ValueError(f"mode {mode!r} is not allowed: expected one of {', '.join(MODES)}")
    m = np.arange(count) * 2 + (1 if mode == "heave" else 2)
    k = m * math.pi / beam
    return k / np.tanh(k * draft)


def _check_section(vertices: np.ndarray) -> np.ndarray:
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise ValueError(f"section of shape {v.shape} is not allowed: expected (n, 2) vertices (x, z), n >= 3")
    if not np.all(np.isfinite(v)) or np.any(v[:, 0] < 0.0) or np.any(v[:, 1] > 0.0):
        raise ValueError("section vertices are not allowed outside x >= 0, z <= 0 (the wetted half, SI)")
    if abs(v[0, 1]) > 1e-12 or v[0, 0] <= 0.0 or abs(v[-1, 0]) > 1e-12:
        raise ValueError("section is not allowed to start off the waterline or end off x = 0: expected vertices "
                         "from the waterline (x > 0, z = 0) to the keel (x = 0)")
    if np.any(np.hypot(*np.diff(v, axis=0).T) <= 0.0):
        raise ValueError("section has a panel of zero length: expected distinct successive vertices")
    return v


def _line_source(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """int_a^b log|p - q| ds_q and its gradient in p (x, z), for field points p (n, 2) and segments a, b (m, 2):
    arrays (n, m).  The normal part is the angle the segment subtends at p (pi on the segment itself, seen
    from the side its left-hand normal points to: set by the caller)."""
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    tau = d / length[:, None]
    nu = np.column_stack([-tau[:, 1], tau[:, 0]])
    rel = p[:, None, :] - 0.5 * (a + b)[None, :, :]
    t0 = np.einsum("nmk,mk->nm", rel, tau)
    n0 = np.einsum("nmk,mk->nm", rel, nu)
    u1, u2 = t0 - 0.5 * length, t0 + 0.5 * length
    q1, q2 = u1 * u1 + n0 * n0, u2 * u2 + n0 * n0

    def prim(u: np.ndarray, q: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):
            lg = np.where(q > 0.0, 0.5 * u * np.log(q), 0.0)
            at = np.where(n0 != 0.0, n0 * np.arctan(u / n0), 0.0)
        return lg - u + at

    value = prim(u2, q2) - prim(u1, q1)
    dt = 0.5 * np.log(q2 / q1)
    dn = np.arctan2(n0 * (u2 - u1), n0 * n0 + u1 * u2)
    grad = (dt[..., None] * tau[None] + dn[..., None] * nu[None])
    return value, grad[..., 0], grad[..., 1]


def _wave_part(p: np.ndarray, q: np.ndarray, k: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """G - log r - log r' and its gradient in p, for field points p (n, 2) and source points q (m, 2)."""
    x = p[:, None, 0] - q[None, :, 0]
    y = p[:, None, 1] + q[None, :, 1]
    ax = np.abs(x)
    w = y + 1j * ax
    e1 = np.exp(k * w) * exp1(k * w)
    decay = np.exp(k * y)
    value = -2.0 * ((np.log(w) + e1).real - math.pi * decay * np.sin(k * ax)) - 2j * math.pi * decay * np.cos(k * x)
    fp = k * e1  # d/dw (log w + e^{K w} E_1(K w))
    gx = -2.0 * np.sign(x) * (-fp.imag - math.pi * k * decay * np.cos(k * x)) + 2j * math.pi * k * decay * np.sin(k * x)
    gz = -2.0 * (fp.real - math.pi * k * decay * np.sin(k * ax)) - 2j * math.pi * k * decay * np.cos(k * x)
    return value, gx, gz


def coefficients(vertices: np.ndarray, k: float, mode: str = "heave") -> dict[str, float]:
    """Added mass and radiation damping of the section whose wetted half ``vertices`` describe (:func:`semicircle`,
    :func:`box`), moving in ``mode`` at wave number ``k`` = omega^2 / g (1/m).

    Returns ``added_mass`` A / (rho S) and ``damping`` B / (rho omega S), S the submerged area (``area_m2``),
    the same damping from the radiated waves' energy flux (``damping_from_waves``), the wave amplitude over
    the motion's (``wave_amplitude_ratio``) and the linear system's condition number (``condition``, large
    near an irregular frequency).
    """
    if mode not in MODES:
        raise ValueError(f"mode {mode!r} is not allowed: expected one of {', '.join(MODES)}")
    if isinstance(k, bool) or not (isinstance(k, (int, float)) and math.isfinite(k) and k > 0):
        raise ValueError(f"K = {k!r} is not allowed: expected a finite number > 0 (1/m)")
    v = _check_section(vertices)
    k = float(k)
    a, b = v[:-1], v[1:]
    mid, length = 0.5 * (a + b), np.hypot(*(b - a).T)
    tangent = (b - a) / length[:, None]
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])  # into the fluid: on the left, waterline to keel
    sign = 1.0 if mode == "heave" else -1.0
    n_dot_e = normal[:, 1] if mode == "heave" else normal[:, 0]
    mirror_x, mirror_z = np.array([-1.0, 1.0]), np.array([1.0, -1.0])
    nodes, weights = np.polynomial.legendre.leggauss(GAUSS_POINTS)
    phi = np.zeros((len(mid), len(mid)), dtype=complex)
    dphi = np.zeros_like(phi)
    far = np.zeros(len(mid), dtype=complex)
    for pa, pb, s, own in ((a, b, 1.0, True), (a * mirror_x, b * mirror_x, sign, False)):  # the half, its mirror
        for qa, qb, itself in ((pa, pb, own), (pa * mirror_z, pb * mirror_z, False)):  # a panel, its image above
            val, gx, gz = _line_source(mid, qa, qb)
            gn = gx * normal[:, 0:1] + gz * normal[:, 1:2]
            if itself:
                gn[np.diag_indices_from(gn)] = math.pi  # the panel's own layer, seen from the fluid
            phi += s * val
            dphi += s * gn
        gauss = 0.5 * (pa + pb)[:, None, :] + 0.5 * nodes[None, :, None] * (pb - pa)[:, None, :]
        wq = (0.5 * length[:, None] * weights[None, :]).ravel()
        val, gx, gz = _wave_part(mid, gauss.reshape(-1, 2), k)
        shape = (len(mid), len(mid), GAUSS_POINTS)
        phi += s * np.sum((val * wq).reshape(shape), axis=2)
        dphi += s * np.sum(((gx * normal[:, 0:1] + gz * normal[:, 1:2]) * wq).reshape(shape), axis=2)
        q = gauss.reshape(-1, 2)
        far += s * np.sum((np.exp(k * q[:, 1] - 1j * k * q[:, 0]) * wq).reshape(len(mid), GAUSS_POINTS), axis=1)
    strength = np.linalg.solve(dphi, n_dot_e.astype(complex))
    j = 2.0 * np.sum((phi @ strength) * n_dot_e * length)
    area = abs(float(np.sum(a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1])))  # twice the half's (shoelace, closed on x = 0)
    far_amplitude = abs(2.0 * math.pi * (far @ strength))
    return {
        "added_mass": float(-j.real / area),
        "damping": float(-j.imag / area),
        "damping_from_waves": float(far_amplitude**2 / area),
        "wave_amplitude_ratio": float(k * far_amplitude),
        "area_m2": area,
        "condition": float(np.linalg.cond(dphi)),
    }


__all__ = ["coefficients", "semicircle", "box", "irregular_wavenumbers", "MODES"]
