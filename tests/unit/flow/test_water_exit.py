"""A floating box pulled up out of the water through the production coupling: flow advance with its
added-mass operator, then the rigid-body core's implicit added-mass correction (as ``VehicleFlowCoupling`` and the flow
node do), checked for a smooth exit."""

import numpy as np

from egress_flow.flow_config import FlowConfig
from egress_flow.flow_solver import FlowSolver
from egress_flow.immersed import ImmersedBody
from egress_flow.rigid_body import Loads, VehicleBodies
from egress_flow.validation.floating_box import BEACH, BEACH_RATE, DEPTH, TANK_LENGTH, B

DT = 0.005


def _pull_out() -> tuple[np.ndarray, float]:
    """Rows (t, bottom above the still level, heave speed, flow force F_z, heave added mass, acceleration)."""
    res = 8
    cfg = FlowConfig(length=TANK_LENGTH, height=3.0 * B + 0.8, cells_x=12 * res, cells_z=3 * res + 16,  # 3 B of air
                     water_level=DEPTH, front="wall", damping_zones=(BEACH, BEACH), damping_rate=BEACH_RATE)
    m, g = 500.0 * B * B, cfg.fluids.gravity
    poly = np.array([(-B / 2, -B / 2), (B / 2, -B / 2), (B / 2, B / 2), (-B / 2, B / 2)])
    body = VehicleBodies(m, np.full(3, m * B * B / 6), gravity=(0.0, 0.0, -g))
    body.set_state([TANK_LENGTH / 2, 0.0, DEPTH], [1.0, 0.0, 0.0, 0.0], np.zeros(3), np.zeros(3))  # at its draft B/2

    def immersed() -> ImmersedBody:
        return ImmersedBody("box", poly, (body.x[0], body.x[2], 0.0), (body.u[0], body.u[2], body.u[4]))

    solver = FlowSolver(cfg, [immersed()])
    for _ in range(40):  # the still water settles around the floating box
        solver.advance(DT, [immersed()])
    rows, t = [], 0.0
    while body.x[2] - 0.5 * B - DEPTH < 0.6 * B:
        r = solver.advance(DT, [immersed()], measure_added_mass=True)
        a3 = r.added_mass["box"]
        added = np.zeros((6, 6))
        added[np.ix_([0, 2, 4], [0, 2, 4])] = 0.5 * (a3 + a3.T)
        load = r.loads["box"]
        pull = np.array([0.0, 0.0, 2.0 * m * g * min(1.0, t / 0.1)])  # ramped up over 0.1 s to twice the weight
        body.step(DT, Loads(hull_forces=[(np.array([load.fx, 0.0, load.fz]) + pull, body.x.copy())],
                            hull_added_mass=added))
        t += DT
        rows.append((t, body.x[2] - 0.5 * B - DEPTH, body.u[2], load.fz, a3[1, 1], body.hull_acceleration[2]))
        assert t < 1.0, "the box did not leave the water within 1 s"
    return np.array(rows), m * g


def test_a_box_pulled_out_of_the_water_leaves_it_smoothly():
    """Pulled with twice its weight, the box (m = 80 kg/m, added mass 85 kg/m afloat) leaves the water in
    0.4 s: its added mass falls to nothing as the water lets go, the flow force goes from its weight
    (buoyancy) through the suction of the accelerating body to nil, and the acceleration changes by at most
    a quarter of g a step (measured 0.24 g, where the water column under the box breaks away and its
    inertia m + A drops to m within a few steps); an unstable exchange would flip it by several g."""
    rows, weight = _pull_out()
    t, bottom, w, fz, added, acc = rows.T
    assert added[0] > 0.8 * 80.0 and added[-1] < 0.01 * added[0]
    assert fz[0] > 0.95 * weight and abs(fz[-1]) < 0.03 * weight
    assert fz.min() < -0.3 * weight  # the reaction to accelerating the water with it
    assert np.max(np.abs(np.diff(acc))) < 0.35 * 9.81
    assert np.all(np.diff(w[t > 0.1]) > 0.0)  # always speeding up under the net upward pull
    assert acc[-1] > 0.9 * 9.81  # out of the water: (2 m g - m g) / m
