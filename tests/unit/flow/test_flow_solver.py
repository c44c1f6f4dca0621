"""FlowSolver: rest states, conservation, boundedness, discs, blow-up reporting and bad input."""

import dataclasses

import numpy as np
import pytest

from egress_flow.actuator_disc import DiscInput, disc_sources
from egress_flow.flow_config import FlowConfig, RampSpec
from egress_flow.flow_solver import BodyOutsideDomain, FlowBlowUp, FlowSolver, stable_time_step
from egress_flow.fluids import Fluids
from egress_flow.grid import Grid
from egress_flow.immersed import ImmersedBody


def _tank(front="wall", **kw):
    cfg = FlowConfig(length=2.0, height=1.0, cells_x=20, cells_z=10, water_level=0.63, front=front, **kw)
    return FlowSolver(cfg)


@pytest.mark.parametrize("front", ["wall", "outlet"])
def test_still_water_stays_still(front):
    s = _tank(front)
    for _ in range(40):
        r = s.advance(0.05)
    assert max(np.abs(s.u).max(), np.abs(s.w).max()) < 1e-8
    assert abs(r.volume_drift) < 1e-12
    f = s.fluids
    assert s.p[10, 0] == pytest.approx(f.rho_water * f.gravity * (0.63 - 0.05), rel=0.01)


def test_free_surface_and_sampling():
    s = _tank()
    assert s.free_surface_z(np.array([0.3, 1.7])) == pytest.approx([0.63, 0.63], abs=1e-12)
    s.u[:] = 0.7
    s.w[:] = -0.2
    u, w = s.velocity_at(np.array([1.0]), np.array([0.2]))
    assert (u[0], w[0]) == pytest.approx((0.7, -0.2))


def test_collapse_conserves_water_and_bounds_alpha():
    cfg = FlowConfig(length=1.0, height=0.5, cells_x=24, cells_z=12, water_level=0.5, front="wall")
    s = FlowSolver(cfg)
    X, Z = s.grid.cell_coords()
    s.alpha = ((X < 0.3) & (Z < 0.3)).astype(float)
    s.volume0 = s.water_volume()
    for _ in range(60):
        r = s.advance(0.005)
        assert 0.0 <= s.alpha.min() and s.alpha.max() <= 1.0
    assert abs(r.volume_drift) < 1e-6  # the projection tolerance leaves ~1e-8; a non-conservative VOF gives >1e-4
    assert r.max_cfl <= cfg.cfl + 1e-12
    # the water has moved: the column has spread to the right
    assert s.alpha[15:, 0].sum() > 0.5


def test_a_water_drop_coasting_through_air_keeps_its_momentum():
    """Consistent mass-momentum transport: a 0.2 m water disc at about 1 m/s through still air (no
    gravity, no surface tension) keeps its momentum to 0.6 % over 0.5 s (measured -0.23 %; air drag
    alone would take about 0.1 %). The advective momentum form this solver had before lost 1.7 %:
    at the interface it mixed the air's velocity into the water's faces by volume, not by mass."""
    cfg = FlowConfig(length=2.0, height=1.0, cells_x=64, cells_z=32, water_level=1.0, front="wall",
                     fluids=Fluids(gravity=0.0, sigma=0.0), turbulence="laminar", surface_tension=False)
    s = FlowSolver(cfg)
    g = s.grid
    X, Z = g.cell_coords()
    sub = (np.arange(4) + 0.5) / 4 - 0.5
    s.alpha = sum(((X + a * g.spacing[0] - 0.6) ** 2 + (Z + b * g.spacing[1] - 0.5) ** 2 < 0.2**2).astype(float)
                  for a in sub for b in sub) / 16
    s.volume0 = s.water_volume()

    def water_at_u():
        a = np.zeros(g.face_shape(0))
        a[1:-1] = 0.5 * (s.alpha[1:] + s.alpha[:-1])
        return a

    s.u = np.where(water_at_u() > 0.5, 1.0, 0.0)
    s.u[[0, -1]] = 0.0
    s.advance(0.002)  # the first projection makes the start divergence-free

    def momentum():
        return float(np.sum(water_at_u() * cfg.fluids.rho_water * s.u)) * g.cell_volume

    p0 = momentum()
    assert p0 == pytest.approx(cfg.fluids.rho_water * np.pi * 0.2**2, rel=0.1)
    while s.time < 0.5:
        s.advance(0.01)
    assert abs(momentum() / p0 - 1.0) < 0.006


