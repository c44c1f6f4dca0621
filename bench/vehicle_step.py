"""Cost of the Wong vehicle's step (8 wheels) on the dry 25 deg climb (a benchmark, not a test).

Drives the vehicle model (``egress_vehicle.wong_vehicle.WongVehicle``) and the rigid bodies it loads
(``egress_flow.rigid_body.VehicleBodies``) in one loop, as the two nodes do under the lockstep, over the
first ``--seconds`` of ``scenarios/dry_ramp_25deg.yaml`` (the approach, the foot and the slope: every
branch of the tyre and the powertrain), and times the vehicle's step alone: microseconds per step, the
median of ``--repeats`` runs, the first step left out; and the model's start-up: importing the vehicle
model (numba with it), building it and its first step, which loads the compiled kernels from numba's
on-disk cache. With ``--against REV`` each run is repeated with the code of git revision
REV (``bench/revision.py``), alternately with this tree's, and the ratios of the medians are printed; one
short unrecorded run of each tree first fills numba's cache of that tree.

    .venv/bin/python bench/vehicle_step.py [--seconds 3] [--repeats 5] [--against REV]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

from revision import exported, run_child

ROOT = Path(__file__).resolve().parents[1]


def child(seconds: float) -> dict:
    t_start = time.perf_counter()
    from egress_vehicle.node import make_model  # first, so that its start-up includes numba's import
    t_import = time.perf_counter() - t_start

    from egress_flow.rigid_body import BodiesConfig, VehicleBodies
    from egress_msgs_py.params import SCHEMA, read_scenario

    p = SCHEMA.validate(read_scenario(ROOT / "scenarios" / "dry_ramp_25deg.yaml"))
    t0 = time.perf_counter()
    model = make_model(p)
    start_up = t_import + time.perf_counter() - t0
    bodies = VehicleBodies.from_config(BodiesConfig.from_params(p))
    dt_ns = int(round(p["sim.dt_s"] * 1e9))
    dt = dt_ns * 1e-9
    spent, steps = 0.0, int(round(seconds / dt))
    for k in range(steps):
        states = bodies.body_states(k * dt_ns, k)
        t0 = time.perf_counter()
        loads, _ = model.step(states, dt)
        if k == 0:  # the first step loads the compiled kernels it calls: start-up, not the step's cost
            start_up += time.perf_counter() - t0
        else:
            spent += time.perf_counter() - t0
        bodies.step(dt, loads)
    end = bodies.body_states(steps * dt_ns, steps)
    return {"us_per_step": spent / (steps - 1) * 1e6, "start_up_s": start_up, "steps": steps,
            "x_m": float(end.hull_position[0])}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3.0, help="simulated time of each run, s")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--against", default=None, metavar="REV", help="also time git revision REV, alternately")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.seconds)))
        return
    with exported(args.against) as old_src:
        trees = [("this tree", None)] + ([(args.against, old_src)] if args.against else [])
        times: dict[str, list[float]] = {name: [] for name, _ in trees}
        start_up: dict[str, list[float]] = {name: [] for name, _ in trees}
        where: dict[str, float] = {}
        for _, src in trees:  # unrecorded: compiles what numba's cache lacks (an exported tree has none)
            run_child(__file__, ["--child", "--seconds", "0.01"], src)
        for _ in range(args.repeats):
            for name, src in trees:
                r = run_child(__file__, ["--child", "--seconds", str(args.seconds)], src)
                times[name].append(r["us_per_step"])
                start_up[name].append(r["start_up_s"])
                where[name] = r["x_m"]
    print(f"Wong vehicle step, dry 25 deg climb, {args.seconds:g} s simulated, median of {args.repeats}:")
    for name, _ in trees:
        print(f"  {name:>12}: {statistics.median(times[name]):7.1f} us/step  (runs: "
              f"{', '.join(f'{t:.0f}' for t in times[name])}; hull x at the end {where[name]:.6f} m)")
    for name, _ in trees:
        print(f"  {name:>12}: start-up {statistics.median(start_up[name]):.3f} s  (runs: "
              f"{', '.join(f'{t:.3f}' for t in start_up[name])})")
    if args.against:
        for label, figures in (("step", times), ("start-up", start_up)):
            ratio = statistics.median(figures[args.against]) / statistics.median(figures["this tree"])
            print(f"  {label}, {args.against} / this tree: {ratio:.2f}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
