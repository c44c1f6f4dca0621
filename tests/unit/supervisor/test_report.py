"""The report's geometry and choice of snapshot times, on a run made of known arrays."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from egress_flow.hull_geometry import HullShape, water_normal
from egress_msgs_py.params import SCHEMA
from egress_supervisor import report
from egress_supervisor.run_data import RunData

DT = 0.002


def climb_and_slide(duration: float = 3.0, peak_at: float = 1.3) -> RunData:
    """A vehicle whose front axle runs up a 25 deg ramp until ``peak_at`` and slides back (Fig. 13's case)."""
    p = SCHEMA.validate({"outcome.kind": "ramp_climb", "substrate.angle_deg": 25.0})
    t = np.arange(int(round(duration / DT)) + 1) * DT
    wheel_dx = np.asarray(p["vehicle.wheel_x_m"])
    front = p["substrate.foot_x_m"] + 3.0 - 2.0 * (t - peak_at) ** 2  # x of the front axle, greatest at peak_at
    x_cg = front - wheel_dx.max()
    n, k = t.size, wheel_dx.size
    wheels = np.zeros((n, k, 3))
    wheels[:, :, 0] = x_cg[:, None] + wheel_dx
    hull = np.zeros((n, 3))
    hull[:, 0] = x_cg
    quat = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    return RunData(run_dir=Path("synthetic"), params=p, summary={"status": "succeeded"}, t=t,
                   hull_position=hull, hull_quaternion=quat, hull_velocity=np.zeros((n, 3)),
                   wheel_position=wheels, t_vehicle=t, vehicle={}, t_step=t, step={}, flow=[])


def test_default_times_spread_over_the_run_and_the_greatest_extent_up_the_ramp():
    data = climb_and_slide()
    times = [s.t for s in report.snapshots(data)]
    # Four spread from first to last, and the peak at 1.3 s that none of them hits.
    assert times == pytest.approx([0.0, 1.0, 1.3, 2.0, 3.0], abs=DT / 2)
    extent = report.ramp_extent(data)
    peak = next(s for s in report.snapshots(data) if s.t == pytest.approx(1.3, abs=DT / 2))
    assert extent[peak.row] == extent.max()


def test_requested_times_go_to_the_nearest_record_once_and_must_lie_in_the_run():
    data = climb_and_slide()
    snaps = report.snapshots(data, [0.5003, 0.5004, 2.9989])
    assert [s.t for s in snaps] == pytest.approx([0.500, 3.0 - DT], abs=1e-9)
    with pytest.raises(report.TimesError, match=r"^--times 3\.5 s outside the recorded body states, 0 \.\. 3 s$"):
        report.snapshots(data, [1.0, 3.5])


def test_silhouette_is_the_hull_profile_pitched_about_its_cg():
    p = SCHEMA.validate({})
    hull = HullShape.from_params(p)
    pitch = np.radians(-20.0)  # bow up
    q = np.array([np.cos(pitch / 2), 0.0, np.sin(pitch / 2), 0.0])
    cg = np.array([4.0, 0.0, 1.5])
    world = report.silhouette(p, cg, q)
    body = hull.polygon()
    # Heights from hull_geometry's own frame convention: z = z_cg + (x, z) . n(pitch).
    np.testing.assert_allclose(world[:, 1], cg[2] + body @ water_normal(pitch), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(world - cg[[0, 2]], axis=1), np.linalg.norm(body, axis=1), atol=1e-12)
    assert world[:, 1].argmax() == 3  # the bow's deck corner is highest when the bow is up


def test_a_failed_run_reports_no_verdict_only_the_figures_up_to_the_failure(tmp_path):
    partial = {"climbed": False, "decided": False, "max_extent_m": 3.0, "ramp_angle_deg": 25.0}
    data = dataclasses.replace(climb_and_slide(), summary={"status": "failed", "reason": "step 7: ...",
                                                           "outcome": {"decided": False, "partial": partial}})
    report.write_markdown(data, report.snapshots(data), [], tmp_path / "report.md")
    md = (tmp_path / "report.md").read_text()
    assert "No outcome: the run failed before deciding it" in md and "did not climb" not in md
    assert "| `max_extent_m` | 3 |" in md and "`partial`" not in md
