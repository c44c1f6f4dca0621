"""The water-on egress scenarios: the section 2.2 free surface, the section 5 cases, room in the flow domain."""

from __future__ import annotations

import numpy as np
import pytest

from egress_flow.hull_geometry import HullShape
from egress_msgs_py.params import SCHEMA, read_scenario
from egress_supervisor import outcome

EGRESSES = {"egress_25deg": (25.0, 1.0), "egress_35deg": (35.0, 1.0), "egress_25deg_half_torque": (25.0, 0.5)}


@pytest.mark.parametrize("name", EGRESSES)
def test_egress_scenario_sets_the_paper_case_with_the_free_surface_below_the_inflection_point(name, scenarios):
    p = SCHEMA.validate(read_scenario(scenarios / f"{name}.yaml"))
    angle, torque = EGRESSES[name]
    assert p["substrate.angle_deg"] == angle and p["powertrain.torque_scale"] == torque
    assert p["flow.enabled"] and not p["substrate.ground_before_foot"] and p["outcome.kind"] == "ramp_climb"
    assert p["init.speed_mps"] == pytest.approx(5 * 0.44704)                  # Table 1: 5 mph
    water_z = p["flow.domain.z0_m"] + p["flow.water_level"]
    ev = outcome.make(p)
    assert ev.ramp.foot_z + ev.ramp.height - water_z == pytest.approx(1.0)     # inflection point 1 m up
    assert ev.ramp.foot_z - water_z == pytest.approx(-3.5)                     # foot 3.5 m down
    assert ev.ramp.foot_z > p["flow.domain.z0_m"]                              # water under the ramp
    # Climbed (rear axle at the inflection point, hull level on the top): the bow face and the deck stay
    # inside the flow domain, and the cells stay square at 0.25 m.
    hull = HullShape.from_params(p)
    rear_axle = min(p["vehicle.wheel_x_m"])
    assert ev.ramp.inflection_x - rear_axle + hull.bow_x < p["flow.domain.x0_m"] + p["flow.domain.length"]
    deck = ev.ramp.foot_z + ev.ramp.height + p["vehicle.wheel_radius_m"] - p["vehicle.wheel_z_m"][0] \
        + hull.keel_z + hull.depth
    assert deck < p["flow.domain.z0_m"] + p["flow.domain.height"]
    spacing = (p["flow.domain.length"] / p["flow.grid.cells_x"], p["flow.domain.height"] / p["flow.grid.cells_z"])
    np.testing.assert_allclose(spacing, 0.25)
