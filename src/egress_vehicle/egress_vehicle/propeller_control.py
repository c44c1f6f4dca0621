"""Propeller on/off control of the egress paper, section 4.5 (vehicle solver final section, item 4).

A propeller runs at its set speed while the vehicle is slower than the speed
target of the medium it moves in and the disc is below the free surface:

* no wheel-substrate contact (swimming): target = the water speed (5 mph, Table 1);
* contact with the substrate: target = the substrate speed (8 mph, Table 1).

As printed, the section pairs the no-contact case with the land target and
the contact case with the water target; the targets are used here with the
medium they are named for (see errata). A disc counts as below the free
surface when its water fraction (BodyStates.prop_water_fraction) reaches a
threshold; it is applied in both cases, since a disc in air gives no thrust.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

Array = np.ndarray


def propeller_commands(any_contact: bool, speed: float, water_fraction: Array, water_target: float,
                       substrate_target: float, submergence_min: float, rpm: float) -> tuple[Array, Array]:
    """On/off (1.0/0.0) and commanded rev/min for each propeller.

    Args:
        any_contact: True when at least one wheel touches the substrate.
        speed: vehicle speed along the hull's longitudinal axis, m/s.
        water_fraction: water volume fraction over each disc, 0..1.
        water_target, substrate_target: objective speeds in water and on the substrate, m/s.
        submergence_min: water fraction from which a disc counts as below the free surface.
        rpm: rotational speed of a running propeller, rev/min.
    """
    target = substrate_target if any_contact else water_target
    on = (speed < target) & (np.asarray(water_fraction, dtype=float) >= submergence_min)
    return on.astype(float), np.where(on, rpm, 0.0)


@dataclass(frozen=True)
class PropellerControl:
    """The control's targets and set speed (``control.*``, ``propeller.speed_rpm``)."""

    water_target_mps: float
    """Objective speed in water."""
    substrate_target_mps: float
    """Objective speed on the substrate."""
    submergence_min: float
    """Water fraction from which a disc counts as below the free surface."""
    rpm: float
    """Rotational speed of a running propeller, rev/min."""

    @classmethod
    def from_params(cls, p: Mapping[str, Any]) -> PropellerControl:
        """The control of a validated parameter dict."""
        return cls(water_target_mps=p["control.water_speed_mps"], substrate_target_mps=p["control.substrate_speed_mps"],
                   submergence_min=p["control.prop_submergence_min"], rpm=p["propeller.speed_rpm"])

    def commands(self, any_contact: bool, speed: float, water_fraction: Array) -> tuple[Array, Array]:
        """:func:`propeller_commands` with these targets."""
        return propeller_commands(any_contact, speed, water_fraction, self.water_target_mps,
                                  self.substrate_target_mps, self.submergence_min, self.rpm)
