"""The handling figures on a made-up run: a vehicle driven straight 0.4 m left of the ISO 3888-1 entry lane's
centre strikes that lane's seven left-hand cones, which the path figure draws red; the tyre names follow the
ride paper (L1, R1, L2, R2)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image
import numpy as np

from egress_msgs_py import telemetry as tm
from egress_msgs_py.params import SCHEMA, read_scenario
from egress_supervisor import handling_figures, report
from egress_supervisor.run_data import RunData

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"


def _straight_run(tmp_path: Path, y: float) -> RunData:
    p = SCHEMA.validate(read_scenario(SCENARIOS / "handling_dlc_70kmh.yaml"))
    t = np.arange(0.0, 10.0, 0.05)
    n, k = t.size, 4
    hull = np.column_stack([-20.0 + 20.0 * t, np.full(n, y), np.full(n, 0.59)])
    wheels = hull[:, None, :] + np.column_stack([p["vehicle.wheel_x_m"], p["vehicle.wheel_y_m"], np.full(k, -0.3)])
    vehicle = {tm.LATERAL_FORCE: np.zeros((n, k)), tm.STEERING_WHEEL_ANGLE: np.zeros((n, 1))}
    return RunData(run_dir=tmp_path / "straight", params=p, summary={"status": "succeeded", "outcome": {}}, t=t,
                   hull_position=hull, hull_quaternion=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)),
                   hull_velocity=np.tile([20.0, 0.0, 0.0], (n, 1)), wheel_position=wheels, t_vehicle=t,
                   vehicle=vehicle, t_step=t, step={}, flow=[])


def _red_pixels(png: Path) -> int:
    img = matplotlib.image.imread(png)[..., :3]
    return int(np.sum((img[..., 0] > 0.75) & (img[..., 1] < 0.25) & (img[..., 2] < 0.25)))


def test_struck_cones_are_drawn_red_and_a_clean_pass_has_none(tmp_path):
    struck = handling_figures.draw(_straight_run(tmp_path, 0.4), tmp_path / "wide")
    clean = handling_figures.draw(_straight_run(tmp_path, 0.0), tmp_path / "centre")
    assert struck == clean == [handling_figures.HISTORIES, handling_figures.PATH]
    assert _red_pixels(tmp_path / "wide" / handling_figures.PATH) > 50
    assert _red_pixels(tmp_path / "centre" / handling_figures.PATH) == 0


def test_the_report_adds_the_handling_figures(tmp_path):
    files = report.write_report(_straight_run(tmp_path, 0.0), tmp_path / "report")
    names = [f.name for f in files]
    assert handling_figures.HISTORIES in names and handling_figures.PATH in names
    text = (tmp_path / "report" / "report.md").read_text()
    assert f"[{handling_figures.PATH}]({handling_figures.PATH})" in text


def test_tyre_names_follow_the_ride_paper():
    p = SCHEMA.validate(read_scenario(SCENARIOS / "handling_dlc_70kmh.yaml"))
    assert handling_figures.tyre_names(p) == ["L1", "R1", "L2", "R2"]
