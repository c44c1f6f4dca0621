"""Outcome evaluators: the ramp climb's bookkeeping."""

from __future__ import annotations

import numpy as np

from egress_msgs_py import telemetry as tm
from egress_msgs_py.params import SCHEMA
from egress_msgs_py.payloads import BodyStates, Channels
from egress_supervisor import outcome


def test_ramp_climb_extent_slip_and_speed():
    p = SCHEMA.validate({"outcome.kind": "ramp_climb", "substrate.angle_deg": 25.0})
    ev = outcome.make(p)
    ramp = ev.ramp
    x_on_slope = ramp.foot_x + 0.5 * (ramp.inflection_x - ramp.foot_x)
    states = BodyStates(stamp_ns=0, step=0, hull_velocity=np.array([1.0, 0.0, 0.0]),
                        wheel_position=np.array([[x_on_slope, 0.0, 0.0], [ramp.foot_x - 2.0, 0.0, 0.0]]))
    tel = Channels(stamp_ns=0, step=0, values={tm.SLIP: np.array([0.2, -0.3])})
    assert not ev.update(0.002, states, tel, None)
    out = ev.result()
    assert out["max_extent_m"] == (x_on_slope - ramp.foot_x) / np.cos(ramp.angle_rad)
    assert out["peak_wheel_slip"] == 0.3 and out["min_speed_mps"] == 1.0
    assert out["slope_length_m"] == ramp.height / np.sin(ramp.angle_rad)
    past = BodyStates(stamp_ns=0, step=1, hull_velocity=np.array([0.5, 0.0, 0.0]),
                      wheel_position=np.full((2, 3), ramp.inflection_x + 1.0))
    assert ev.update(0.004, past, tel, None) and ev.result()["climbed"]
