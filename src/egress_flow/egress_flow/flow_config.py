"""The flow solver's settings: the mapping from the ``flow.*`` parameters of
``egress_msgs_py.params.flow`` to the frozen :class:`FlowConfig` the solver takes, and its checks."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from egress_msgs_py.errors import ConfigError
from egress_msgs_py.params.rules import damping_zones_violation, ramp_plate_violation, water_level_violation

from .fluids import Fluids
from .momentum import SCHEMES
from .turbulence import MODELS


@dataclass(frozen=True)
class RampSpec:
    """The ramp plate: top surface from (foot_x, foot_z) up at angle_deg to height H above foot_z, then flat."""

    foot_x: float
    foot_z: float
    angle_deg: float
    height: float
    thickness: float


@dataclass(frozen=True)
class FlowConfig:
    """Settings of the flow solver (SI).  Defaults are those of ``egress_msgs_py.params.flow``."""

    length: float = 40.0
    height: float = 8.0
    cells_x: int = 160
    cells_z: int = 32
    water_level: float = 5.0
    front: str = "outlet"
    cfl: float = 0.45
    fluids: Fluids = field(default_factory=Fluids)
    turbulence: str = "smagorinsky"
    c_s: float = 0.1
    advection: str = "tvd"
    surface_tension: bool = True
    ramp: RampSpec | None = None
    advance_ahead: float = 1.0
    advance_height: float = 1.0
    effective_wake: bool = True
    disc_in_flow: bool = True
    sample_offset_cells: float = 2.0
    max_substeps: int = 200
    damping_zones: tuple[float, float] = (0.0, 0.0)
    damping_rate: float = 0.0

    def __post_init__(self) -> None:
        def bad(name: str, value: Any, allowed: str) -> ConfigError:
            return ConfigError(f"flow parameter {name} = {value!r} is not allowed: expected {allowed}")

        for name in ("length", "height"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise bad(name, v, "a finite number > 0 (m)")
        for name in ("cells_x", "cells_z"):
            v = getattr(self, name)
            if not (isinstance(v, int) and v >= 3):
                raise bad(name, v, "an integer >= 3")
        message = water_level_violation(self.water_level, self.height)
        if message:
            raise ConfigError(message)
        if self.front not in ("outlet", "wall"):
            raise bad("front", self.front, "'outlet' or 'wall'")
        if not 0.0 < self.cfl <= 0.5:
            raise bad("cfl", self.cfl, "in (0, 0.5] (split geometric VOF is bounded up to 0.5)")
        if self.turbulence not in MODELS:
            raise bad("turbulence", self.turbulence, "one of " + ", ".join(MODELS))
        if self.advection not in SCHEMES:
            raise bad("advection", self.advection, "one of " + ", ".join(SCHEMES))
        if not 0.0 <= self.c_s <= 0.5:
            raise bad("c_s", self.c_s, "in [0, 0.5]")
        if self.ramp is not None:
            message = ramp_plate_violation(self.ramp.thickness, self.length, self.cells_x, self.height, self.cells_z)
            if message:
                raise ConfigError(message)
        message = damping_zones_violation(self.damping_zones, self.length)
        if message:
            raise ConfigError(message)
        if not (math.isfinite(self.damping_rate) and self.damping_rate >= 0):
            raise bad("damping_rate", self.damping_rate, "a finite number >= 0 (1/s)")
        for name in ("advance_ahead", "advance_height", "sample_offset_cells"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise bad(name, v, "a finite number > 0")

    @classmethod
    def from_params(cls, values: Mapping[str, Any], ramp: tuple[float, float, float, float] | None = None) -> FlowConfig:
        """Build from flat parameter values (``flow.*`` of ``egress_msgs_py.params.flow``, ``sim.gravity_mps2``).

        Args:
            values: the validated parameter values.
            ramp: (foot_x, foot_z, angle_deg, height) of the ramp in the flow domain, or None for open water;
                its plate thickness is ``flow.ramp.thickness``.
        """
        v = values
        fluids = Fluids(
            rho_water=v["flow.water.density"],
            mu_water=v["flow.water.viscosity"],
            rho_air=v["flow.air.density"],
            mu_air=v["flow.air.viscosity"],
            sigma=v["flow.surface_tension"],
            gravity=v["sim.gravity_mps2"],
        )
        return cls(
            length=v["flow.domain.length"],
            height=v["flow.domain.height"],
            cells_x=v["flow.grid.cells_x"],
            cells_z=v["flow.grid.cells_z"],
            water_level=v["flow.water_level"],
            front=v["flow.front_boundary"],
            cfl=v["flow.cfl"],
            fluids=fluids,
            turbulence=v["flow.turbulence.model"],
            c_s=v["flow.turbulence.c_s"],
            advection=v["flow.momentum.advection"],
            surface_tension=v["flow.surface_tension"] > 0.0,
            ramp=None if ramp is None else RampSpec(*ramp, thickness=v["flow.ramp.thickness"]),
            advance_ahead=v["flow.disc.advance_ahead"],
            advance_height=v["flow.disc.advance_height"],
            effective_wake=v["flow.disc.wake"] == "effective",
            disc_in_flow=v["flow.disc.in_flow"],
            sample_offset_cells=v["flow.body.sample_offset_cells"],
            max_substeps=v["flow.max_substeps"],
            damping_zones=(v["flow.damping.zone_aft"], v["flow.damping.zone_front"]),
            damping_rate=v["flow.damping.rate"],
        )

