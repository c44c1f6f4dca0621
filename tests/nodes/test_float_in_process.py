"""The ride paper's water model through the real lockstep with the water on: the 400 kg vehicle on its
Table 4 concept 3 box hull (scenarios/float_concept_3.yaml, its first 2.4 s: about one heave period),
released 3 cm above its equilibrium. The fitted free decay's equilibrium gives the draft, checked against
Archimedes (Eq. 12); its natural period against the lumped 1-DOF model with the heave added mass the
flow measures (egress_supervisor.float_response).

Tolerances: the draft within 2 % (the floating box validation holds a 10-cell box to 0.1 %; this grid
has two cells across the 0.2 m draft). The period within 5 %: the lumped model takes the flow's
impulsive (infinite-frequency) added mass, where the water's heave added mass at the heave frequency
differs by a few per cent, and the heave_decay validation's period is +2 % off linear theory at 8
cells per diameter (docs/flow.md); the fit's residual RMS below 5 % of the release offset says the
first period is a 1-DOF decay."""

from __future__ import annotations

import numpy as np
import pytest

from egress_flow.hydrostatics import archimedes_depth
from egress_supervisor import report
from egress_supervisor.float_response import FIT_SPAN_S, fit_heave_decay, lumped_heave_period_s
from egress_supervisor.run_data import read_run


@pytest.fixture(scope="module")
def concept_3(recorded_run):
    return read_run(recorded_run("float_concept_3.yaml", FIT_SPAN_S))


def _mass(p) -> float:
    return p["vehicle.hull_mass_kg"] + len(p["vehicle.wheel_x_m"]) * p["vehicle.wheel_mass_kg"]


def test_the_box_floats_at_its_archimedes_draft_and_heaves_with_the_lumped_period(concept_3):
    run, p = concept_3, concept_3.params
    offset = p["init.hull_position_m"][2]
    fit = fit_heave_decay(run.t, run.hull_position[:, 2], period_guess_s=2.0)
    area = p["hull.length_m"] * p["hull.beam_m"]
    rho, g = p["flow.water.density"], p["sim.gravity_mps2"]
    draft = -(fit.z_eq + p["hull.keel_z_m"])       # still water at world z = 0, the keel keel_z below the CG
    archimedes = archimedes_depth(_mass(p), area, rho)
    added = float(np.mean(run.step["hull_added_mass"][:, 1]))
    lumped = lumped_heave_period_s(_mass(p), added, rho, g, area)
    print(f"draft {draft:.4f} m (Archimedes {archimedes:.4f}); period {fit.natural_period_s:.3f} s (lumped "
          f"{lumped:.3f} s with a_33 {added:.0f} kg), damping ratio {fit.damping_ratio:.3f}, residual "
          f"{fit.residual_rms * 1e3:.2f} mm")
    assert fit.residual_rms < 0.05 * offset
    assert draft == pytest.approx(archimedes, rel=0.02)
    assert fit.natural_period_s == pytest.approx(lumped, rel=0.05)
    assert abs(run.hull_position[:, 0]).max() < 0.05         # it heaves in place


def test_egress_report_draws_the_heave_afloat(concept_3, tmp_path):
    written = {p.name for p in report.write_report(concept_3, tmp_path)}
    assert "float_heave.png" in written and not written & {"ride_histories.png", "transmissibility.png"}
    assert "[float_heave.png](float_heave.png): the CG's heave" in (tmp_path / "report.md").read_text()
