"""Powertrain torque distribution of the egress paper, section 3.6, with the wheel-spin update of 3.5.

Available torque per wheel (section 3.6)::

    T_AP,i = Σ_{j=0}^{3} (C_APF,j / n) v_eq,i^j (R_w - δ_eq),    T_AP = Σ_{i=1}^{n} T_AP,i

(printed with /8 and Σ_{i=0}^{8}, nine terms for eight wheels: see errata). The
polynomial is evaluated with v_eq clipped to its fit range [0, v_max] and
never below zero, so the curve stays the tractive-effort data it was fitted to.

Distribution: the powered wheels are "locked together" and share one spin
rate; torque is applied to each as required (positively or negatively) to
keep them together, the total being the available T_AP. The per-wheel torque
is limited to ``ratio_limit * T_AP`` (the torque distribution ratio limit,
0.375 in Table 1, read as the largest share of the available torque one wheel
may take: three times the equal share of 1/8); a wheel that would need more
gets the limit and spins on its own. A wheel whose spin rate has passed
ω_lim gets no powertrain torque. The target-slip rule has two readings
(``slip_rule``):

* ``"printed"``: as printed, no torque to a wheel whose slip (from the last
  step's spin rate) is below the target i_tar;
* ``"limit"`` (default): the physically sensible reading, the torque is
  withheld when the slip would exceed the target, i.e. the locked wheels' spin
  is capped at the rate where the most restrictive loaded wheel reaches i_tar
  (and at ω_lim); the cap is applied inside the implicit step, so it does not
  chatter. A wheel off the ground has no slip to limit, so it does not set the
  cap (over a crest, the front axle in the air would otherwise hold the loaded
  wheels on the slope at its own target, near zero slip); when no wheel bears
  load (swimming, a hop), every wheel sets it, so the spin stays at the target
  slip for the hull's speed and the wheels land without spinning up to ω_lim.

Each spin equation T_P + T_F - T_T = I_w,r dω/dt is advanced implicitly
(:func:`egress_vehicle.tire.implicit_spin`); a locked group is one equation
with the summed inertia and torques.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from egress_msgs_py.compiled import jit

from .polynomial import horner
from .tire import implicit_spin, implicit_spin_one, target_peripheral_speed

Array = np.ndarray
RULES = ("printed", "limit")
RPM = 2.0 * np.pi / 60.0


@dataclass(frozen=True)
class SpinUpdate:
    """Result of one powertrain step (arrays over wheels)."""

    omega: Array
    """Spin rates at the end of the step, rad/s."""
    torque: Array
    """Powertrain torque T_P on each wheel, N m."""
    available: float
    """Total available torque T_AP, N m."""


@dataclass(frozen=True)
class PowertrainConfig:
    """The section-3.6 powertrain's parameters (``powertrain.*``, ``vehicle.wheel_radius_m``,
    ``vehicle.wheel_spin_inertia_kgm2``, ``tire.slip_speed_floor_mps``), SI.

    Raises:
        ValueError: a slip rule not in :data:`RULES`.
    """

    c_apf: tuple[float, ...]
    """Tractive-effort fit C_APF(v_eq), N/(m/s)^j, c_0 first."""
    apf_max_speed_mps: float
    """v_max, the end of the fit's range."""
    torque_scale: float
    """Factor on the available torque."""
    torque_ratio_limit: float
    """Largest share of the available torque one wheel may take."""
    omega_lim_rpm: float
    """ω_lim, rev/min."""
    target_slip: float
    """i_tar."""
    slip_rule: str
    """Reading of the target-slip rule, one of :data:`RULES`."""
    wheel_radius_m: float
    """R_w."""
    wheel_spin_inertia_kgm2: float
    """I_w,r."""
    slip_speed_floor_mps: float
    """The tyre's slip speed floor v_0."""

    def __post_init__(self) -> None:
        if self.slip_rule not in RULES:
            raise ValueError(f"powertrain.slip_rule {self.slip_rule!r} is not allowed: expected one of {', '.join(RULES)}")

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> PowertrainConfig:
        """The powertrain of a validated parameter dict."""
        return cls(c_apf=tuple(p["powertrain.c_apf"]), apf_max_speed_mps=p["powertrain.apf_max_speed_mps"],
                   torque_scale=p["powertrain.torque_scale"], torque_ratio_limit=p["powertrain.torque_ratio_limit"],
                   omega_lim_rpm=p["powertrain.omega_lim_rpm"], target_slip=p["powertrain.target_slip"],
                   slip_rule=p["powertrain.slip_rule"], wheel_radius_m=p["vehicle.wheel_radius_m"],
                   wheel_spin_inertia_kgm2=p["vehicle.wheel_spin_inertia_kgm2"],
                   slip_speed_floor_mps=p["tire.slip_speed_floor_mps"])


