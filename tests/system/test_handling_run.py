"""The step steer as a user runs it: `egress run scenarios/handling_step_steer.yaml` in separate processes,
shortened to 2.5 s of simulated time (the step at 0.5 s instead of 1.5 s, the steady state averaged over the
last 0.5 s instead of 1 s), against the full in-process run's figures (tests/nodes/test_handling_in_process.py,
docs/ride.md, "Handling").

The yaw rate reaches 99 % of its final value 1.5 s after the step starts, so the shortened run's steady
values sit a little below the full run's: measured yaw-rate gain 11.776 against 11.864 1/s (-0.7 %; the
closed form's 11.872), peak yaw rate 2.3671 against 2.3733 °/s, peak roll 0.5028 against 0.5060° and tyre
lateral forces 0.2-0.7 % below (the lockstep-free loop of tests/unit/supervisor/test_handling_manoeuvres.py
with the same settings gives the same within 1e-4). 2 % holds them; neutral steer's gain V / L is 3 % above
this one. 32-45 s of wall time on two cores shared with other jobs (19-21 s of CPU)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from egress_supervisor.run_data import run_params
from egress_vehicle.single_track import SingleTrack

EGRESS = [sys.executable, "-m", "egress_supervisor.cli"]
IN_PROCESS = {"yaw_rate_gain_per_s": 11.864, "peak_yaw_rate_degps": 2.3733, "peak_roll_deg": 0.5060,
              "peak_tyre_lateral_force_N": [104.45, 117.56, 83.44, 97.24]}
"""The full step steer's outcome (5 s, in one process)."""


@pytest.fixture(scope="module")
def step_steer(tmp_path_factory, scenarios):
    out = tmp_path_factory.mktemp("step_steer")
    proc = subprocess.run([*EGRESS, "run", str(scenarios / "handling_step_steer.yaml"), "--out", str(out), "--quiet",
                           "--duration", "2.5", "--set", "handling.step_start_s=0.5", "--set", "outcome.average_s=0.5"],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    (run_dir,) = [d for d in out.iterdir() if d.is_dir()]
    return json.loads((run_dir / "summary.json").read_text()), run_dir


def test_the_step_steer_in_separate_processes_gives_the_in_process_outcome(step_steer):
    summary, run_dir = step_steer
    assert summary["status"] == "succeeded" and summary["reason"] == "duration reached"
    assert summary["steps"] == 1250 and summary["sim_time_s"] == pytest.approx(2.5)
    o = summary["outcome"]
    print(json.dumps(o))
    assert o["manoeuvre_start_s"] == 0.5
    assert o["peak_road_wheel_angle_deg"] == pytest.approx(3.0 / 15.0, rel=1e-9)   # the steering ratio
    steady = o["steady"]
    assert abs(steady["speed_mps"] - 19.444444) < 0.01                                 # the speed loop holds it
    assert steady["yaw_rate_gain_per_s"] == pytest.approx(IN_PROCESS["yaw_rate_gain_per_s"], rel=0.02)
    for name in ("peak_yaw_rate_degps", "peak_roll_deg"):
        assert o[name] == pytest.approx(IN_PROCESS[name], rel=0.02), name
    assert o["peak_tyre_lateral_force_N"] == pytest.approx(IN_PROCESS["peak_tyre_lateral_force_N"], rel=0.02)
    closed_form = SingleTrack.of(run_params(run_dir)).yaw_rate_gain(steady["speed_mps"])     # 11.872 1/s
    assert steady["yaw_rate_gain_per_s"] == pytest.approx(closed_form, rel=0.02)
