"""The ride paper's water model through the real lockstep with the water on: the 400 kg vehicle on each of
its Table 4 box hulls (scenarios/float_concept_1.yaml, _2, _3: 0.45, 0.67 and 1.00 m beams; their first
2.4 s, about one heave period), released 3 cm above its equilibrium. The fitted free decay's equilibrium
gives the draft, checked against Archimedes (Eq. 12); its natural period against the lumped 1-DOF model
with the heave added mass the flow measures (egress_supervisor.float_response).

Tolerances: the draft within 2 % (the floating box validation holds a 10-cell box to 0.1 %; this grid
has two cells across concept 3's 0.2 m draft, three across concept 2's and four across concept 1's).
The period within 5 %: the lumped model takes the flow's impulsive (infinite-frequency) added mass,
where the water's heave added mass at the heave frequency differs by a few per cent, and the heave_decay
validation's period is +2 % off linear theory at 8 cells per diameter (docs/flow.md); the fit's
residual RMS below 5 % of the release offset says the first period is a 1-DOF decay. Measured for
concepts 1, 2 and 3 (docs/ride.md, "Float"): the period 4.6, 4.4 and 2.7 % below the lumped model's
(2.253 / 2.361, 2.080 / 2.176 and 1.957 / 2.012 s), the draft 0.3, 0.5 and 0.7 % below Archimedes',
the residual 0.17, 0.14 and 0.10 mm."""

from __future__ import annotations

import numpy as np
import pytest

from egress_flow.hydrostatics import archimedes_depth
from egress_supervisor import report
from egress_supervisor.float_response import FIT_SPAN_S, fit_heave_decay, lumped_heave_period_s
from egress_supervisor.run_data import read_run


@pytest.fixture(scope="module")
def float_run(recorded_run):
    """The first ``FIT_SPAN_S`` of ``float_concept_<n>.yaml``, read back; each concept run once per module."""
    runs = {}

    def run(concept: int):
        if concept not in runs:
            runs[concept] = read_run(recorded_run(f"float_concept_{concept}.yaml", FIT_SPAN_S))
        return runs[concept]

    return run


@pytest.fixture(scope="module")
def concept_3(float_run):
    return float_run(3)


def _mass(p) -> float:
    return p["vehicle.hull_mass_kg"] + len(p["vehicle.wheel_x_m"]) * p["vehicle.wheel_mass_kg"]


@pytest.mark.parametrize("concept", [1, 2, 3])
def test_the_box_floats_at_its_archimedes_draft_and_heaves_with_the_lumped_period(float_run, concept):
    run = float_run(concept)
    p = run.params
    offset = p["init.hull_position_m"][2]
    fit = fit_heave_decay(run.t, run.hull_position[:, 2], period_guess_s=2.0)
    area = p["hull.length_m"] * p["hull.beam_m"]
    rho, g = p["flow.water.density"], p["sim.gravity_mps2"]
    draft = -(fit.z_eq + p["hull.keel_z_m"])       # still water at world z = 0, the keel keel_z below the CG
    archimedes = archimedes_depth(_mass(p), area, rho)
    added = float(np.mean(run.step["hull_added_mass"][:, 1]))
    lumped = lumped_heave_period_s(_mass(p), added, rho, g, area)
    print(f"concept {concept}: draft {draft:.4f} m (Archimedes {archimedes:.4f}); period "
          f"{fit.natural_period_s:.3f} s (lumped {lumped:.3f} s with a_33 {added:.0f} kg), damping ratio "
          f"{fit.damping_ratio:.3f}, residual {fit.residual_rms * 1e3:.2f} mm")
    assert fit.residual_rms < 0.05 * offset
    assert draft == pytest.approx(archimedes, rel=0.02)
    assert fit.natural_period_s == pytest.approx(lumped, rel=0.05)
    assert abs(run.hull_position[:, 0]).max() < 0.05         # it heaves in place


def test_egress_report_draws_the_heave_afloat(concept_3, tmp_path):
    written = {p.name for p in report.write_report(concept_3, tmp_path)}
    assert "float_heave.png" in written and not written & {"ride_histories.png", "transmissibility.png"}
    assert "[float_heave.png](float_heave.png): the CG's heave" in (tmp_path / "report.md").read_text()
