"""Linear 7-DOF ride model: the reference the nodes' ride response is checked against.

The ride paper's ground model (its Eqs. 1-7, Table 1): a sprung body in heave z, pitch θ and roll φ on
four suspension springs k_s and dampers c_s, each over a wheel of mass m_w in vertical hop w_i on a tyre
spring k_t (and damper c_t) to the road height r_i under it. Coordinates are perturbations about the
static equilibrium: z up, θ about the body's +y (positive nose down: a corner at x_i rises by -x_i θ),
φ about +x (a corner at y_i rises by y_i φ), w_i the wheel centres' heights. The spring's travel is
``s_i = w_i - (z - x_i θ + y_i φ)``; the equations are ``M q̈ + C q̇ + K q = B_k r + B_c ṙ`` with

* ``K = k_s Tᵀ T + k_t P Pᵀ - K_g``, ``C = c_s Tᵀ T + c_t P Pᵀ`` (T the travel map, P the wheel rows),
  the classical 7-DOF (Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 5; Jazar, *Vehicle
  Dynamics*, 2008, sec. 15.6);
* three terms the classical form drops and a vehicle whose wheels are rigid bodies carried by the hull
  has (the first two a few per cent of the roll and pitch frequencies of this small, light vehicle):

  - the body's effective pitch and roll inertia. The wheels move with the body fore-aft and sideways
    (only their hop is free), so a pitch or roll rate swings their masses about the body's CG at the
    height h_i of the wheel centres below it, and their own moments of inertia turn with the body.
    With no horizontal force on the tyres (a point contact on a frictionless road: the linear model
    has no tractive or lateral force) surge, sway and yaw are free: their momenta stay zero and the
    reduced inertia is the Schur complement ``M_rr - M_rc M_cc⁻¹ M_cr`` of the kinetic energy's
    Hessian over (ride, horizontal) rates (Routh's reduction of cyclic coordinates; Goldstein,
    *Classical Mechanics*, 3rd ed., sec. 8.3);
  - the preload's geometric stiffness. The springs act along the body's z axis: tilting the body by
    θ (or φ) with spring forces F_i at wheel centres h_i below its CG lowers its potential by
    ``Σ F_i h_i θ² / 2`` (the second-order term of the travel ``s = (w - z + x θ - y φ)/(cos θ cos φ) -
    a_z``), so ``K_g = Σ F_i h_i`` on the pitch and roll diagonals: the road's vertical reactions at
    the shifted wheels tip the body (the pendulum term of a body above its supports);
  - the road's slope. On a road passing at speed v the tyre force is normal to the road, tilted back by
    its slope r' = ṙ / v: a fore-aft force ``-F_t ṙ / v`` at each wheel centre (F_t the static tyre
    load), whose generalised force is reduced like the inertia (it pitches the body through the wheels'
    height below the CG); an input, no change to the modes.

The static equilibrium (spring forces F_i, heights h_i) is solved from the same linear model under
gravity with the springs at their free length at ``wheel_z`` below the CG. Left out: the fore-aft
compliance of the wheel carriers (the wheels are rigid fore and aft; a static condensation of a 100 kN/m
carrier moves pitch by -0.04 %), the gyroscopic moments of the spinning wheels (the 6DOF core leaves
the spin out of the angular momentum too) and, being linear, the road's second-order drag (the mean of the
dynamic tyre load times the slope), which slows a freely rolling vehicle and so pitches it (docs/ride.md,
"Pitch below 1.1 Hz"). The module is independent of the nodes: plain numpy/scipy
from the parameters.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import scipy.linalg
import scipy.optimize

RIDE_DOFS = ("heave", "pitch", "roll")
"""The body's freedoms, in the order of the coordinates (the wheels' hops follow)."""

MODE_NAMES = ("bounce", "pitch", "roll", "front hop", "front tramp", "rear hop", "rear tramp")
"""The seven modes: the body's three, then each axle's wheels in phase (hop) and in anti-phase (tramp)."""


@dataclass(frozen=True)
class RideConfig:
    """The ride model's parameters, SI; the wheels one per entry of ``wheel_x``, principal inertias."""

    sprung_mass_kg: float
    sprung_inertia_kgm2: tuple[float, float, float]
    wheel_mass_kg: float
    wheel_inertia_kgm2: tuple[float, float, float]
    wheel_x_m: tuple[float, ...]
    wheel_y_m: tuple[float, ...]
    wheel_z_m: tuple[float, ...]
    """Wheel centres below the CG with the springs at their free length (negative), m."""
    suspension_k_Npm: float
    suspension_c_Nspm: float
    tire_k_Npm: float
    tire_c_Nspm: float
    gravity_mps2: float

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> RideConfig:
        """The model of a validated parameter dict of a ``vehicle.model: linear`` scenario."""
        return cls(sprung_mass_kg=p["vehicle.hull_mass_kg"], sprung_inertia_kgm2=tuple(p["vehicle.hull_inertia_kgm2"]),
                   wheel_mass_kg=p["vehicle.wheel_mass_kg"], wheel_inertia_kgm2=tuple(p["vehicle.wheel_inertia_kgm2"]),
                   wheel_x_m=tuple(p["vehicle.wheel_x_m"]), wheel_y_m=tuple(p["vehicle.wheel_y_m"]),
                   wheel_z_m=tuple(p["vehicle.wheel_z_m"]), suspension_k_Npm=p["linear.suspension_k_Npm"],
                   suspension_c_Nspm=p["linear.suspension_c_Nspm"], tire_k_Npm=p["linear.tire_k_Npm"],
                   tire_c_Nspm=p["linear.tire_c_Nspm"], gravity_mps2=p["sim.gravity_mps2"])


