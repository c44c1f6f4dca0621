"""Outcome evaluators: what a scenario reports in summary.json's ``outcome`` (pure Python, no ROS).

An evaluator sees the decoded payloads (body states, vehicle telemetry, step-done statistics) of
every step and says when the outcome is decided (the run may then stop early). Each takes typed
arguments; its ``from_params`` builds it from the validated parameters (:func:`make`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from egress_msgs_py import telemetry as tm
from egress_msgs_py.errors import ConfigError
from egress_msgs_py.frames import pitch_of, quat_to_matrix
from egress_msgs_py.payloads import BodyStates, Channels

if TYPE_CHECKING:
    from egress_vehicle.substrate import Substrate


def keel_depth(water_z: float, keel_z: float, z_cg: np.ndarray, pitch: np.ndarray) -> np.ndarray:
    """Draft: depth of the keel below the still-water line at the CG's station, m.

    ``water_z - (z_cg + keel_z cos(pitch))``, with ``keel_z`` the keel's hull-frame z (negative) and
    pitch positive bow down (docs/architecture.md, "Frames and units").
    """
    return water_z - (np.asarray(z_cg) + keel_z * np.cos(pitch))


class Outcome:
    """Base: decides nothing, reports nothing."""

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> Outcome:
        """The evaluator for validated parameters."""
        return cls()

    def update(self, t_s: float, states: BodyStates, tel: Channels, done: Channels) -> bool:
        """Take step data (body states, vehicle telemetry, step-done statistics); True once decided."""
        return False

    def result(self) -> dict[str, Any]:
        return {}

    def phase(self) -> str:
        """What the vehicle is doing now, for the progress line of ``egress run``; "" when the evaluator cannot tell."""
        return ""


class DropTest(Outcome):
    """Drop test: decided when every body has been at rest for ``outcome.settle_time_s``.

    Reports the static wheel loads (tyre normal forces) with their sum against m g,
    and the tyre and suspension deflections at rest.

    Args:
        speed_limit_mps: the speed below which every body counts as at rest, m/s.
        hold_s: how long they must stay at rest, s.
        weight_N: the vehicle's weight m g, N.
    """

    def __init__(self, speed_limit_mps: float, hold_s: float, weight_N: float):
        self.speed_limit = speed_limit_mps
        self.hold = hold_s
        self.weight = weight_N
        self.rest_since: float | None = None
        self.last: tuple[float, BodyStates, Channels] | None = None
        self.max_speed = np.inf

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> DropTest:
        """``outcome.settle_*``; the weight of the hull and its ``vehicle.wheel_x_m`` wheels."""
        n = len(params["vehicle.wheel_x_m"])
        weight = params["sim.gravity_mps2"] * (params["vehicle.hull_mass_kg"] + n * params["vehicle.wheel_mass_kg"])
        return cls(params["outcome.settle_speed_mps"], params["outcome.settle_time_s"], weight)

    def update(self, t_s: float, states: BodyStates, tel: Channels, done: Channels) -> bool:
        speeds = [np.linalg.norm(states.hull_velocity), *np.linalg.norm(states.wheel_velocity, axis=1)]
        self.max_speed = float(max(speeds))
        self.last = (t_s, states, tel)
        if self.max_speed < self.speed_limit:
            self.rest_since = t_s if self.rest_since is None else self.rest_since
        else:
            self.rest_since = None
        return self.rest_since is not None and t_s - self.rest_since >= self.hold

    def result(self) -> dict[str, Any]:
        if self.last is None:
            return {"settled": False}
        t_s, states, tel = self.last
        loads = tel.values[tm.NORMAL_FORCE]
        settled = self.rest_since is not None and t_s - self.rest_since >= self.hold
        return {
            "settled": bool(settled),
            "settled_at_s": None if self.rest_since is None else round(self.rest_since, 9),
            "max_body_speed_mps": self.max_speed,
            "weight_N": self.weight,
            "wheel_loads_N": loads.tolist(),
            "wheel_load_sum_N": float(loads.sum()),
            "load_sum_error": float(loads.sum() / self.weight - 1.0),
            "tire_deflection_m": tel.values[tm.TIRE_DEFLECTION].tolist(),
            "suspension_stroke_m": tel.values[tm.SUSPENSION_STROKE].tolist(),
            "hull_position_m": states.hull_position.tolist(),
        }


class RampClimb(Outcome):
    """Ramp climb (egress paper section 5): climbed, or how far up before sliding back, and when each
    phase of the egress began.

    ``climbed`` is decided when every wheel centre has passed the inflection point with the hull
    still moving forward; the climb has failed once a tyre has borne on the ramp, the front axle is
    past the ramp foot and the hull slides back faster than ``outcome.slide_back_speed_mps``.
    ``max_extent_m`` is the furthest distance of the front axle past the ramp foot measured along the
    ramp surface. Speeds are the hull CG's forward (world x) velocity.

    The phases, each reported as the first time it is reached (None if never):

    * ``wheel_contact_at_s``: a tyre first bears on the ramp plate (tyre normal force > 0 with the
      plate overlapping the wheel; the ground before the foot does not count);
    * ``propellers_off_at_s``: from then on, the first step with every propeller off; None when the
      propellers never ran (a dry run);
    * ``all_wheels_on_ramp_at_s``: by then every tyre has borne on the plate (the last wheel's first
      plate contact, so a wheel hopping off again later does not undo it);
    * ``front_wheels_past_inflection_at_s``: the front wheel centres (the wheels at the largest
      ``vehicle.wheel_x_m``) past the inflection point;
    * ``paper_criterion_at_s``: the paper's criterion (Fig. 12): front wheels past the inflection point
      with a forward speed of at least ``outcome.significant_speed_mps``;
    * ``all_wheels_past_inflection_at_s``: the stricter criterion, the ``climbed`` decision;
    * ``out_of_water_at_s``: after the vehicle was in the water, the first step with every wheel's
      circle above the free surface outside the hull (centre z - R_w >= the wheel's
      ``wheel_free_surface_z``: submerged fraction zero) and the hull profile's lowest point above the
      free surface at its x (interpolated between the wheel stations, held beyond them); None for a
      run never in the water (NaN free surface: no water).

    :meth:`phase` names the latest of them: "swimming" (in the water) or "approaching" before the
    first contact, then "wheels bearing", "climbing", "past inflection", "out of the water", and once
    decided "climbed" or "sliding back".

    Args:
        ramp: the ramp, the vehicle's contact with it (``egress_vehicle.substrate``).
        hull_polygon: the hull's side profile, hull-frame (x, z) vertices, m (``HullShape.polygon``).
        wheel_x_m: hull-frame x of each wheel centre, m.
        wheel_radius_m: R_w, m.
        slide_back_mps: the backward speed at which a climb has failed, m/s.
        significant_mps: the paper criterion's forward speed, m/s.
    """

    def __init__(self, ramp: Substrate, hull_polygon: np.ndarray, wheel_x_m: Sequence[float], wheel_radius_m: float,
                 slide_back_mps: float, significant_mps: float):
        self.ramp = ramp
        self.slide_back = slide_back_mps
        self.significant = significant_mps
        self.radius = wheel_radius_m
        wheel_x = np.asarray(wheel_x_m, dtype=float)
        self.n = wheel_x.size
        self.front = wheel_x == wheel_x.max()
        self.hull_profile = np.column_stack([hull_polygon[:, 0], np.zeros(len(hull_polygon)), hull_polygon[:, 1]])
        self.climbed: bool | None = None
        self.t_s = 0.0
        self.max_extent = -np.inf
        self.max_extent_at: float | None = None
        self.speed_at_max_extent: float | None = None
        self.min_speed = np.inf
        self.peak_slip = 0.0
        self.first_on_ramp = np.full(self.n, np.nan)
        self.at: dict[str, float | None] = dict.fromkeys(
            ("wheel_contact", "propellers_off", "all_wheels_on_ramp", "front_wheels_past_inflection",
             "paper_criterion", "all_wheels_past_inflection", "out_of_water"))
        self.props_ran = False
        self.was_in_water = False
        self._phase = "approaching"

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> RampClimb:
        """``substrate.*``, ``hull.*``, the wheels' x and radius, ``outcome.slide_back_speed_mps`` and
        ``outcome.significant_speed_mps``."""
        from egress_flow.hull_geometry import HullShape
        from egress_vehicle.substrate import Substrate

        return cls(Substrate.from_params(params), HullShape.from_params(params).polygon(), params["vehicle.wheel_x_m"],
                   params["vehicle.wheel_radius_m"], params["outcome.slide_back_speed_mps"],
                   params["outcome.significant_speed_mps"])

    def phase(self) -> str:
        """The phase the climb is in (the class docstring lists them)."""
        return self._phase

    def _reach(self, name: str, t_s: float, phase: str | None = None) -> None:
        if self.at[name] is None:
            self.at[name] = t_s
            if phase:
                self._phase = phase

    def in_water(self, states: BodyStates) -> bool | None:
        """Whether a wheel's circle or the hull profile reaches below the free surface outside the hull;
        None without water (no finite ``wheel_free_surface_z``)."""
        surface = np.asarray(states.wheel_free_surface_z, dtype=float)
        wet = np.isfinite(surface)
        if surface.size != self.n or not wet.any():
            return None
        wheels = states.wheel_position[wet]
        if np.any(wheels[:, 2] - self.radius < surface[wet]):
            return True
        hull = states.hull_position + self.hull_profile @ quat_to_matrix(states.hull_quaternion).T
        low = hull[np.argmin(hull[:, 2])]
        order = np.argsort(wheels[:, 0])
        return bool(low[2] < np.interp(low[0], wheels[order, 0], surface[wet][order]))

    def update(self, t_s: float, states: BodyStates, tel: Channels, done: Channels) -> bool:
        self.t_s = t_s
        wheel_x = states.wheel_position[:, 0]
        front_x = float(wheel_x.max())
        speed = float(states.hull_velocity[0])
        extent = self.ramp.distance_along(front_x)
        if extent > self.max_extent:
            self.max_extent, self.max_extent_at, self.speed_at_max_extent = extent, t_s, speed
        self.min_speed = min(self.min_speed, speed)
        slip = tel.values.get(tm.SLIP)
        bearing = tel.values[tm.NORMAL_FORCE] > 0.0  # an airborne wheel's slip drives nothing
        if slip is not None and bearing.any():
            self.peak_slip = max(self.peak_slip, float(np.abs(slip[bearing]).max()))
        self._phases(t_s, states, tel, speed)
        if (wheel_x > self.ramp.inflection_x).all() and speed > 0.0:
            self.climbed = True
            self._reach("all_wheels_past_inflection", t_s)
        elif self.at["wheel_contact"] is not None and front_x > self.ramp.foot_x and speed < -self.slide_back:
            self.climbed = False
        if self.climbed is not None:
            self._phase = "climbed" if self.climbed else "sliding back"
        return self.climbed is not None

    def _phases(self, t_s: float, states: BodyStates, tel: Channels, speed: float) -> None:
        """Record the phases reached at this step (the class docstring defines them)."""
        wet = self.in_water(states)
        if wet:
            self.was_in_water = True
        elif wet is False and self.was_in_water:
            self._reach("out_of_water", t_s, "out of the water")
        bearing = np.flatnonzero(np.isnan(self.first_on_ramp) & (tel.values[tm.NORMAL_FORCE] > 0.0))
        if bearing.size:   # wheels not yet on the plate that bear on something: on the plate?
            on_plate = bearing[self.ramp.plate_overlap(states.wheel_position[bearing], self.radius) > 0.0]
            if on_plate.size:
                self.first_on_ramp[on_plate] = t_s
                self._reach("wheel_contact", t_s, "wheels bearing")
                if not np.isnan(self.first_on_ramp).any():
                    self._reach("all_wheels_on_ramp", t_s, "climbing")
        if self.at["wheel_contact"] is None:
            self._phase = "swimming" if wet else "approaching"
        props_on = np.asarray(tel.values.get(tm.PROP_ON, ()), dtype=float) > 0.0   # none: a model without propellers
        self.props_ran = self.props_ran or bool(props_on.any())
        if self.props_ran and self.at["wheel_contact"] is not None and not props_on.any():
            self._reach("propellers_off", t_s)
        if (states.wheel_position[self.front, 0] > self.ramp.inflection_x).all():
            self._reach("front_wheels_past_inflection", t_s, "past inflection")
            if speed >= self.significant:
                self._reach("paper_criterion", t_s)

    def result(self) -> dict[str, Any]:
        return {
            "climbed": bool(self.climbed),
            "decided": self.climbed is not None,
            "max_extent_m": float(self.max_extent),
            "time_s": round(self.t_s, 9),
            "min_speed_mps": float(self.min_speed),
            "peak_wheel_slip": self.peak_slip,
            "ramp_angle_deg": float(np.degrees(self.ramp.angle_rad)),
            "slope_length_m": float(self.ramp.slope_length),
            "phase": self._phase,
            **{f"{name}_at_s": None if t is None else round(t, 9) for name, t in self.at.items()},
            "max_extent_at_s": None if self.max_extent_at is None else round(self.max_extent_at, 9),
            "speed_at_max_extent_mps": self.speed_at_max_extent,
            "was_in_water": self.was_in_water,
        }


class Swim(Outcome):
    """Swimming: draft, trim, mean speed and mean thrust over the last ``outcome.average_s`` seconds.

    With a ramp ahead (``substrate.angle_deg`` > 0) the outcome is decided when the front wheels
    bear on it (first tyre normal force on a front wheel), the start of an egress.

    Args:
        water_z_m: world z of the still-water line, m.
        keel_z_m: hull-frame z of the keel (negative), m.
        average_s: the averaging window, s.
        ramp_ahead: whether a ramp lies ahead.
        wheel_x_m: hull-frame x of each wheel centre, m.
    """

    def __init__(self, water_z_m: float, keel_z_m: float, average_s: float, ramp_ahead: bool,
                 wheel_x_m: Sequence[float]):
        self.water_z = water_z_m
        self.keel_z = keel_z_m
        self.window = average_s
        self.ramp_ahead = ramp_ahead
        front = np.max(wheel_x_m)
        self.front = np.isclose(wheel_x_m, front)
        self.samples: list[tuple[float, float, float, float, float]] = []
        self.contact_at: float | None = None

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> Swim:
        """The still-water line (``flow.domain.z0_m`` + ``flow.water_level``), the keel of ``hull.*``,
        ``outcome.average_s``, a ramp ahead when ``substrate.angle_deg`` > 0, the wheels' x."""
        from egress_flow.hull_geometry import HullShape

        return cls(params["flow.domain.z0_m"] + params["flow.water_level"], HullShape.from_params(params).keel_z,
                   params["outcome.average_s"], params["substrate.angle_deg"] > 0.0, params["vehicle.wheel_x_m"])

    def update(self, t_s: float, states: BodyStates, tel: Channels, done: Channels) -> bool:
        pitch = float(pitch_of(states.hull_quaternion))
        draft = float(keel_depth(self.water_z, self.keel_z, states.hull_position[2], pitch))
        thrust = float(np.linalg.norm(done.values[tm.THRUST_FORCE])) if tm.THRUST_FORCE in done.values else 0.0
        self.samples.append((t_s, float(states.hull_velocity[0]), draft, pitch, thrust))
        if self.ramp_ahead and np.any(tel.values[tm.NORMAL_FORCE][self.front] > 0.0):
            self.contact_at = t_s
            return True
        return False

    def result(self) -> dict[str, Any]:
        if not self.samples:
            return {}
        data = np.array(self.samples)
        last = data[data[:, 0] >= data[-1, 0] - self.window]
        return {
            "draft_m": float(np.mean(last[:, 2])),
            "trim_deg": float(np.degrees(np.mean(last[:, 3]))),
            "trim_sign": "positive bow down",
            "mean_speed_mps": float(np.mean(last[:, 1])),
            "mean_thrust_N": float(np.mean(last[:, 4])),
            "averaged_over_s": float(last[-1, 0] - last[0, 0]),
            "max_speed_mps": float(np.max(data[:, 1])),
            "front_wheels_on_ramp_at_s": self.contact_at,
            "time_s": float(data[-1, 0]),
        }


EVALUATORS: dict[str, type[Outcome]] = {"none": Outcome, "drop_test": DropTest, "ramp_climb": RampClimb, "swim": Swim}


def make(params: Mapping[str, Any]) -> Outcome:
    """The evaluator ``outcome.kind`` names."""
    from .handling_outcome import HandlingManoeuvre  # here: they subclass Outcome of this module
    from .ride_outcome import RideResponse

    evaluators = {**EVALUATORS, "handling": HandlingManoeuvre, "ride": RideResponse}
    kind = params["outcome.kind"]
    if kind not in evaluators:
        raise ConfigError(f"outcome.kind '{kind}' has no evaluator yet; available: {', '.join(evaluators)}")
    return evaluators[kind].from_params(params)

