"""Cost of the wet 25 deg egress to its decision (a benchmark, not a test).

Runs ``scenarios/egress_25deg.yaml`` (recording, as ``egress run`` does) to its decided outcome in one
process and in three, with the flow advanced every coupling step and once per 10-step window
(``flow.window_steps``), on the default grid and on the grid twice as fine in each direction; prints for
each the simulated time to the decision, the wall time of the run, wall over simulated time (below 1:
faster than real time), the outcome and, as the baseline measured in the same run, the ratio of each
run's wall/simulated to the first row's. With ``--against REV`` each run is also made with the code of git
revision REV (its ``src/`` exported, first on the path of a child process and of the nodes it starts, its
own parameter defaults), alternately with this tree's, and the row gives both and new / old; a short
untimed run of each tree first fills that tree's compiled-kernel cache, so neither pays its compilation.

    .venv/bin/python bench/egress.py [--grids 1 2] [--windows 1 10] [--modes one three] [--duration S] [--against REV]

The 2x grid takes about five times the default grid's time: expect tens of minutes for the whole table.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
from pathlib import Path

from revision import exported, run_child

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


def verdict(s: dict) -> str:
    """A run's status, outcome and extent in a few words."""
    o = s.get("outcome") or {}
    return f"{s['status']}: climbed {o.get('climbed')}, extent {o.get('max_extent_m', float('nan')):.2f} m"


def factor(s: dict) -> float:
    """Wall over simulated time of a run."""
    return s["wall_time_s"] / s["sim_time_s"] if s["sim_time_s"] else float("nan")


def main() -> None:
    if sys.argv[1:2] == ["--child"]:  # one run, for --against: grid window mode
        grid, window, mode = int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
        duration = float(sys.argv[5]) if len(sys.argv) > 5 else None
        with tempfile.TemporaryDirectory() as tmp:
            s = one_run(grid, window, mode == "one", Path(tmp), duration)
        print(json.dumps({k: s[k] for k in ("status", "sim_time_s", "wall_time_s", "outcome")}))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grids", type=int, nargs="+", default=[1, 2], help="grid refinement factors")
    ap.add_argument("--windows", type=int, nargs="+", default=[1, 10], help="flow windows (coupling steps)")
    ap.add_argument("--modes", nargs="+", default=["three", "one"], choices=["one", "three"],
                    help="'three': the nodes as separate processes (as egress run); 'one': one process")
    ap.add_argument("--duration", type=float, default=None, help="cap on simulated time (s; default the scenario's)")
    ap.add_argument("--against", default=None, metavar="REV", help="also run the code of git revision REV, alternately")
    args = ap.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; scenario {SCENARIO.name}")
    old_cols = f" {'old wall':>8} {'old w/s':>7} {'new/old':>7}" if args.against else ""
    head = f"{'grid':>4} {'window':>6} {'processes':>9} {'sim s':>7} {'wall s':>7} {'wall/sim':>8} {'ratio':>6}"
    print(f"{head}{old_cols}  outcome")
    baseline = None
    with exported(args.against) as old_src, tempfile.TemporaryDirectory() as tmp:
        if old_src is not None:  # an untimed short run of each tree first compiles its kernels into its cache
            for src in (None, old_src):
                run_child(__file__, ["--child", "1", "1", "one", "0.1"], src)
        for grid in args.grids:
            for window in args.windows:
                for mode in args.modes:
                    if old_src is None:
                        s = one_run(grid, window, mode == "one", Path(tmp), args.duration)
                    else:
                        child = ["--child", str(grid), str(window), mode] + ([str(args.duration)] if args.duration else [])
                        s = run_child(__file__, child, None)
                        old = run_child(__file__, child, old_src)
                    baseline = baseline or factor(s)
                    line = (f"{grid:>3}x {window:>6} {mode:>9} {s['sim_time_s']:7.2f} {s['wall_time_s']:7.1f} {factor(s):8.2f} "
                            f"{factor(s) / baseline:6.2f}")
                    if old_src is not None:
                        line += f" {old['wall_time_s']:8.1f} {factor(old):7.2f} {factor(s) / factor(old):7.2f}"
                        line += f"  {verdict(s)}; old {verdict(old)}"
                    else:
                        line += f"  {verdict(s)}"
                    print(line, flush=True)


if __name__ == "__main__":
    main()