@dataclass(frozen=True)
class Mode:
    """A mode of the damped model: the name of the coordinate group it moves most (by kinetic energy),
    its natural frequency |λ| / 2π (Hz) and damping ratio -Re λ / |λ|."""

    name: str
    natural_hz: float
    damping_ratio: float


class RideReference:
    """The linear 7-DOF ride model of a :class:`RideConfig` (module docstring).

    Args:
        config: the parameters.
        road_speed_mps: the speed at which the road passes under the wheels (0: a vertical shaker, no slope).
        classical: drop the effective-inertia and preload terms (the textbook and the paper's Eqs. 1-7).
    """

    def __init__(self, config: RideConfig, road_speed_mps: float = 0.0, classical: bool = False):
        c = config
        self.config = c
        self.road_speed = road_speed_mps
        self.classical = classical
        self.x = np.asarray(c.wheel_x_m, dtype=float)
        self.y = np.asarray(c.wheel_y_m, dtype=float)
        self.n = self.x.size
        n = self.n
        self.T = np.column_stack([-np.ones(n), self.x, -self.y, np.eye(n)])
        """Travel map s = T q, (n, 3 + n)."""
        self.P = np.vstack([np.zeros((3, n)), np.eye(n)])
        """The wheel rows: the tyre forces' generalised directions, (3 + n, n)."""
        k_classic = c.suspension_k_Npm * self.T.T @ self.T + c.tire_k_Npm * self.P @ self.P.T
        self.spring_force_N = self._static_spring_forces(k_classic)
        """Static spring force on the body at each corner (up), N."""
        self.wheel_height_m = -(np.asarray(c.wheel_z_m, dtype=float) + self.spring_force_N / c.suspension_k_Npm)
        """Static height of each wheel centre below the body's CG, m."""
        self.K = k_classic.copy()
        self.C = c.suspension_c_Nspm * self.T.T @ self.T + c.tire_c_Nspm * self.P @ self.P.T
        if not classical:
            preload = float(self.spring_force_N @ self.wheel_height_m)
            self.K[1, 1] -= preload
            self.K[2, 2] -= preload
        self.M, self.fore_aft = self._reduced_inertia()
        self.tire_force_N = self.spring_force_N + config.wheel_mass_kg * config.gravity_mps2
        """Static tyre load of each wheel, N."""

    def _static_spring_forces(self, k: np.ndarray) -> np.ndarray:
        """Spring forces at rest: the displacement of the linear model under gravity from the free length."""
        c = self.config
        weight = -c.gravity_mps2 * np.concatenate([[c.sprung_mass_kg, 0.0, 0.0], np.full(self.n, c.wheel_mass_kg)])
        q = np.linalg.solve(k, weight)
        return c.suspension_k_Npm * (self.T @ q)

    def _reduced_inertia(self) -> tuple[np.ndarray, np.ndarray]:
        """M over (z, θ, φ, w_i) and the generalised force of a unit fore-aft force at each wheel centre,
        (3 + n, n) (module docstring): the Routh reduction of the kinetic energy's Hessian over the ride and
        the horizontal rates and of the horizontal forces, or the classical diagonal (no fore-aft forces)."""
        c = self.config
        n, m_w = self.n, c.wheel_mass_kg
        i_body = np.asarray(c.sprung_inertia_kgm2, dtype=float)
        if self.classical:
            return (np.diag(np.concatenate([[c.sprung_mass_kg, i_body[1], i_body[0]], np.full(n, m_w)])),
                    np.zeros((3 + n, n)))
        i_rot = i_body + n * np.asarray(c.wheel_inertia_kgm2, dtype=float)    # the wheels turn with the body
        h = self.wheel_height_m
        # rates p = (ż, θ̇, φ̇, ẇ_i | ẋ, ẏ, ψ̇); wheel i's horizontal velocity (ẋ - h θ̇ - y ψ̇, ẏ + h φ̇ + x ψ̇)
        dof = 3 + n + 3
        m = np.zeros((dof, dof))
        m[0, 0] = c.sprung_mass_kg
        m[1, 1], m[2, 2], m[-1, -1] = i_rot[1], i_rot[0], i_rot[2]
        m[3 + n, 3 + n] = m[4 + n, 4 + n] = c.sprung_mass_kg
        fore_aft = np.zeros((dof, n))
        for i in range(n):
            m[3 + i, 3 + i] += m_w
            jx = np.zeros(dof)
            jy = np.zeros(dof)
            jx[[3 + n, 1, -1]] = 1.0, -h[i], -self.y[i]
            jy[[4 + n, 2, -1]] = 1.0, h[i], self.x[i]
            m += m_w * (np.outer(jx, jx) + np.outer(jy, jy))
            fore_aft[:, i] = jx
        r, f = slice(0, 3 + n), slice(3 + n, dof)
        to_ride = m[r, f] @ np.linalg.inv(m[f, f])
        return m[r, r] - to_ride @ m[f, r], fore_aft[r] - to_ride @ fore_aft[f]

    def input_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """(B_k, B_c) of the generalised road forces ``B_k r + B_c ṙ``, each (3 + n, n): the tyre springs and
        dampers, and, on a road passing at ``road_speed`` v, its slope r' = ṙ / v tilting each tyre's static
        load F_t back by r' (a fore-aft force -F_t ṙ / v at the wheel centre)."""
        c = self.config
        b_c = c.tire_c_Nspm * self.P
        if self.road_speed > 0.0:
            b_c = b_c - self.fore_aft * (self.tire_force_N / self.road_speed)
        return c.tire_k_Npm * self.P, b_c

    @cached_property
    def state_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """(A, B) of ``ẋ = A x + B [r; ṙ]`` with ``x = (q, q̇)``."""
        nq = self.M.shape[0]
        m_inv = np.linalg.inv(self.M)
        a = np.block([[np.zeros((nq, nq)), np.eye(nq)], [-m_inv @ self.K, -m_inv @ self.C]])
        b = np.vstack([np.zeros((nq, 2 * self.n)), m_inv @ np.hstack(self.input_matrices())])
        return a, b

    def modes(self) -> dict[str, Mode]:
        """The seven modes by name (:data:`MODE_NAMES`), from the eigenvalues of A. Names go to modes by
        their share of kinetic energy in each group of (heave, pitch, roll, per axle the wheels' mean and
        half-difference), the assignment with the largest total share (nearly equal wheel modes mix);
        requires two axles of a left and a right wheel each."""
        a, _ = self.state_matrices
        lam, vec = scipy.linalg.eig(a)
        nq = self.M.shape[0]
        basis = self._mode_basis()
        oscillating = np.flatnonzero(lam.imag > 0)
        if oscillating.size != len(MODE_NAMES):
            raise ValueError(f"the ride model has {oscillating.size} underdamped modes, expected "
                             f"{len(MODE_NAMES)}: every mode must oscillate for its frequency to mean anything")
        modal_mass = np.diag(basis.T @ self.M @ basis)
        share = np.empty((oscillating.size, len(MODE_NAMES)))
        for row, k in enumerate(oscillating):
            energy = np.abs(np.linalg.solve(basis, vec[nq:, k])) ** 2 * modal_mass
            share[row] = energy / energy.sum()
        rows, cols = scipy.optimize.linear_sum_assignment(-share)
        out = {MODE_NAMES[c]: Mode(MODE_NAMES[c], abs(lam[oscillating[r]]) / (2 * np.pi),
                                   -lam[oscillating[r]].real / abs(lam[oscillating[r]])) for r, c in zip(rows, cols)}
        return {name: out[name] for name in MODE_NAMES}

    def _mode_basis(self) -> np.ndarray:
        """Columns: heave, pitch, roll, then per axle (front = larger x) the wheels in phase and in anti-phase."""
        n = self.n
        axles = sorted(set(self.x.tolist()), reverse=True)
        if n != 4 or len(axles) != 2:
            raise ValueError(f"the ride model's modes need 4 wheels on 2 axles, got {n} wheels at x = "
                             f"{self.x.tolist()}")
        basis = np.zeros((3 + n, 3 + n))
        basis[:3, :3] = np.eye(3)
        col = 3
        for ax in axles:
            on = np.flatnonzero(self.x == ax)
            left, right = on[np.argmax(self.y[on])], on[np.argmin(self.y[on])]
            basis[3 + left, col] = basis[3 + right, col] = 1.0
            basis[3 + left, col + 1], basis[3 + right, col + 1] = 1.0, -1.0
            col += 2
        return basis

    def response(self, f_hz: np.ndarray, road: np.ndarray) -> np.ndarray:
        """Complex amplitude of every coordinate (rows: z, θ, φ, w_i; columns: frequencies) for road heights
        ``road[i] e^{iωt}`` under wheel i, ``road`` (n,) or (n, len(f_hz)) complex."""
        f_hz = np.atleast_1d(np.asarray(f_hz, dtype=float))
        road = np.broadcast_to(np.asarray(road, dtype=complex).reshape(self.n, -1), (self.n, f_hz.size))
        out = np.empty((self.M.shape[0], f_hz.size), dtype=complex)
        b_k, b_c = self.input_matrices()
        for j, f in enumerate(f_hz):
            w = 2 * np.pi * f
            dyn = self.K - w * w * self.M + 1j * w * self.C
            out[:, j] = np.linalg.solve(dyn, (b_k + 1j * w * b_c) @ road[:, j])
        return out

    def track_inputs(self, f_hz: np.ndarray, speed_mps: float, anti_phase: bool) -> np.ndarray:
        """Road heights under each wheel (n, len(f)) for a unit sine met first by the frontmost wheels at
        ``speed_mps``: each wheel sees it delayed by its distance behind them, the right track (y < 0) with
        the opposite sign if ``anti_phase`` (the roll sweep)."""
        f_hz = np.atleast_1d(np.asarray(f_hz, dtype=float))
        delay = (self.x.max() - self.x) / speed_mps
        sign = np.where((self.y < 0) & anti_phase, -1.0, 1.0)
        return sign[:, None] * np.exp(-2j * np.pi * np.outer(delay, f_hz))