def test_stable_time_step_limits():
    g = Grid.from_extent((1.0, 1.0), (10, 10))
    f = Fluids(sigma=0.0, gravity=0.0)
    u = np.zeros(g.face_shape(0))
    w = np.zeros(g.face_shape(1))
    u[3, 3] = 2.0
    assert stable_time_step(g, u, w, 0.4, 0.0, f) == pytest.approx(0.4 * 0.1 / 2.0)
    assert stable_time_step(g, 0 * u, w, 0.4, 1.0, f) == pytest.approx(0.9 / (2.0 * (100 + 100)))
    assert stable_time_step(g, 0 * u, w, 0.4, 0.0, Fluids(sigma=0.0)) == pytest.approx(0.4 * np.sqrt(0.1 / 9.81))


def sources(s: FlowSolver, discs):
    """The discs' force densities and results in the solver's present flow."""
    g = s.grid
    return disc_sources(g, [g.face_coords(a) for a in range(2)], s.alpha, s.u, s.w, discs, s.config.advance_ahead,
                        s.config.advance_height, s.fluids.rho_water, s.config.effective_wake)


def test_disc_applies_its_thrust_and_reports_wetting():
    cfg = FlowConfig(length=4.0, height=2.0, cells_x=40, cells_z=20, water_level=1.5, front="wall")
    s = FlowSolver(cfg)
    wet = DiscInput("d", (2.0, 0.8), (1.0, 0.0), 0.05, 0.225, 1000.0)
    dry = DiscInput("air", (2.0, 1.8), (1.0, 0.0), 0.05, 0.1, 1000.0)
    r = s.advance(0.002, discs=[wet, dry])
    assert r.discs[0].wet_fraction == pytest.approx(1.0)
    assert r.discs[0].applied_thrust_per_span == pytest.approx(1000.0)
    assert r.discs[1].wet_fraction == pytest.approx(0.0, abs=1e-12)
    # the force density integrates to the thrust, pushing the water towards -x
    fu, fw, _ = sources(s, [wet])
    assert float(np.sum(fu)) * s.grid.cell_volume == pytest.approx(-1000.0, rel=1e-9)
    assert np.all(fw == 0.0)
    # a disc pointing down-and-forward splits it between the components
    tilted = DiscInput("t", (2.0, 0.8), (np.sqrt(0.5), -np.sqrt(0.5)), 0.05, 0.225, 1000.0)
    fu, fw, _ = sources(s, [tilted])
    assert float(np.sum(fu)) * s.grid.cell_volume == pytest.approx(-1000.0 * np.sqrt(0.5), rel=1e-9)
    assert float(np.sum(fw)) * s.grid.cell_volume == pytest.approx(1000.0 * np.sqrt(0.5), rel=1e-9)


def test_advance_speed_from_the_sampled_inflow():
    cfg = FlowConfig(length=4.0, height=2.0, cells_x=40, cells_z=20, water_level=1.9, front="wall")
    s = FlowSolver(cfg)
    s.u[:] = -0.5  # water moving towards -x past a disc whose axis is +x
    d = DiscInput("d", (2.0, 0.8), (1.0, 0.0), 0.05, 0.225, 0.0, velocity=(1.0, 0.0))
    res = sources(s, [d])[2][0]
    assert res.inflow_velocity == pytest.approx(-0.5)
    assert res.advance_speed == pytest.approx(1.5)  # no thrust: no induction to subtract


