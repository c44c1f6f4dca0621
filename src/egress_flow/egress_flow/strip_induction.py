"""The actuator strip's own induced velocity ahead of it, and the effective advance speed.

A propeller's open-water curves K_T(J), K_Q(J) are given against the speed of the undisturbed
stream, J = V_A / (n D). The flow a disc model samples ahead of itself also holds the disc's own
induced inflow, so taking that velocity as V_A overstates J and understates the thrust: the
"total" wake is not the "effective" wake (Hally 1996, "Propeller analysis using RANS/BEM coupling
accounting for blade blockage", Propellers/Shafting Symposium, SNAME; Rijpkema, Starke & Bosschers
2013, "Numerical simulation of propeller-hull interaction and determination of the effective wake
field using a hybrid RANS-BEM approach", smp'13, section 3: effective wake = total wake less the
propeller-induced velocity). In 2-D the induction decays only as 1/distance upstream, so one
diameter ahead it is still about 30 % of its value at the disc (docs/propeller.md).

The strip model (Glauert's actuator disc in the plane; Batchelor 1967, section 6.4 for the
vortex-sheet picture): a uniformly loaded strip of height 2R in a stream V, thrust F' per unit
span, sheds two semi-infinite vortex sheets from its edges, of strength gamma = 2 u_d, where u_d
is the induced speed at the strip. Momentum through the strip gives

    F' = rho (2R) (V + u_d) (2 u_d),   so   u_d = (sqrt(V^2 + F'/(rho R)) - V) / 2.

At (x, s), x along the axis (x < 0 upstream) and s across it, the two sheets induce the axial speed

    u(x, s) = (u_d / pi) [Theta(R - s) + Theta(R + s)],   Theta(c) = sign(c) pi/2 + arctan(x / c),

which is u_d (1 + (2/pi) arctan(x/R)) on the axis, u_d at the strip and 2 u_d far downstream.
The sampled speed is then V_s = V + g u_d(V), with g the sampling area's mean of u / u_d; the
effective advance speed is the V that solves it. The strip is uniformly loaded here while the
disc carries the Goldstein weight; the open_water validation measures what that leaves
(docs/flow.md).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq


def axial_induction_factor(ahead: float, offsets: np.ndarray, weights: np.ndarray, r_tip: float) -> float:
    """g: the weighted mean of u / u_d over sampling points ``ahead`` metres upstream of the strip.

    Args:
        ahead: distance of the sampling points upstream of the strip (m, > 0).
        offsets: the points' distances s across the axis (m).
        weights: their weights (any scale, summing to > 0), e.g. disc-area shares.
        r_tip: the strip's half-height R (m).
    """
    s = np.asarray(offsets, dtype=float)
    x = -float(ahead)

    def theta(c: np.ndarray) -> np.ndarray:
        # c = 0 is the sheet itself: upstream of its start the limit is 0 from either side
        safe = np.where(c == 0.0, 1.0, c)
        return np.where(c == 0.0, 0.0, np.sign(c) * (0.5 * math.pi) + np.arctan(x / safe))

    g = (theta(r_tip - s) + theta(r_tip + s)) / math.pi
    w = np.asarray(weights, dtype=float)
    return float(np.sum(w * g) / np.sum(w))


def induced_speed_at_strip(advance_speed: float, thrust_per_span: float, rho: float, r_tip: float) -> float:
    """u_d = (sqrt(V^2 + F'/(rho R)) - V) / 2 from 2-D momentum theory (module docstring).

    A stream from astern (V < 0) is taken as V = 0, the bollard point, where momentum theory holds;
    a strip without thrust (F' <= 0) induces nothing.
    """
    if thrust_per_span <= 0.0:
        return 0.0
    v = max(advance_speed, 0.0)
    return 0.5 * (math.sqrt(v * v + thrust_per_span / (rho * r_tip)) - v)


def effective_advance_speed(sampled: float, thrust_per_span: float, rho: float, r_tip: float, factor: float) -> float:
    """The V with V + factor * u_d(V) = sampled: the sampled advance speed less the strip's own induction.

    ``factor`` is :func:`axial_induction_factor` of the sampling area, in [0, 1) upstream. The left
    side rises with V (its slope is at least 1 - factor), so the root is unique; it lies between
    ``low = sampled - factor * u_d(0)`` and ``sampled``, u_d(0) being the largest induction. A root at
    V <= 0, where u_d is u_d(0), is ``low`` itself.
    """
    u0 = induced_speed_at_strip(0.0, thrust_per_span, rho, r_tip)
    low = sampled - factor * u0
    if low <= 0.0 or factor * u0 == 0.0:
        return low

    def residual(v: float) -> float:
        return v + factor * induced_speed_at_strip(v, thrust_per_span, rho, r_tip) - sampled

    return brentq(residual, low, sampled, xtol=1e-12, rtol=1e-14)
