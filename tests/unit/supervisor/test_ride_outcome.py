"""The ride outcome against a body heaving and pitching sinusoidally by hand."""

import numpy as np
import pytest

from egress_msgs_py import telemetry as tm
from egress_msgs_py.payloads import BodyStates, Channels
from egress_supervisor.outcome import make
from egress_supervisor.ride_outcome import RideResponse


def test_heave_pitch_acceleration_and_tyre_loads_by_hand():
    """z = z0 + A sin(w t), pitch = p0 + P sin(w t), over whole periods: peak heave A, peak pitch P (from the
    start's p0), RMS vertical acceleration A w^2 / sqrt(2); tyre loads F0 (1 + c sin(w t)) with the rear pair
    lifting off below zero: DLC c / sqrt(2) for the front pair, the time off the ground by hand."""
    a, p, w, dt = 0.01, np.radians(0.5), 2 * np.pi * 1.5, 1e-3
    z0, p0, f0 = 0.59, np.radians(0.51), 1300.0
    ev = RideResponse()
    t = np.arange(0.0, 4.0 + dt / 2, dt)  # six whole periods
    for k, tk in enumerate(t):
        s = np.sin(w * tk)
        theta = p0 + p * s
        q = np.array([np.cos(theta / 2), 0.0, np.sin(theta / 2), 0.0])
        states = BodyStates(stamp_ns=int(round(tk * 1e9)), step=k, hull_position=np.array([19.4 * tk, 0.0, z0 + a * s]),
                            hull_quaternion=q, hull_velocity=np.array([19.4, 0.0, a * w * np.cos(w * tk)]))
        loads = np.array([f0 * (1 + 0.3 * s)] * 2 + [max(0.0, f0 * (-0.5 + 1.0 * s))] * 2)
        assert ev.update(tk, states, Channels(stamp_ns=0, step=k, values={tm.NORMAL_FORCE: loads}), None) is False
    r = ev.result()
    assert r["peak_heave_up_m"] == pytest.approx(a, rel=1e-4) and r["peak_heave_down_m"] == pytest.approx(-a, rel=1e-4)
    assert r["peak_pitch_deg"] == pytest.approx(0.5, rel=1e-4) and r["peak_roll_deg"] < 1e-9
    assert r["rms_vertical_acceleration_mps2"] == pytest.approx(a * w * w / np.sqrt(2), rel=2e-3)
    assert r["peak_vertical_acceleration_mps2"] == pytest.approx(a * w * w, rel=2e-3)
    assert r["dynamic_load_coefficient"][:2] == pytest.approx([0.3 / np.sqrt(2)] * 2, rel=1e-3)
    assert r["min_tyre_load_N"][2:] == [0.0, 0.0] and r["max_tyre_load_N"][2] == pytest.approx(0.5 * f0, rel=1e-4)
    # the rear pair is off while sin(w t) < 0.5: 2/3 of each period
    assert r["tyre_off_ground_s"][2] == pytest.approx(4.0 * 2 / 3, abs=2 * dt)
    assert r["tyre_off_ground_s"][0] == 0.0 and r["time_s"] == pytest.approx(4.0)


def test_the_ride_kind_is_an_evaluator_that_never_decides():
    from egress_msgs_py.params import SCHEMA

    ev = make(SCHEMA.validate({"outcome.kind": "ride"}))
    assert isinstance(ev, RideResponse) and ev.result() == {}