def test_a_loaded_disc_reads_its_advance_speed_from_the_effective_wake():
    """The sampled 1.5 m/s holds the disc's own induction one diameter ahead: 1 - (2/pi) arctan(2) = 0.295
    of u_d on the axis and 0.283 over the sampled disc (by hand: the sheets' law at the 16 band centres,
    area-weighted). With u_d = (sqrt(V^2 + F'/(rho R)) - V)/2 for 1 kN/m, V + 0.283 u_d(V) = 1.5 gives
    V = 1.336 m/s (u_d = 0.580 m/s): 0.164 m/s less than sampled."""
    cfg = FlowConfig(length=4.0, height=2.0, cells_x=40, cells_z=20, water_level=1.9, front="wall")
    d = DiscInput("d", (2.0, 0.8), (1.0, 0.0), 0.05, 0.225, 1000.0, velocity=(1.0, 0.0))
    results = {}
    for wake in (True, False):
        s = FlowSolver(dataclasses.replace(cfg, effective_wake=wake))
        s.u[:] = -0.5
        results[wake] = sources(s, [d])[2][0]
    eff, total = results[True], results[False]
    assert total.advance_speed == total.sampled_advance_speed == pytest.approx(1.5)
    assert eff.sampled_advance_speed == pytest.approx(1.5)
    u_d = 0.5 * (np.sqrt(eff.advance_speed**2 + 1000.0 / (1000.0 * 0.225)) - eff.advance_speed)
    assert 1.5 - eff.advance_speed == pytest.approx(0.283 * u_d, rel=1e-3)
    assert eff.advance_speed == pytest.approx(1.336, abs=2e-3)


def test_a_disc_out_of_the_flow_pushes_the_hull_but_not_the_water():
    """flow.disc.in_flow false: the disc reports the thrust it delivers (thrust x wet fraction) and reads its
    advance speed from the sampled inflow, but puts no momentum into the water, which stays at rest. In the
    flow the same disc drives the water at it towards -x (0.078 m/s after 0.02 s here)."""
    cfg = FlowConfig(length=4.0, height=2.0, cells_x=40, cells_z=20, water_level=1.5, front="wall",
                     surface_tension=False)
    d = DiscInput("d", (2.0, 0.8), (1.0, 0.0), 0.05, 0.225, 1000.0, velocity=(1.0, 0.0))
    for in_flow in (True, False):
        s = FlowSolver(dataclasses.replace(cfg, disc_in_flow=in_flow))
        r = s.advance(0.02, discs=[d])
        assert r.discs[0].applied_thrust_per_span == pytest.approx(1000.0)
        if in_flow:
            assert float(s.velocity_at(np.array([2.0]), np.array([0.8]))[0][0]) < -0.05
        else:
            assert np.max(np.abs(s.u)) < 1e-9 and np.max(np.abs(s.w)) < 1e-9
            assert r.discs[0].advance_speed == r.discs[0].sampled_advance_speed == pytest.approx(1.0)


def test_floating_body_in_still_water_feels_its_buoyancy():
    cfg = FlowConfig(length=3.0, height=1.5, cells_x=60, cells_z=30, water_level=0.8, front="wall")
    body = ImmersedBody("box", np.array([(-0.3, -0.2), (0.3, -0.2), (0.3, 0.2), (-0.3, 0.2)]), (1.5, 0.8, 0.0))
    s = FlowSolver(cfg, [body])
    for _ in range(5):  # the first steps settle the mixed cells of the penalised band
        r = s.advance(0.01, [body])
    f = s.fluids
    # half of the 0.6 x 0.4 box is below the level
    assert r.loads["box"].fz == pytest.approx(f.rho_water * f.gravity * 0.6 * 0.2, rel=0.02)
    assert abs(r.loads["box"].fx) < 0.01 * r.loads["box"].fz


@pytest.mark.parametrize(("pose", "match"), [
    ((2.75, 0.8, 0.0), r"reaches x = 3\.050 m, outside the flow domain's x range \[0\.000, 3\.000\] m"),
    ((1.5, 1.205, 0.0), r"reaches z = 1\.405 m, within its load's sampling offset \(0\.100 m\) of the flow "
                        r"domain's top at 1\.500 m"),
])
def test_a_body_past_the_domain_ends_or_at_its_top_is_refused(pose, match):
    cfg = FlowConfig(length=3.0, height=1.5, cells_x=60, cells_z=30, water_level=0.8, front="wall")
    box = np.array([(-0.3, -0.2), (0.3, -0.2), (0.3, 0.2), (-0.3, 0.2)])
    s = FlowSolver(cfg, [ImmersedBody("box", box, (1.5, 0.8, 0.0))])
    s.advance(0.01, [ImmersedBody("box", box, (1.5, 1.195, 0.0))])  # 0.105 m below the top: allowed
    with pytest.raises(BodyOutsideDomain, match=match):
        s.advance(0.01, [ImmersedBody("box", box, pose)])


