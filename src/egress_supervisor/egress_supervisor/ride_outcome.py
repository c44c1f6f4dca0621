"""The ``ride`` outcome: how the body and the tyres responded to the road, over the whole run.

For the ride paper's road tests (a bump, the bounce and roll sweeps, a random road), measured from the
attitude and height the run starts at, so the static pitch of the unequal axle loads is left out:

* the peak heave (CG height less its start) up and down, the peak roll and pitch excursions;
* the vertical acceleration of the CG, differenced between steps of the body states: its RMS and its
  peak (ISO 2631-1 weights it for comfort; the unweighted RMS is reported here, the input to any
  weighting);
* per wheel: the least and the greatest tyre normal force and the dynamic load coefficient, the standard
  deviation of the normal force over its mean (Cole 1990, the usual road-holding measure: 1 means the
  tyre load swings by its own static value), and for how long the tyre was off the ground.

It decides nothing: a road test runs for its ``run.duration_s``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from egress_msgs_py import telemetry as tm
from egress_msgs_py.frames import roll_pitch_yaw
from egress_msgs_py.payloads import BodyStates, Channels

from .outcome import Outcome


class RideResponse(Outcome):
    """The ``ride`` outcome (module docstring)."""

    def __init__(self) -> None:
        self.start: tuple[float, np.ndarray] | None = None
        self.t: list[float] = []
        self.heave: list[float] = []
        self.attitude: list[np.ndarray] = []
        self.vertical_speed: list[float] = []
        self.loads: list[np.ndarray] = []

    def update(self, t_s: float, states: BodyStates, tel: Channels, done: Channels) -> bool:
        rpy = roll_pitch_yaw(states.hull_quaternion)
        if self.start is None:
            self.start = (float(states.hull_position[2]), rpy[:2].copy())
        z0, att0 = self.start
        self.t.append(t_s)
        self.heave.append(float(states.hull_position[2]) - z0)
        self.attitude.append(rpy[:2] - att0)
        self.vertical_speed.append(float(states.hull_velocity[2]))
        self.loads.append(np.asarray(tel.values[tm.NORMAL_FORCE], dtype=float))
        return False

    def result(self) -> dict[str, Any]:
        if len(self.t) < 3:
            return {}
        t = np.asarray(self.t)
        heave, att = np.asarray(self.heave), np.degrees(np.asarray(self.attitude))
        accel = np.diff(self.vertical_speed) / np.diff(t)
        loads = np.asarray(self.loads)
        mean = loads.mean(axis=0)
        dlc = np.divide(loads.std(axis=0), mean, out=np.full(mean.shape, np.nan), where=mean > 0)
        off_ground = np.sum((loads[1:] <= 0.0) * np.diff(t)[:, None], axis=0)  # a step's span counts at its end
        return {
            "peak_heave_up_m": float(heave.max()),
            "peak_heave_down_m": float(heave.min()),
            "peak_roll_deg": float(np.max(np.abs(att[:, 0]))),
            "peak_pitch_deg": float(np.max(np.abs(att[:, 1]))),
            "rms_vertical_acceleration_mps2": float(np.sqrt(np.mean(accel * accel))),
            "peak_vertical_acceleration_mps2": float(np.max(np.abs(accel))),
            "min_tyre_load_N": loads.min(axis=0).tolist(),
            "max_tyre_load_N": loads.max(axis=0).tolist(),
            "dynamic_load_coefficient": dlc.tolist(),
            "tyre_off_ground_s": off_ground.tolist(),
            "time_s": float(t[-1]),
        }
