"""``egress report`` on short ride runs: the ride paper's figures (egress_supervisor.ride_figures)."""

from __future__ import annotations

import matplotlib.image
import numpy as np
import pytest

from egress_supervisor import report, run_data


@pytest.fixture(scope="module")
def roll_sweep(recorded_run):
    """The first 2.5 s of ride_roll_sweep.yaml: 1 s of flat road, then the sweep from 0.5 to 3 Hz."""
    return recorded_run("ride_roll_sweep.yaml", 2.5)


def test_a_sweep_gets_its_ride_histories_and_transmissibility(roll_sweep, tmp_path):
    data = run_data.read_run(roll_sweep)
    written = {p.name for p in report.write_report(data, tmp_path)}
    assert {"ride_histories.png", "transmissibility.png"} <= written
    md = (tmp_path / "report.md").read_text()
    assert "[transmissibility.png](transmissibility.png): transmissibility of the sweep" in md
    assert "[ride_histories.png](ride_histories.png): heave, pitch and roll" in md
    for name in ("ride_histories.png", "transmissibility.png"):
        image = matplotlib.image.imread(tmp_path / name)[..., :3]
        assert image.shape[0] > 300 and np.ptp(image) > 0.5      # drawn, not blank


def test_the_egress_vehicle_gets_no_ride_figures(tmp_path, recorded_run):
    data = run_data.read_run(recorded_run("dry_ramp_25deg.yaml", 0.2))
    written = {p.name for p in report.write_report(data, tmp_path)}
    assert not written & {"ride_histories.png", "transmissibility.png", "float_heave.png"}
