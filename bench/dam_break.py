"""Cost of the dam-break validation case per cell and unit simulated time at 20, 40 and 80 cells per column width.

Runs ``egress_flow.validation.dam_break`` (Martin & Moyce's column of height over width n^2 = ``--aspect``
collapsing in a closed 6a x (n^2 + 1/2)a tank, to T = n t sqrt(g / a) = 3) at each resolution in a child
process and prints its wall time (the time-stepping loop alone), the cells, the cost in microseconds per
cell per unit of dimensionless time T and the validation error (RMS of the front against the experiment). With
``--against REV`` each case is also run with the flow code of git revision REV (``bench/revision.py``),
alternately with this tree's, ``--repeats`` times each, and the medians and their ratio are printed (REV must
have the case's ``aspect`` and ``t_end`` options: the square column of earlier revisions was another case).

Usage: .venv/bin/python bench/dam_break.py [--resolutions 20 40 80] [--aspect 1|2] [--repeats 1] [--against REV]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np
from revision import exported, run_child

T_END = 3.0


def case(resolution: int, aspect: int) -> dict:
    """The dam-break case at ``resolution`` cells per column width: wall time, cells, error."""
    from egress_flow.validation import dam_break

    with tempfile.TemporaryDirectory() as tmp:
        res = dam_break.run_case(resolution, Path(tmp), aspect=aspect, t_end=T_END)
    cells = int(np.prod(res["settings"]["cells"]))
    return {"wall_s": res["wall_time_s"], "cells": cells, "rms": res["errors"]["front_rms_Z"]}


def main() -> None:
    if len(sys.argv) == 4 and sys.argv[1] == "--child":
        print(json.dumps(case(int(sys.argv[2]), int(sys.argv[3]))))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolutions", type=int, nargs="+", default=[20, 40, 80], help="cells per column width a")
    ap.add_argument("--aspect", type=int, default=2, help="column height over width n^2, 1 or 2")
    ap.add_argument("--repeats", type=int, default=1, help="runs of each version per resolution (medians printed)")
    ap.add_argument("--against", metavar="REV", help="also the flow code of this git revision, interleaved")
    args = ap.parse_args()
    with exported(args.against) as old_src:
        for n in args.resolutions:
            runs = {"new": [], "old": []}
            for _ in range(args.repeats):
                runs["new"].append(run_child(__file__, ["--child", str(n), str(args.aspect)], None))
                if old_src is not None:
                    runs["old"].append(run_child(__file__, ["--child", str(n), str(args.aspect)], old_src))
            cells = runs["new"][0]["cells"]
            parts = []
            for label, rs in runs.items():
                if not rs:
                    continue
                wall = float(np.median([r["wall_s"] for r in rs]))
                cost = 1e6 * wall / (cells * T_END)
                name = "this tree" if label == "new" else args.against
                parts.append(f"{name}: {wall:.2f} s, {cost:.2f} us per cell per unit T, front RMS {rs[0]['rms']:.3f}")
                runs[label] = cost
            line = f"dam break n^2 = {args.aspect}, {n} cells per a ({cells} cells, T = {T_END}): " + "; ".join(parts)
            if old_src is not None:
                line += f"; cost ratio {runs['old'] / runs['new']:.2f}"
            print(line, flush=True)


if __name__ == "__main__":
    main()
