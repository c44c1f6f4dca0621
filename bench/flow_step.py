"""Cost of the flow solver per 2 ms coupling step on the default grid and on grids 2x and 4x finer.

The project's default hull (``hull.*`` parameters: 7.8 m long, 2.1 m deep, 3 m beam), floating
bare at its Archimedes heave and trim for the 30 t vehicle, moves forward at 5 mph (2.235 m/s)
through the default domain with its propeller disc (Table 1 position, both propellers' 5 mph
thrust over the beam) running; each grid advances the same simulated time after a warm-up.
Prints the grid, the settings, milliseconds of wall time per coupling step, cell updates per
second (cells x sub-steps / wall time) and the real-time factor (wall time / simulated time).

Then the whole coupled vehicle swims (``scenarios/swim_5mph.yaml``) through the in-process
lockstep for ``--swim`` seconds once per flow window in ``--windows`` (``flow.window_steps``: 1 is
the flow advanced within every coupling step): its real-time factor, the share of it that is the
flow, and the swim's outcome, so that the window's cost and its effect are read side by side.

With ``--egress``, the coupling step of the wet 25 deg egress (``scenarios/egress_25deg.yaml``:
``VehicleFlowCoupling.advance`` with the scenario's parameters, so the hull's added-mass operator is
measured as the run measures it) on the scenario's 180 x 52 grid and the grids ``--factors`` x finer, the
hull moved at its initial 5 mph towards the ramp with its propellers on (its other motion left out): milliseconds per coupling
step, the median of ``--repeats`` blocks. With ``--against REV`` each block is run alternately with the
flow code of git revision REV (its ``src/`` exported to a temporary directory and put first on the
path of a child process running this script), so that both are measured under the same machine load;
with ``--profile`` the per-function cProfile figures of one block of the present code are printed.

With ``--load-steps``, the prescribed hull is also advanced for 6 s in steps of each given length on
each grid, and its mean load over 3-6 s is printed: how the flow's answer depends on its time step.

Usage: .venv/bin/python bench/flow_step.py [--steps N] [--factors 1 2 4] [--swim S] [--windows 1 10]
       [--load-steps 2 10 20]
       .venv/bin/python bench/flow_step.py --egress [--factors 1 2] [--steps N] [--repeats K] [--against REV]
       [--profile]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np
from revision import exported, run_child

from egress_flow.actuator_disc import DiscInput
from egress_flow.flow_config import FlowConfig
from egress_flow.flow_solver import FlowSolver
from egress_flow.hull_geometry import HullShape, float_equilibrium
from egress_flow.immersed import ImmersedBody
from egress_flow.propeller import OpenWater
from egress_msgs_py.params import SCHEMA

DT_COUPLE = 0.002
SPEED = 5.0 * 0.44704
ROOT = Path(__file__).resolve().parents[1]
EGRESS = ROOT / "scenarios" / "egress_25deg.yaml"


def hull_body(x: float, water: float) -> tuple[ImmersedBody, tuple[float, float], float]:
    """The default hull afloat at x (reference point at its CG) moving at 5 mph; its disc centre (body
    frame) and the disc force per unit span."""
    values = SCHEMA.defaults()
    shape = HullShape.from_params(values)
    eq = float_equilibrium(shape, 30000.0, (0.0, 0.0), values["flow.water.density"])
    body = ImmersedBody("hull", shape.polygon(), (x, water + eq.z_cg, eq.pitch), (SPEED, 0.0, 0.0))
    prop = (values["propeller.x_m"][0], values["propeller.z_m"][0])
    d = 2.0 * values["propeller.tip_radius_m"]
    n = values["propeller.speed_rpm"] / 60.0
    kt = float(OpenWater(values["propeller.pitch_ratio"], values["propeller.blade_area_ratio"],
                         values["propeller.blade_count"]).kt(SPEED / (n * d)))
    thrust = 2.0 * kt * values["flow.water.density"] * n**2 * d**4 / values["hull.beam_m"]
    return body, prop, thrust


def run(factor: int, steps: int, warmup: int, dt: float = DT_COUPLE) -> dict:
    """``steps`` flow advances of ``dt`` each on the grid ``factor`` x finer than the default."""
    base = FlowConfig()
    cfg = dataclasses.replace(base, cells_x=base.cells_x * factor, cells_z=base.cells_z * factor)
    body, prop, thrust = hull_body(8.0, cfg.water_level)
    solver = FlowSolver(cfg, [body])
    x0, z0, th = body.pose
    disc = DiscInput("propellers", (0.0, 0.0), (np.cos(th), -np.sin(th)), 0.05, 0.225, thrust, velocity=(SPEED, 0.0))
    t_sim = 0.0
    subs = 0
    late = []  # hull load (fx, fz, my) per unit span over the second half of the timed advances
    for k in range(warmup + steps):
        pose = (x0 + SPEED * t_sim, z0, th)
        b = dataclasses.replace(body, pose=pose)
        centre = (pose[0] + np.cos(th) * prop[0] + np.sin(th) * prop[1],
                  pose[1] - np.sin(th) * prop[0] + np.cos(th) * prop[1])
        d = dataclasses.replace(disc, centre=tuple(centre))
        if k == warmup:
            t0 = time.perf_counter()
            subs = 0
        r = solver.advance(dt, [b], [d])
        subs += r.substeps
        t_sim += dt
        if k >= warmup + steps // 2:
            hull = r.loads["hull"]
            late.append((hull.fx, hull.fz, hull.my))
    wall = time.perf_counter() - t0
    cells = cfg.cells_x * cfg.cells_z
    return {
        "grid": f"{cfg.cells_x} x {cfg.cells_z} cells of {cfg.length / cfg.cells_x:.4f} x {cfg.height / cfg.cells_z:.4f} m",
        "ms_per_step": 1e3 * wall / steps * DT_COUPLE / dt,
        "cell_updates_per_s": cells * subs / wall,
        "substeps_per_advance": subs / steps,
        "real_time_factor": wall / (steps * dt),
        "drift": r.volume_drift,
        "wet": r.discs[0].wet_fraction,
        "thrust": thrust,
        "late_hull_load": np.mean(late, axis=0),
    }


def egress_setup(factor: int):
    """The wet 25 deg egress's coupling on the grid ``factor`` x its own, and ``advance(n)``: n coupling
    steps with the hull moved at its initial velocity and the propellers on (its other motion left out)."""
    from egress_flow.coupling import CouplingConfig, VehicleFlowCoupling
    from egress_flow.rigid_body import BodiesConfig, VehicleBodies
    from egress_msgs_py.params import read_scenario

    values = read_scenario(EGRESS)
    values["flow.grid.cells_x"] *= factor
    values["flow.grid.cells_z"] *= factor
    p = SCHEMA.validate(values)
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(p))
    coupling = VehicleFlowCoupling(CouplingConfig.from_params(p), bodies)
    on = np.ones(len(p["propeller.x_m"]))
    rpm = np.full(on.shape, p["propeller.speed_rpm"])
    dt = p["sim.dt_s"]

    def advance(n: int) -> None:
        for _ in range(n):
            coupling.advance(bodies, on, rpm)
            bodies.x = bodies.x + dt * bodies.u[0:3]

    return coupling, advance


def egress_coupling(factor: int, steps: int, warmup: int, profile: bool = False) -> float:
    """Wall ms per coupling step of the wet 25 deg egress's coupling (:func:`egress_setup`) on the grid
    ``factor`` x its own (``profile``: also print the cProfile figures)."""
    _, advance = egress_setup(factor)
    advance(warmup)
    if profile:
        import cProfile
        import pstats

        prof = cProfile.Profile()
        prof.enable()
    t0 = time.perf_counter()
    advance(steps)
    wall = time.perf_counter() - t0
    if profile:
        prof.disable()
        pstats.Stats(prof).sort_stats("tottime").print_stats(25)
        pstats.Stats(prof).sort_stats("cumulative").print_stats(r"egress_flow", 30)
    return 1e3 * wall / steps


def egress_bench(factors: list[int], steps: int, repeats: int, against: str | None, profile: bool) -> None:
    """The egress coupling step, this tree against ``against`` (a git revision) block by block."""
    from egress_msgs_py.params import read_scenario

    scenario = read_scenario(EGRESS)
    with exported(against) as old_src:
        for f in factors:
            n = max(10, steps // (f * f))
            new, old = [], []
            for _ in range(repeats):
                new.append(run_child(__file__, ["--egress-child", str(f), str(n)], None)["ms_per_step"])
                if old_src is not None:
                    old.append(run_child(__file__, ["--egress-child", str(f), str(n)], old_src)["ms_per_step"])
            cells = f"{scenario['flow.grid.cells_x'] * f} x {scenario['flow.grid.cells_z'] * f}"
            line = (f"egress coupling x{f} ({cells}), {n} steps x {repeats} blocks: "
                    f"{np.median(new):.2f} ms/step (blocks {', '.join(f'{v:.1f}' for v in new)})")
            if old:
                line += (f"; {against}: {np.median(old):.2f} ms/step (blocks {', '.join(f'{v:.1f}' for v in old)}); "
                         f"ratio {np.median(old) / np.median(new):.2f}")
            print(line, flush=True)
            if profile:
                egress_coupling(f, n, warmup=5, profile=True)


def main() -> None:
    if len(sys.argv) == 4 and sys.argv[1] == "--egress-child":
        factor, steps = int(sys.argv[2]), int(sys.argv[3])
        print(json.dumps({"ms_per_step": egress_coupling(factor, steps, warmup=max(5, steps // 10))}))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200, help="timed coupling steps on the default grid (fewer on finer grids)")
    ap.add_argument("--factors", type=int, nargs="+", default=[1, 2, 4], help="grid refinement factors")
    ap.add_argument("--swim", type=float, default=10.0, help="seconds of coupled swim through the lockstep (0: skip)")
    ap.add_argument("--windows", type=int, nargs="+", default=[1, 10], help="flow windows (coupling steps) of the swims")
    ap.add_argument("--load-steps", type=float, nargs="+", default=[], metavar="MS",
                    help="flow advances (ms) at which to report the hull's mean load over 3-6 s on the --factors grids "
                         "(how the flow's answer depends on its step; default: skip)")
    ap.add_argument("--egress", action="store_true", help="the wet 25 deg egress's coupling step instead (see above)")
    ap.add_argument("--repeats", type=int, default=3, help="--egress: blocks per grid (the median is printed)")
    ap.add_argument("--against", metavar="REV", help="--egress: also the flow code of this git revision, interleaved")
    ap.add_argument("--profile", action="store_true", help="--egress: print cProfile figures of one block")
    args = ap.parse_args()
    if args.egress:
        egress_bench(args.factors, args.steps, args.repeats, args.against, args.profile)
        return
    cfg = FlowConfig()
    print(f"domain {cfg.length} x {cfg.height} m, water depth {cfg.water_level} m, front {cfg.front}, CFL {cfg.cfl}, "
          f"turbulence {cfg.turbulence} (C_s {cfg.c_s}), surface tension {cfg.surface_tension}, "
          f"coupling step {DT_COUPLE * 1e3} ms")
    body, _, thrust = hull_body(8.0, cfg.water_level)
    print(f"default hull (7.8 m, afloat at z_cg {body.pose[1] - cfg.water_level:+.3f} m, trim {body.pose[2]:+.4f} rad) "
          f"at 5 mph, one disc (r 0.225 m) at {thrust:.0f} N/m")
    flow_ms: dict[int, float] = {}
    for f in args.factors:
        steps = max(10, args.steps // (f * f))
        res = run(f, steps, warmup=max(5, steps // 10))
        print(f"x{f}: {res['grid']}: {res['ms_per_step']:.2f} ms/step, {res['cell_updates_per_s']:.3g} cell updates/s, "
              f"{res['substeps_per_advance']:.2f} sub-steps/step, real-time factor {res['real_time_factor']:.2f}, "
              f"volume drift {res['drift']:.1e}, disc wet fraction {res['wet']:.2f}")
        if f == 1:
            flow_ms[1] = res["ms_per_step"]
    for window in sorted(set(args.windows) - {1}):
        res = run(1, max(20, args.steps // window), warmup=5, dt=window * DT_COUPLE)
        flow_ms[window] = res["ms_per_step"]
        print(f"x1 advanced once per {window} coupling steps ({window * DT_COUPLE * 1e3:g} ms): {res['ms_per_step']:.2f} ms "
              f"per coupling step, {res['substeps_per_advance']:.2f} sub-steps per advance, real-time factor "
              f"{res['real_time_factor']:.2f}, volume drift {res['drift']:.1e}")
    for f in args.factors if args.load_steps else []:
        for ms in args.load_steps:
            res = run(f, int(round(6.0 / (ms * 1e-3))), warmup=0, dt=ms * 1e-3)
            fx, fz, my = res["late_hull_load"]
            print(f"x{f} advanced in {ms:g} ms steps for 6 s: hull load over 3-6 s fx {fx / 1e3:.2f} kN/m, "
                  f"fz {fz / 1e3:.2f} kN/m, my {my / 1e3:.2f} kN m/m")
    if args.swim > 0:
        for window in args.windows:
            swim(args.swim, window, flow_ms.get(window))


def swim(seconds: float, window: int, flow_ms: float | None) -> None:
    """The coupled swim through the in-process lockstep (flow + rigid bodies + vehicle solver + ROS)."""
    import tempfile
    from pathlib import Path

    from egress_supervisor import launch

    scenario = Path(__file__).resolve().parents[1] / "scenarios" / "swim_5mph.yaml"
    with tempfile.TemporaryDirectory() as tmp:
        prep = launch.prepare(scenario, tmp, duration=seconds, overrides={"flow.window_steps": window})
        summary = launch.run(prep, in_process=True)
    per_step = summary["wall_time_s"] / summary["steps"] * 1e3
    share = f", flow alone {flow_ms:.2f} ms/step ({flow_ms / per_step:.0%} of it)" if flow_ms else ""
    out = summary["outcome"]
    print(f"coupled swim {scenario.name}, {seconds:g} s, flow window {window} step(s), in-process lockstep: "
          f"{summary['wall_time_s']:.1f} s wall, {per_step:.2f} ms/step, real-time factor "
          f"{summary['wall_time_s'] / summary['sim_time_s']:.2f}{share}; last {out['averaged_over_s']:g} s: mean speed "
          f"{out['mean_speed_mps']:.3f} m/s, mean thrust {out['mean_thrust_N'] / 1e3:.1f} kN, draft {out['draft_m']:.3f} m, "
          f"trim {out['trim_deg']:.2f} deg")


if __name__ == "__main__":
    main()
