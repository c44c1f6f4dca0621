"""Rules that span several parameters, each declared once here.

:meth:`~egress_msgs_py.params.Schema.validate` applies them to a whole scenario (``egress run``, a node's
``--params-file``), and every node applies them to the values it has declared (``ros_node.ContractNode``:
``-p`` assignments and in-process runs), so both refuse the same input with the same line. A rule applies
where all of its parameters are present.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..ramp_profile import RampProfile, ramp_fields
from ..road_profile import road_violation


@dataclass(frozen=True)
class Rule:
    """A condition on several parameters.

    Attributes:
        names: the parameters it reads.
        description: what it requires, one line (docs/parameters.md).
        violation: the one-line message for values that break it, or None when they satisfy it.
    """

    names: tuple[str, ...]
    description: str
    violation: Callable[[Mapping[str, Any]], str | None]


WHEEL_ARRAYS = ("vehicle.wheel_x_m", "vehicle.wheel_y_m", "vehicle.wheel_z_m")


def _wheel_arrays(values: Mapping[str, Any]) -> str | None:
    lengths = [len(values[name]) for name in WHEEL_ARRAYS]
    if len(set(lengths)) == 1:
        return None
    return (f"{', '.join(WHEEL_ARRAYS[:-1])} and {WHEEL_ARRAYS[-1]} have {', '.join(map(str, lengths[:-1]))} and "
            f"{lengths[-1]} entries: expected the same length, one entry per wheel")


def _ramp_transition(values: Mapping[str, Any]) -> str | None:
    try:
        RampProfile(**ramp_fields(values)).check_transition(values["substrate.transition_m"])
    except ValueError as exc:
        return str(exc)
    return None


# Conditions of the flow domain and grid: plain functions of the values, so that the flow's own configs
# (egress_flow.flow_config.FlowConfig, egress_flow.field_sampling.block_counts), which tests and the
# validation cases build directly, refuse with the same test and the same line as the schema.

PLATE_CELLS = 1.5
"""Thinnest ramp plate, in cells: the penalised plate (a half-cell band each side) must leave at least half
a cell of solid between the water above and below it, or water leaks through."""


def ramp_plate_violation(thickness: float, length: float, cells_x: int, height: float, cells_z: int) -> str | None:
    """The ramp plate is at least :data:`PLATE_CELLS` of the coarser cell size thick."""
    h = max(length / cells_x, height / cells_z)
    if thickness >= PLATE_CELLS * h:
        return None
    return (f"flow.ramp.thickness {thickness!r} m is not allowed: expected >= {PLATE_CELLS:g} cells "
            f"({PLATE_CELLS * h:.3f} m on this grid) so the penalised plate blocks the flow")


def water_level_violation(level: float, height: float) -> str | None:
    """The still water lies inside the domain: 0 < level <= height above its bottom."""
    if 0.0 < level <= height:
        return None
    return f"flow.water_level {level!r} m is not allowed: expected in (0, {height:g}] m (height above the domain bottom)"


def damping_zones_violation(zones: tuple[float, ...], length: float) -> str | None:
    """Two wave-absorbing zones (aft, front), each no wider than half the domain."""
    if len(zones) == 2 and all(0.0 <= z <= 0.5 * length for z in zones):
        return None
    return (f"flow.damping.zone_aft and zone_front {tuple(zones)!r} m are not allowed: expected two widths in "
            f"[0, {0.5 * length:g}] m (half the domain length)")


def downsample_violation(factor: int, cells_x: int, cells_z: int) -> str | None:
    """The telemetry's down-sampling leaves at least two blocks per axis of the grid."""
    top = min(cells_x, cells_z) // 2
    if isinstance(factor, int) and 1 <= factor <= top:
        return None
    return (f"flow.telemetry_downsample: down-sampling factor {factor!r} is not allowed: expected an integer in "
            f"[1, {top}] for a grid of {cells_x} x {cells_z} cells")


ROAD = ("substrate.road.kind", "substrate.road.tracks", "substrate.road.start_x_m", "substrate.road.length_m",
        "substrate.road.taper_m", "substrate.road.bump_length_m", "substrate.road.bump_height_m",
        "substrate.road.amplitude_m", "substrate.road.wavelength_m", "substrate.road.sweep_start_hz",
        "substrate.road.sweep_end_hz", "substrate.road.iso_class", "substrate.road.iso_n_min_cpm",
        "substrate.road.iso_n_max_cpm", "substrate.road.iso_components", "substrate.road.seed")


