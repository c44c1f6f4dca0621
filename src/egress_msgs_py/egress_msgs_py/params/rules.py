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

from ..ramp_profile import RampProfile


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
        RampProfile.from_params(values).check_transition(values["substrate.transition_m"])
    except ValueError as exc:
        return str(exc)
    return None


RULES = (
    Rule(WHEEL_ARRAYS, "one entry per wheel in each: the three lists have the same length", _wheel_arrays),
    Rule(("substrate.angle_deg", "substrate.foot_x_m", "substrate.foot_z_m", "substrate.height_m",
          "substrate.transition_m"),
         "with a slope (angle > 0) its run in x, height_m / tan(angle_deg), exceeds half of transition_m, so the "
         "contact's rounding of the inflection point ends on the slope", _ramp_transition),
)