def test_blow_up_names_step_place_and_field():
    s = _tank()
    s.u[7, 4] = np.nan
    with pytest.raises(FlowBlowUp) as info:
        s.advance(0.01)
    assert info.value.field in ("u", "w", "p", "alpha")
    assert "step 1" in str(info.value) and "x =" in str(info.value) and "z =" in str(info.value)


def test_runaway_velocity_is_a_blow_up():
    s = _tank(max_substeps=5)
    s.u[5:8, 3:5] = 500.0
    with pytest.raises(FlowBlowUp, match="sub-steps"):
        s.advance(0.01)


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"cfl": 0.8}, "cfl"),
        ({"front": "open"}, "front"),
        ({"water_level": 2.0}, "water_level"),
        ({"turbulence": "k-epsilon"}, "turbulence"),
        ({"cells_x": 2}, "cells_x"),
    ],
)
def test_bad_config(kw, match):
    base = {"length": 2.0, "height": 1.0, "cells_x": 20, "cells_z": 10, "water_level": 0.5}
    base.update(kw)
    with pytest.raises(ValueError, match=match):
        FlowConfig(**base)


def test_bad_step_and_disc():
    s = _tank()
    with pytest.raises(ValueError, match="coupling step"):
        s.advance(-0.002)
    with pytest.raises(ValueError, match="axis"):
        DiscInput("d", (1.0, 0.5), (1.0, 1.0), 0.05, 0.2, 10.0)


def test_damping_zones_absorb_motion_but_not_rest():
    cfg = FlowConfig(length=2.0, height=1.0, cells_x=20, cells_z=10, water_level=0.63, front="wall",
                     damping_zones=(0.5, 0.5), damping_rate=50.0)
    s = FlowSolver(cfg)
    for _ in range(10):
        s.advance(0.02)
    assert max(np.abs(s.u).max(), np.abs(s.w).max()) < 1e-8  # still water stays still
    # a sloshing mode decays faster with the zones than without
    def slosh(solver):
        X, Z = solver.grid.cell_coords()
        dz = solver.grid.spacing[1]
        eta = 0.63 + 0.05 * np.cos(np.pi * X / 2.0)
        solver.alpha = np.clip((eta - (Z - 0.5 * dz)) / dz, 0.0, 1.0)
        solver.volume0 = solver.water_volume()
        for _ in range(50):
            solver.advance(0.02)
        return float(np.max(np.abs(solver.u)))
    damped = slosh(FlowSolver(cfg))
    free = slosh(FlowSolver(FlowConfig(length=2.0, height=1.0, cells_x=20, cells_z=10, water_level=0.63, front="wall")))
    assert damped < 0.6 * free  # measured 0.42


def test_still_water_with_the_ramp_stays_still():
    """The penalised ramp plate crossing the free surface holds the rest state (outlet front)."""

    cfg = FlowConfig(length=12.0, height=4.0, cells_x=48, cells_z=16, water_level=2.5,
                     ramp=RampSpec(6.0, 1.0, 25.0, 2.0, 0.4))
    s = FlowSolver(cfg)
    for _ in range(50):
        r = s.advance(0.01)
    assert max(np.abs(s.u).max(), np.abs(s.w).max()) < 1e-6
    assert abs(r.volume_drift) < 1e-9
    # the plate blocks the flow: faces well inside it are (nearly) closed
    assert s._static_phi[1].max() == pytest.approx(1.0)


def test_thin_ramp_is_refused():

    with pytest.raises(ValueError, match="ramp.thickness"):
        FlowConfig(length=12.0, height=4.0, cells_x=48, cells_z=16, water_level=2.5, ramp=RampSpec(6.0, 1.0, 25.0, 2.0, 0.2))


def test_parameter_table_matches_the_config_defaults():
    """The flow.* parameter defaults (egress_msgs_py.params.flow) build exactly FlowConfig()'s defaults."""
    from egress_msgs_py.params import SCHEMA

    values = SCHEMA.defaults()
    assert FlowConfig.from_params(values) == FlowConfig()
    ramp = FlowConfig.from_params(values, (30.0, 2.0, 25.0, 4.0)).ramp
    assert ramp.thickness == values["flow.ramp.thickness"] and ramp.angle_deg == 25.0
    flow_params = [p for p in SCHEMA if p.name.startswith("flow.")]
    assert all("flow" in p.nodes and p.source for p in flow_params)