def _road_ground(values: Mapping[str, Any]) -> str | None:
    if values["substrate.road.kind"] == "flat":
        return None
    if values["substrate.angle_deg"] == 0.0 and values["substrate.ground_before_foot"] and not values["flow.enabled"]:
        return None
    return (f"substrate.road.kind {values['substrate.road.kind']!r} is not allowed with substrate.angle_deg "
            f"{values['substrate.angle_deg']:g}, ground_before_foot {values['substrate.ground_before_foot']} and "
            f"flow.enabled {values['flow.enabled']}: expected a road on dry flat ground (angle 0, ground before the "
            "foot, water off)")


def _water_and_ramp(values: Mapping[str, Any]) -> bool:
    """The water is on and the substrate is a ramp, so the flow holds the ramp plate."""
    return values["flow.enabled"] and values["substrate.angle_deg"] > 0.0


def _ramp_plate(values: Mapping[str, Any]) -> str | None:
    if not _water_and_ramp(values):
        return None
    return ramp_plate_violation(values["flow.ramp.thickness"], values["flow.domain.length"],
                                values["flow.grid.cells_x"], values["flow.domain.height"], values["flow.grid.cells_z"])


def _ramp_in_domain(values: Mapping[str, Any]) -> str | None:
    if not _water_and_ramp(values):
        return None
    end = values["flow.domain.x0_m"] + values["flow.domain.length"]
    x_infl = RampProfile(**ramp_fields(values)).inflection_x
    if end > x_infl:
        return None
    return (f"flow.domain.x0_m + flow.domain.length = {end:g} m is not allowed with the ramp's inflection point at "
            f"x = {x_infl:g} m: expected the flow domain to reach past it (the plate's top runs on to the front)")


def _handling_model(values: Mapping[str, Any]) -> str | None:
    if not values["handling.enabled"] or (values["vehicle.model"] == "linear"
                                          and len(set(values["vehicle.wheel_x_m"])) >= 2):
        return None
    return (f"handling.enabled true is not allowed with vehicle.model {values['vehicle.model']!r} and wheels at "
            f"x = {sorted(set(values['vehicle.wheel_x_m']))} m: expected vehicle.model 'linear' and at least two "
            "axles (the front one steers)")


def _handling_outcome(values: Mapping[str, Any]) -> str | None:
    if values["outcome.kind"] != "handling" or values["handling.enabled"]:
        return None
    return "outcome.kind 'handling' needs handling.enabled true (the steering, tyre forces and driver it reports on)"


STATIC_START = ("init.static", "vehicle.model", "flow.enabled", "linear.suspension_k_Npm", "linear.horizontal_k_Npm",
                "init.hull_position_m", "vehicle.wheel_x_m",
                "vehicle.wheel_y_m", "vehicle.wheel_radius_m", "substrate.angle_deg", "substrate.foot_x_m",
                "substrate.foot_z_m", "substrate.height_m", *ROAD)


def _static_start(values: Mapping[str, Any]) -> str | None:
    if not values["init.static"]:
        return None
    if values["vehicle.model"] != "linear" or values["flow.enabled"]:
        return (f"init.static true is not allowed with vehicle.model {values['vehicle.model']!r} and flow.enabled "
                f"{values['flow.enabled']}: expected vehicle.model 'linear' and flow.enabled false (the static "
                "equilibrium is the linear model's springs and tyres on dry ground)")
    n, k_s, k_h = len(values["vehicle.wheel_x_m"]), values["linear.suspension_k_Npm"], values["linear.horizontal_k_Npm"]
    if n == 0 or k_s <= 0.0 or k_h <= 0.0:
        return (f"init.static true is not allowed with {n} wheels, linear.suspension_k_Npm {k_s:g} and "
                f"linear.horizontal_k_Npm {k_h:g}: expected wheels and both spring rates > 0 (the springs hold the "
                "wheels at rest)")
    x0, y0, _ = values["init.hull_position_m"]
    radius = values["vehicle.wheel_radius_m"]
    x = x0 + np.asarray(values["vehicle.wheel_x_m"], dtype=float)[:, None] + np.array([-radius, 0.0, radius])
    y = y0 + np.asarray(values["vehicle.wheel_y_m"], dtype=float)[:, None] + np.zeros(3)
    ground = RampProfile.from_params(values).surface_z(x, y) - values["substrate.foot_z_m"]
    if np.all(ground == 0.0):
        return None
    return (f"init.static true is not allowed with the ground under the wheels at the start {np.max(np.abs(ground)):.3g} m "
            "off level: expected the wheels (within vehicle.wheel_radius_m of their centres' x at init.hull_position_m) "
            "on the level ground before any ramp or road profile")


