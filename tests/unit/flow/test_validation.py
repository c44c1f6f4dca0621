"""The validation cases at coarse resolution, with the issue's requirements where they are met there."""

import json

import numpy as np
import pytest

from egress_flow.validation import CASES, bollard_pull, dam_break, floating_box, hydrostatic, observed_order, run


def test_hydrostatic_tank(tmp_path):
    res = hydrostatic.run_case(8, tmp_path)
    assert res["passed"]
    assert res["errors"]["max_speed_mps"] < 1e-3 and res["errors"]["pressure_rel_error"] < 0.01
    for name in ("velocity.csv", "pressure.csv", "hydrostatic.png", "result.json"):
        assert (tmp_path / name).exists()
    assert json.loads((tmp_path / "result.json").read_text())["case"] == "hydrostatic"


def test_dam_break_front(tmp_path):
    res = dam_break.run_case(8, tmp_path)
    assert (tmp_path / "front.csv").read_text().splitlines()[0] == "t_s,front_m"
    case = json.loads((tmp_path / "case.json").read_text())
    assert case["column_width_m"] == case["column_height_m"] == dam_break.A
    data = np.loadtxt(tmp_path / "front.csv", delimiter=",", skiprows=1)
    z_end = (data[-1, 1] + dam_break.A) / dam_break.A
    # the experiment reaches Z = 3.6 at T = 3.1; 8 cells per column lag it a little (measured 3.41), a
    # scheme without gravity-driven spreading or with a wrong sign would not get past 1.5
    assert 3.1 < z_end < 3.9
    assert np.all(np.diff(data[:, 1]) >= -1e-12)
    # measured 0.078 (MUSCL face values), 0.126 first-order upwind; the advective (non-conservative)
    # momentum form this solver had before the consistent transport gave 0.32 and 0.39
    assert res["errors"]["front_rms_Z"] < 0.11
    assert res["errors"]["volume_drift"] < 1e-6


def test_floating_box_settles_to_archimedes(tmp_path):
    res = floating_box.run_case(8, tmp_path)
    assert res["passed"], res["errors"]
    assert res["errors"]["draft_rel_error"] < 0.01
    # the added mass measured from the flow afloat is of the order of the box mass (80 kg/m)
    assert 30.0 < res["added_mass_kgpm"]["last"] < 200.0


@pytest.mark.parametrize("density", [500.0, 200.0])
def test_light_box_released_one_cell_above_the_bottom_rises_and_settles(tmp_path, density):
    """Released from rest one cell above the tank's bottom wall, fully submerged, the box (m = 80 or 32 kg/m)
    starts with a heave added mass 2.6 times its afloat value (measured 226 against 87 kg/m: the squeezed
    gap), which the operator measured every step follows as it rises, breaks the surface (falling to 61 kg/m
    near its highest) and settles: bounded, at the Archimedes draft (measured 0.6 % and 1.0 % off)."""
    res = floating_box.run_case(8, tmp_path, duration=6.0, box_density=density, release_gap_cells=1.0)
    assert not res["errors"]["diverged"]
    assert res["errors"]["draft_rel_error"] < 0.02
    assert res["errors"]["final_amplitude_m"] < 0.15 * res["archimedes_draft_m"]
    am = res["added_mass_kgpm"]
    assert am["first"] > 2.0 * am["last"]  # the wall's effect on the operator


def test_light_box_needs_the_added_mass_correction(tmp_path):
    """A box of 200 kg/m^3 (m = 32 kg/m) against about 70 kg/m of added mass: the lagged explicit
    exchange amplifies by -m_a/m per step and diverges; the corrected one settles."""
    explicit = floating_box.run_case(8, tmp_path / "explicit", duration=2.0, explicit=True, box_density=200.0)
    assert explicit["errors"]["diverged"] and not explicit["passed"]
    corrected = floating_box.run_case(8, tmp_path / "implicit", duration=4.0, box_density=200.0)
    assert not corrected["errors"]["diverged"]
    assert corrected["errors"]["draft_rel_error"] < 0.02


def test_bollard_pull_thrust_from_momentum(tmp_path):
    res = bollard_pull.run_case(8, tmp_path)
    assert res["errors"]["thrust_rel_error"] < 0.05
    assert abs(res["errors"]["tank_budget_rel_error"]) < 0.015  # measured +0.61 %: the whole tank's budget closes
    assert res["settings"]["kt0"] == pytest.approx(0.33, abs=0.05)


def test_suite_interface(tmp_path):
    assert set(CASES) == {"hydrostatic", "dam_break", "floating_box", "bollard_pull"}
    assert observed_order(0.1, 0.025) == pytest.approx(2.0)
    assert observed_order(1e-13, 1e-14) is None
    with pytest.raises(ValueError, match="validation case"):
        run("sloshing", 8, tmp_path)
    with pytest.raises(ValueError, match="resolution"):
        run("hydrostatic", 1, tmp_path)
