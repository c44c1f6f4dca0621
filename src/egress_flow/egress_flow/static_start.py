"""The start at rest: the static equilibrium of the hull and its wheels on the linear ride model's springs and
tyres on level ground (``init.static``).

At rest the velocity terms of Kane's equations vanish, so the bodies are in equilibrium where the generalised
active forces do, ``Q(q) = 0`` (Kane & Levinson, *Dynamics: Theory and Applications*, 1985, sec. 6.1: the
static equilibrium of a holonomic system; :mod:`.rigid_body` evaluates Q as the integrator does), for the
loads of the linear model (:mod:`egress_vehicle.linear_vehicle`): gravity, each tyre's spring
``k_t d_i`` along the ground's normal (world z) at the overlap ``d_i = R_w - (z_i - z_g)`` of wheel centre
i above the ground z_g (a point-contact tyre, ride paper Fig. 2), and the suspension's ``-k_s Δz_i`` and
``-k_h Δx_i`` on the travel coordinates. Level ground pushes only vertically, so the world x, y and yaw are
free (no horizontal force, no yaw moment); the unknowns are the hull CG's height, its pitch and roll and
each wheel's travel (Δx_i, Δz_i), and the equations the vertical force, the roll and pitch moments and the
2n travel forces. The springs act along the hull's axes, so on a pitched hull a wheel's weight and its
tyre's load have a component along its fore-aft travel: the solve keeps the full geometry (no small-angle
step), Newton's method from the unpitched start, each step's Jacobian by central differences.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from egress_msgs_py.errors import ConfigError

from .rigid_body import Loads, VehicleBodies, attitude

NEWTON_MAX_ITER = 30
"""Newton steps allowed; the forces are linear but for the attitude's trigonometry, so it takes 3-4."""

RESIDUAL_TOL = 1e-10
"""Largest generalised force left at rest, as a fraction of the vehicle's weight (N, or N m per m)."""


@dataclass(frozen=True)
class LinearSupport:
    """What holds the linear ride model's vehicle up at rest (``linear.*``, ``vehicle.wheel_radius_m``,
    ``substrate.foot_z_m``), SI."""

    suspension_k_Npm: float
    """Vertical spring rate k_s (Δz = 0 at the spring's free length)."""
    horizontal_k_Npm: float
    """Fore-aft rate k_h of the wheel carrier."""
    tire_k_Npm: float
    """Tyre spring rate k_t."""
    wheel_radius_m: float
    """R_w."""
    ground_z_m: float
    """World z of the level ground under the wheels."""

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> LinearSupport:
        """The support of a validated parameter dict (the schema's rules put the start on level ground)."""
        return cls(suspension_k_Npm=p["linear.suspension_k_Npm"], horizontal_k_Npm=p["linear.horizontal_k_Npm"],
                   tire_k_Npm=p["linear.tire_k_Npm"], wheel_radius_m=p["vehicle.wheel_radius_m"],
                   ground_z_m=p["substrate.foot_z_m"])


@dataclass(frozen=True)
class RestState:
    """The static equilibrium: hull CG height (world z, m), pitch (rad, nose down), roll (rad, left side up)
    and each wheel's travel (Δx, Δz), (n, 2) m."""

    hull_z_m: float
    pitch_rad: float
    roll_rad: float
    travel_m: np.ndarray


def _residual(bodies: VehicleBodies, support: LinearSupport, xy: np.ndarray, unknowns: np.ndarray) -> np.ndarray:
    """The vertical force, the hull-frame roll and pitch moments and the travel forces at rest (3 + 2n)."""
    s = support
    bodies.set_state([xy[0], xy[1], unknowns[0]], attitude(unknowns[1], unknowns[2]), np.zeros(3), np.zeros(3),
                     unknowns[3:].reshape(bodies.n, 2))
    overlap = s.wheel_radius_m - (bodies.wheel_positions()[:, 2] - s.ground_z_m)
    wheel_force = np.zeros((bodies.n, 3))
    wheel_force[:, 2] = s.tire_k_Npm * np.maximum(overlap, 0.0)
    travel_force = -bodies.s * [s.horizontal_k_Npm, s.suspension_k_Npm]
    q = bodies.forces_at_rest(Loads(wheel_force=wheel_force, travel_force=travel_force))
    return np.concatenate([[q[2]], q[3:5], q[6:]])


def rest_state(bodies: VehicleBodies, support: LinearSupport, xy: tuple[float, float]) -> RestState:
    """The static equilibrium of ``bodies`` on ``support`` with the hull CG over world ``xy`` (module docstring);
    the bodies are left in it, at rest.

    The schema's rule for ``init.static`` gives it wheels and both spring rates > 0.

    Raises:
        ConfigError: no equilibrium with every tyre on the ground (a wheel hanging free).
    """
    s, n = support, bodies.n
    weight = -float(bodies.g[2]) * (bodies.m_h + n * bodies.m_w)
    per_wheel = weight / n
    travel = np.column_stack([np.zeros(n), np.full(n, per_wheel / s.suspension_k_Npm)])
    below = bodies.a[:, 2] + travel[:, 1]             # the wheel centres' height on the hull frame's z, unpitched
    x = np.concatenate([[s.ground_z_m + s.wheel_radius_m - per_wheel / s.tire_k_Npm - float(np.mean(below)), 0.0, 0.0],
                        travel.ravel()])
    xy_arr = np.asarray(xy, dtype=float)
    scale = np.concatenate([[1e-4, 1e-5, 1e-5], np.full(2 * n, 1e-5)])   # central-difference steps, m and rad
    for _ in range(NEWTON_MAX_ITER):
        r = _residual(bodies, s, xy_arr, x)
        if np.max(np.abs(r)) <= RESIDUAL_TOL * weight:
            break
        jac = np.empty((x.size, x.size))
        for j in range(x.size):
            dx = np.zeros(x.size)
            dx[j] = scale[j]
            jac[:, j] = (_residual(bodies, s, xy_arr, x + dx) - _residual(bodies, s, xy_arr, x - dx)) / (2 * scale[j])
        x = x - np.linalg.solve(jac, r)
    else:
        raise ConfigError(f"init.static: no static equilibrium found in {NEWTON_MAX_ITER} Newton steps (largest force "
                          f"left {np.max(np.abs(r)):.3g} N against the weight {weight:.4g} N)")
    overlap = s.wheel_radius_m - (bodies.wheel_positions()[:, 2] - s.ground_z_m)
    if np.any(overlap <= 0.0):
        raise ConfigError(f"init.static: at rest wheel(s) {np.flatnonzero(overlap <= 0.0).tolist()} hang off the "
                          "ground: expected every tyre to carry load (check vehicle.wheel_z_m and the spring rates)")
    _residual(bodies, s, xy_arr, x)                   # leave the bodies in the equilibrium itself
    return RestState(hull_z_m=float(x[0]), pitch_rad=float(x[1]), roll_rad=float(x[2]), travel_m=x[3:].reshape(n, 2))
