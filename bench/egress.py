"""Cost of the wet 25 deg egress to its decision (a benchmark, not a test).

Runs ``scenarios/egress_25deg.yaml`` (recording, as ``egress run`` does) to its decided outcome in one
process and in three, with the flow advanced every coupling step and once per 10-step window
(``flow.window_steps``), on the default grid and on the grid twice as fine in each direction; prints for
each the simulated time to the decision, the wall time of the run, wall over simulated time (below 1:
faster than real time; the target is 2 on the default grid, multi-process, window 1), the outcome and,
as the baseline measured in the same run, the ratio of each run's wall/simulated to the first row's.

    .venv/bin/python bench/egress.py [--grids 1 2] [--windows 1 10] [--modes one three] [--duration S]

The 2x grid takes about five times the default grid's time: expect tens of minutes for the whole table.
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
from pathlib import Path

from egress_msgs_py.params import SCHEMA, read_scenario
from egress_supervisor import launch

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "egress_25deg.yaml"


def one_run(grid: int, window: int, in_process: bool, out: Path, duration: float | None) -> dict:
    base = {**SCHEMA.defaults(), **read_scenario(SCENARIO)}
    overrides = {"flow.window_steps": window,
                 "flow.grid.cells_x": base["flow.grid.cells_x"] * grid,
                 "flow.grid.cells_z": base["flow.grid.cells_z"] * grid}
    prep = launch.prepare(SCENARIO, out, duration=duration, overrides=overrides)
    return launch.run(prep, in_process=in_process)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grids", type=int, nargs="+", default=[1, 2], help="grid refinement factors")
    ap.add_argument("--windows", type=int, nargs="+", default=[1, 10], help="flow windows (coupling steps)")
    ap.add_argument("--modes", nargs="+", default=["three", "one"], choices=["one", "three"],
                    help="'three': the nodes as separate processes (as egress run); 'one': one process")
    ap.add_argument("--duration", type=float, default=None, help="cap on simulated time (s; default the scenario's)")
    args = ap.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; scenario {SCENARIO.name}")
    print(f"{'grid':>4} {'window':>6} {'processes':>9} {'sim s':>7} {'wall s':>7} {'wall/sim':>8} {'ratio':>6}  outcome")
    baseline = None
    with tempfile.TemporaryDirectory() as tmp:
        for grid in args.grids:
            for window in args.windows:
                for mode in args.modes:
                    s = one_run(grid, window, mode == "one", Path(tmp), args.duration)
                    factor = s["wall_time_s"] / s["sim_time_s"] if s["sim_time_s"] else float("nan")
                    baseline = baseline or factor
                    o = s.get("outcome") or {}
                    verdict = f"{s['status']}: climbed {o.get('climbed')}, extent {o.get('max_extent_m', float('nan')):.2f} m"
                    print(f"{grid:>3}x {window:>6} {mode:>9} {s['sim_time_s']:7.2f} {s['wall_time_s']:7.1f} {factor:8.2f} "
                          f"{factor / baseline:6.2f}  {verdict}", flush=True)


if __name__ == "__main__":
    main()