RULES = (
    Rule(WHEEL_ARRAYS, "one entry per wheel in each: the three lists have the same length", _wheel_arrays),
    Rule(("substrate.angle_deg", "substrate.foot_x_m", "substrate.foot_z_m", "substrate.height_m",
          "substrate.transition_m"),
         "with a slope (angle > 0) its run in x, height_m / tan(angle_deg), exceeds half of transition_m, so the "
         "contact's rounding of the inflection point ends on the slope", _ramp_transition),
    Rule(("substrate.road.kind", "substrate.angle_deg", "substrate.ground_before_foot", "flow.enabled"),
         "a road profile lies on dry flat ground: angle_deg 0, ground_before_foot true, flow.enabled false",
         _road_ground),
    Rule((*ROAD, "init.speed_mps", "vehicle.wheel_radius_m"),
         "the road profile can be built (a sweep with init.speed_mps > 0 and sweep_start_hz < sweep_end_hz, a "
         "stretch of at least twice taper_m, an ISO 8608 band iso_n_min_cpm < iso_n_max_cpm and a length within "
         "its period iso_components / (iso_n_max_cpm - iso_n_min_cpm)), and its sharpest hollow has a radius of "
         "curvature of at least vehicle.wheel_radius_m", road_violation),
    Rule(("flow.enabled", "substrate.angle_deg", "flow.ramp.thickness", "flow.domain.length", "flow.grid.cells_x",
          "flow.domain.height", "flow.grid.cells_z"),
         f"with the water on and a ramp, the ramp plate is at least {PLATE_CELLS:g} cells thick (the coarser of "
         "length / cells_x and height / cells_z)", _ramp_plate),
    Rule(("flow.enabled", "substrate.angle_deg", "substrate.foot_x_m", "substrate.foot_z_m", "substrate.height_m",
          "flow.domain.x0_m", "flow.domain.length"),
         "with the water on and a ramp, the flow domain reaches past the ramp's inflection point: "
         "x0_m + length > foot_x_m + height_m / tan(angle_deg)", _ramp_in_domain),
    Rule(("flow.water_level", "flow.domain.height"), "the still water lies inside the flow domain: "
         "0 < water_level <= domain.height",
         lambda v: water_level_violation(v["flow.water_level"], v["flow.domain.height"])),
    Rule(("flow.damping.zone_aft", "flow.damping.zone_front", "flow.domain.length"),
         "each wave-absorbing zone is at most half the domain length",
         lambda v: damping_zones_violation((v["flow.damping.zone_aft"], v["flow.damping.zone_front"]),
                                           v["flow.domain.length"])),
    Rule(("flow.telemetry_downsample", "flow.grid.cells_x", "flow.grid.cells_z"),
         "the flow telemetry's down-sampling factor leaves at least two blocks per axis: at most half the "
         "smaller cell count",
         lambda v: downsample_violation(v["flow.telemetry_downsample"], v["flow.grid.cells_x"],
                                        v["flow.grid.cells_z"])),
    Rule(("handling.enabled", "vehicle.model", "vehicle.wheel_x_m"),
         "the handling (steering, lateral tyre forces, driver) runs on the linear model with at least two axles",
         _handling_model),
    Rule(("outcome.kind", "handling.enabled"), "the handling outcome needs handling.enabled", _handling_outcome),
    Rule(STATIC_START, "init.static starts the linear model (flow.enabled false), its suspension and carrier springs "
         "stiff (> 0), with every wheel on level ground, within wheel_radius_m of its centre's x, before any ramp or "
         "road profile", _static_start),
)