class Powertrain:
    """Section-3.6 powertrain of one vehicle.

    Args:
        config: the powertrain's parameters.
        n_wheels: number of wheels.
        delta_eq: equilibrium tyre deflection δ_eq, m.
    """

    def __init__(self, config: PowertrainConfig, n_wheels: int, delta_eq: float):
        c = config
        self.n = n_wheels
        self.c_apf = np.asarray(c.c_apf, dtype=float)
        self.v_max = c.apf_max_speed_mps
        self.scale = c.torque_scale
        self.ratio_limit = c.torque_ratio_limit
        self.omega_lim = c.omega_lim_rpm * RPM
        self.target_slip = c.target_slip
        self.rule = c.slip_rule
        self.radius = c.wheel_radius_m
        self.inertia = c.wheel_spin_inertia_kgm2
        self.speed_floor = c.slip_speed_floor_mps
        self.rolling_radius = self.radius - delta_eq

    def available_torque(self, v_eq: Array) -> Array:
        """T_AP,i for each wheel's equivalent speed (scaled by ``powertrain.torque_scale``), N m
        (:func:`available_torque`)."""
        return available_torque(np.asarray(v_eq, dtype=float), self.c_apf, self.v_max, self.scale, self.n,
                                self.rolling_radius)

    def target_omega(self, u: Array) -> Array:
        """Spin rate at which each wheel's slip equals i_tar for its hull speed u (section 4.4 item 5)."""
        return target_peripheral_speed(u, self.target_slip, self.speed_floor) / self.radius

    def step(self, omega0: Array, u: Array, slip0: Array, flow_torque: Array, dt: float,
             tractive_torque_of: Callable[[Array], Array], bound: Array, loaded: Array) -> SpinUpdate:
        """Distribute the available torque and advance every wheel's spin by ``dt``.

        Args:
            omega0: spin rates at the start of the step, rad/s.
            u: hull speed along each wheel's substrate tangent, m/s.
            slip0: slip from ``omega0`` (the last step's spin, section 4.5), for the printed rule.
            flow_torque: T_F on each wheel, N m.
            dt: step, s.
            tractive_torque_of: T_T(ω) per wheel, (n,), for an (n,) array of spin rates or one rate for all
                wheels (tyre loads fixed).
            bound: upper bound on |T_T| per wheel, N m.
            loaded: the wheels whose tyre presses on the substrate (they set the ``"limit"`` rule's cap).
        """
        omega0, u = np.asarray(omega0, dtype=float), np.asarray(u, dtype=float)
        n = self.n
        total = float(self.available_torque(omega0 * self.rolling_radius).sum())
        powered = omega0 <= self.omega_lim
        if self.rule == "printed":
            powered &= slip0 >= self.target_slip
        cap = np.inf
        if self.rule == "limit":
            loaded = np.asarray(loaded, dtype=bool)
            cap = min(self.omega_lim, float(self.target_omega(u[loaded] if loaded.any() else u).min()))
        torque = np.zeros(n)
        alone = ~powered  # wheels integrated on their own, with the torque in ``torque``
        omega_group = 0.0
        for _ in range(n + 1):
            group = ~alone
            if not group.any():
                break
            budget = total - float(torque[alone & powered].sum())
            omega_group, t_t = self._solve_group(group, omega0, budget, cap, flow_torque, dt, tractive_torque_of,
                                                 bound)
            need = self.inertia * (omega_group - omega0) / dt - flow_torque + t_t
            over = group & (np.abs(need) > self.ratio_limit * total)
            torque = np.where(group, need, torque)
            if not over.any():
                break
            torque = np.where(over, np.sign(need) * self.ratio_limit * total, torque)
            alone |= over
            capped_sum = float(torque[alone & powered].sum())
            if capped_sum > total:  # more than 1/ratio wheels at the limit: share the total among them
                torque = np.where(alone & powered, torque * total / capped_sum, torque)
        omega = np.full(n, omega_group)
        if alone.any():
            omega_alone = implicit_spin(omega0[alone], dt, np.full(alone.sum(), self.inertia),
                                        torque[alone] + flow_torque[alone],
                                        lambda w: tractive_torque_of(_scatter(omega, alone, w))[alone],
                                        bound[alone])
            omega[alone] = omega_alone
        return SpinUpdate(omega=omega, torque=np.where(powered, torque, 0.0), available=total)

    def _solve_group(self, group: Array, omega0: Array, budget: float, cap: float, flow_torque: Array,
                     dt: float, tractive_torque_of: Callable[[Array], Array], bound: Array) -> tuple[float, Array]:
        """Common spin rate of the locked ``group`` under a total torque <= ``budget`` (>= 0 under a cap),
        and T_T of every wheel at that rate."""
        i_sum = self.inertia * float(np.count_nonzero(group))
        mean0 = float(omega0[group].mean())
        flow = float(flow_torque[group].sum())
        group_bound = float(bound[group].sum())
        member = group.astype(float)
        last: dict[float, Array] = {}  # the latest evaluation; each way out below ends at the rate evaluated last

        def group_torque(w: float) -> float:
            last.clear()
            last[w] = t_t = tractive_torque_of(w)
            return float(t_t @ member)

        def solve(t: float) -> float:
            return implicit_spin_one(mean0, dt, i_sum, t + flow, group_torque, group_bound)

        def with_torque(w: float) -> tuple[float, Array]:
            return w, last[w] if w in last else tractive_torque_of(w)

        omega = solve(budget)
        if omega <= cap:
            return with_torque(omega)
        needed = i_sum * (cap - mean0) / dt - flow + group_torque(cap)
        return with_torque(cap if needed >= 0.0 else solve(0.0))


@jit
def available_torque(v_eq: Array, c_apf: Array, v_max: float, scale: float, n: int, rolling_radius: float) -> Array:
    """T_AP,i = scale · max(Σ_j C_APF,j v^j, 0) / n · (R_w - δ_eq) with v = v_eq clipped to [0, v_max], N m
    (module docstring)."""
    v = np.minimum(np.maximum(v_eq, 0.0), v_max)
    force = np.maximum(horner(v, c_apf), 0.0)
    return scale * force / n * rolling_radius


def _scatter(base: Array, mask: Array, values: Array) -> Array:
    out = base.copy()
    out[mask] = values
    return out
