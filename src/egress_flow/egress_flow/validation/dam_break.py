"""Validation case ``dam_break``: collapse of a square water column on a dry floor.

A column a x a (a = 0.146 m, the column of Koshizuka & Oka's experiment) stands against the
left wall of a closed tank 5a long and 1.5a high and collapses at t = 0.  The surge front x
(measured from the column's initial right face, the "initial wall") is tracked on the
bottom row of cells as the largest ``x_left + alpha dx`` of cells with alpha > 0.05.

Reference: the measured surge front of a collapsing square column (n^2 = 1) in dimensionless
form Z = (x + a)/a against T = t sqrt(2 g / a), Koshizuka & Oka (1996), "Moving-particle
semi-implicit method for fragmentation of incompressible fluid", Nucl. Sci. Eng. 123, 421-434,
Fig. 5 (experiment), the same scaling as Martin & Moyce (1952), Phil. Trans. R. Soc. A 244,
312-324; the nine points of ``data/koshizuka_oka_1996_surge_front.csv``, transcribed from that
figure as tabulated in PySPH's ``db_exp_data.py``.  Error figure: RMS of Z_sim - Z_ref over the
reference points.  Also reported: the late front speed against Ritter's shallow-water front speed 2 sqrt(g a), an
inviscid upper bound.  ``resolution`` = cells across the column width a.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ..flow_config import FlowConfig
from ..flow_solver import FlowSolver
from .common import Case, Measured, report

A = 0.146

CASE = Case(
    name="dam_break",
    geometry={"column_width_m": A, "column_height_m": A, "tank_length_m": 5 * A, "tank_height_m": 1.5 * A,
              "front_measured_from": "column's initial wall x = a"},
    reference="Koshizuka & Oka 1996, Nucl. Sci. Eng. 123, Fig. 5 (square-column surge front, "
              "Martin & Moyce 1952 scaling); Ritter 1892 front speed 2 sqrt(g a) as an inviscid bound",
    resolution_meaning="cells across the column width a = 0.146 m",
    requirements={"front_rms_Z": 0.25, "volume_drift": 1e-3},
    reference_data="koshizuka_oka_1996_surge_front.csv",
)


def front_position(solver: FlowSolver) -> float:
    """Surge-front x (m) from the column's initial wall x = a, on the bottom row of cells."""
    g = solver.grid
    row = solver.alpha[:, 0]
    wet = np.nonzero(row > 0.05)[0]
    if wet.size == 0:
        return 0.0
    i = wet.max()
    return float(g.nodes(0)[i] + row[i] * g.spacing[0] - A)


def run_case(resolution: int, out: Path, t_end_dimensionless: float = 3.1, dt_couple: float = 0.002) -> dict:
    """Run the collapse to T = t_end_dimensionless; write front.csv, case.json, dam_break.png, result.json."""
    ref = CASE.reference_table()
    cfg = FlowConfig(length=5 * A, height=1.5 * A, cells_x=5 * resolution, cells_z=int(round(1.5 * resolution)),
                     water_level=1.5 * A, front="wall")
    solver = FlowSolver(cfg)
    g = solver.grid
    f = cfg.fluids
    X, Z = g.cell_coords()
    dx, dz = g.spacing
    solver.alpha = np.clip((A - (X - 0.5 * dx)) / dx, 0, 1) * np.clip((A - (Z - 0.5 * dz)) / dz, 0, 1)
    solver.volume0 = solver.water_volume()
    scale = np.sqrt(2.0 * f.gravity / A)
    t_end = t_end_dimensionless / scale
    ts, xs = [0.0], [front_position(solver)]
    drift = 0.0
    wall = time.perf_counter()
    while solver.time < t_end - 1e-12:
        r = solver.advance(min(dt_couple, t_end - solver.time))
        drift = max(drift, abs(r.volume_drift))
        ts.append(solver.time)
        xs.append(front_position(solver))
    wall = time.perf_counter() - wall
    ts_a, xs_a = np.array(ts), np.array(xs)
    z_sim = (np.interp(ref["T"] / scale, ts_a, xs_a) + A) / A
    rms = float(np.sqrt(np.mean((z_sim - ref["Z"]) ** 2)))
    late = ts_a > 0.6 * t_end
    speed = float(np.polyfit(ts_a[late], xs_a[late], 1)[0]) if np.count_nonzero(late) > 2 else float("nan")
    ritter = 2.0 * np.sqrt(f.gravity * A)
    errors = {"front_rms_Z": rms, "late_front_speed_over_ritter": speed / ritter, "volume_drift": drift}

    def draw(ax) -> None:
        ax.plot(ts_a * scale, (xs_a + A) / A, "-", label=f"flow solver ({resolution} cells per a)")
        ax.plot(ref["T"], ref["Z"], "ks", label="experiment (Koshizuka & Oka 1996)")
        ax.set_xlabel("T = t sqrt(2g/a)")
        ax.set_ylabel("Z = (front + a)/a")
        ax.set_title(f"dam break: RMS error in Z {rms:.3f}")

    return report(CASE, Measured(
        resolution=resolution,
        settings={"t_end_dimensionless": t_end_dimensionless, "coupling_step_s": dt_couple, "cfl": cfg.cfl,
                  "turbulence": cfg.turbulence, "surface_tension": cfg.surface_tension},
        errors=errors,
        error=rms,
        passed=CASE.meets(errors),
        wall_time_s=wall,
        tables={"front.csv": (["t_s", "front_m"], [ts_a, xs_a])},
        draw=draw,
    ), out)
