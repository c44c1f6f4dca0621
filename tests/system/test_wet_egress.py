"""The baseline egress with the water on, as a user runs it: `egress run` in separate processes, recorded,
to its decision, then `egress report` on the run directory."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from egress_msgs_py import telemetry, topics
from egress_msgs_py.params import SCHEMA, read_scenario
from egress_supervisor import bag

EGRESS = [sys.executable, "-m", "egress_supervisor.cli"]


@pytest.fixture(scope="module")
def egress_25deg(tmp_path_factory, scenarios) -> tuple[dict, Path]:
    out = tmp_path_factory.mktemp("egress25")
    proc = subprocess.run([*EGRESS, "run", str(scenarios / "egress_25deg.yaml"), "--out", str(out), "--quiet"],
                          capture_output=True, text=True, timeout=1500)
    assert proc.returncode == 0, proc.stderr[-3000:]
    (run_dir,) = [d for d in out.iterdir() if d.is_dir()]
    return json.loads((run_dir / "summary.json").read_text()), run_dir


def test_the_wet_25deg_egress_climbs_out_of_the_water(egress_25deg):
    """The hull-flow coupling stays stable through the approach afloat, the wheels bearing with the hull
    one to three cells above the plate, the climb and the hull leaving the water: the run ends on a decided
    outcome, never on a blow-up, its phases come in the order of an egress, the vehicle climbs out (the
    paper's baseline; the full-torque boundary lies between 29.4 and 30 deg, and 25 deg also climbs with
    mu_p 0.45), and the hull's added mass the flow measures falls as the hull leaves the
    water."""
    summary, run_dir = egress_25deg
    assert summary["status"] == "succeeded", summary["reason"]
    o = summary["outcome"]
    assert o["decided"] and o["was_in_water"]
    # measured 7.05 s: 12 m of water at about 1.7 m/s from the 5 mph start
    assert 6.0 < o["wheel_contact_at_s"] < 8.5
    assert o["wheel_contact_at_s"] < o["all_wheels_on_ramp_at_s"] < o["front_wheels_past_inflection_at_s"]
    # measured: climbed at 15.26 s at 3.9 m/s, out of the water at 14.02 s, lowest speed 1.05 m/s
    assert o["climbed"] and o["all_wheels_past_inflection_at_s"] > o["out_of_water_at_s"]
    assert o["min_speed_mps"] > 0.5
    steps = bag.payloads(run_dir, topics.STEP_DONE)
    added = [s.values[telemetry.HULL_ADDED_MASS][1] for s in steps]
    # afloat the heave added mass is about 2.4 times the 28 t hull; it falls as the hull leaves the water
    assert 55e3 < added[100] < 95e3 and min(added[-500:]) < 0.5 * added[100]


def test_report_draws_the_wet_egress(egress_25deg, tmp_path):
    _, run_dir = egress_25deg
    proc = subprocess.run([*EGRESS, "report", str(run_dir), "--out", str(tmp_path)], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    for name in ("flow_speed.png", "free_surface.png", "time_histories.png", "report.md"):
        assert (tmp_path / name).stat().st_size > 1000, name


def test_the_wet_25deg_egress_runs_to_its_end_on_the_2x_grid(tmp_path, scenarios):
    """On the grid twice as fine in each direction (0.125 m cells) the hull-flow coupling stays as stable
    through the approach, the wheels bearing over the plate, the climb and the water exit: the run ends on
    a decided outcome and climbs (measured: all wheels past the inflection point at 12.45 s, lowest speed
    1.35 m/s; docs/egress.md, "2x grid")."""
    p = SCHEMA.validate(read_scenario(scenarios / "egress_25deg.yaml"))
    fine = [f"flow.grid.cells_x={2 * p['flow.grid.cells_x']}", f"flow.grid.cells_z={2 * p['flow.grid.cells_z']}"]
    proc = subprocess.run([*EGRESS, "run", str(scenarios / "egress_25deg.yaml"), "--in-process", "--record", "lockstep",
                           "--out", str(tmp_path), "--quiet", *(a for s in fine for a in ("--set", s))],
                          capture_output=True, text=True, timeout=3000)
    assert proc.returncode == 0, proc.stderr[-3000:]
    (run_dir,) = [d for d in tmp_path.iterdir() if d.is_dir()]
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["status"] == "succeeded", summary["reason"]
    o = summary["outcome"]
    assert o["decided"] and o["was_in_water"] and o["climbed"]
    assert 6.0 < o["wheel_contact_at_s"] < 8.5
    assert o["wheel_contact_at_s"] < o["all_wheels_on_ramp_at_s"] < o["front_wheels_past_inflection_at_s"]
    assert o["all_wheels_past_inflection_at_s"] > o["out_of_water_at_s"]
    assert o["min_speed_mps"] > 0.5
    added = [s.values[telemetry.HULL_ADDED_MASS][1] for s in bag.payloads(run_dir, topics.STEP_DONE)]
    assert 55e3 < added[100] < 95e3 and min(added[-500:]) < 0.5 * added[100]
