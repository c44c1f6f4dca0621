"""Validation case ``radiation``: a half-immersed circular cylinder heaved or swayed harmonically over frequencies.

The forced-oscillation test of 2-D radiation theory (Vugts 1968's experiments; Ursell 1949's theory): the
cylinder of ``heave_decay`` (R = 0.0762 m, its 96-vertex polygon) is held with its centre on the still
level and moved in one mode (``mode``: heave or sway), s(t) = a r(t) sin(omega t) with a = 0.1 R and r(t) a
half-cosine ramp from 0 to 1 over the first period, at each of :data:`FREQUENCIES` of K R = omega^2 R / g
from 0.3 to 2.  The flow solver takes the motion (the pose and velocity of each coupling step,
:class:`~egress_flow.immersed.ImmersedBody`) and returns the force along it, F(t), the step's time
average, assigned to the step's midpoint.  Over whole periods after two (the ramp's and one more for the
start transient) the least-squares fit::

    F(t) = F_0 + c_s sin(omega t) + c_c cos(omega t)

is the linear model F = F_0 - A s'' - B s' - C s with s = a sin(omega t) and the hydrostatic restoring of
the waterline beam, C = 2 rho g R in heave (0 in sway), so::

    A = (c_s / a + C) / omega^2,      B = -c_c / (omega a),

reported as A / (rho pi R^2 / 2) and B / (rho omega pi R^2 / 2) against the multipole solution by
Ursell's method (:mod:`.ursell`, heave and sway) and, in heave, the fit of Faltinsen's (1990) graph of
``heave_decay``.
Two wave probes midway between the cylinder and the damping zones give the radiated wave amplitude over
the motion's amplitude (the free-surface height's fitted first harmonic), against Ursell's.

The tank of each frequency is sized in its deep-water wavelength lambda = 2 pi g / omega^2 (:func:`tank`):
water max(lambda / 2, 3 D) deep (tanh(k h) > 0.996), the cylinder max(lambda / 2, 3 D) from the inner edge
of each damping zone, the zones max(lambda, 3 D) long at the tank's ends with a rate of 2 omega at the walls
(as ``heave_decay``'s), 1.5 D of air.  The radiated waves are absorbed there; whether what they reflect
reaches the cylinder within the fit is checked by fitting the first and the second half of the fitted
periods apart (``window_change``: the largest change of either coefficient between them, relative to the
Ursell added mass): a reflection arriving during the fit changes the later half's coefficients.

Error figures: the largest relative error of A over the frequencies (``added_mass_rel_error``, the case's
error) and of B (``damping_rel_error``), the largest absolute error of each in its normalisation, the wave
amplitude's relative errors and ``window_change``.  Requirements in docs/flow.md ("radiation").
``resolution`` = cells across the diameter D.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from ..flow_config import FlowConfig
from ..flow_solver import FlowSolver
from ..fluids import Fluids
from ..immersed import ImmersedBody
from .common import Case, Measured, report
from .heave_decay import POLYGON_VERTICES, REFERENCE_FILE, D, R, circle
from .ursell import MODES, coefficients

FREQUENCIES = (0.3, 0.6, 1.0, 1.5, 2.0)
"""K R = omega^2 R / g of the runs, from long waves (lambda = 21 R) to short ones (3.1 R): the heave added
mass passes its minimum (near 0.8) and the heave damping falls by a factor of ten; the sway added mass
falls from its maximum (1.3) to near its minimum (0.19)."""

AMPLITUDE = 0.1 * R
"""Amplitude of the motion (m): small enough that the waterline beam changes by 0.5 % in heave (the restoring
force stays linear to that) and the radiated waves stay below a third of the breaking steepness (k a_wave
= K R (a_wave / a) a / R at most 0.17 in heave, 0.31 in sway, at K R = 2), large enough that the waves
(a_wave from 0.4 a to 1.6 a) span a fair part of a cell (0.4 a / h = 0.16 at 8 cells per D)."""

FIT_PERIODS = 4
"""Periods of the fit, after the ramp's period and one more (whole periods: sin, cos and 1 orthogonal)."""

START_PERIODS = 2
"""Periods before the fit: the ramp's and one more, over which the start transient of the radiation dies
out (the fit's two halves agree to ``window_change``)."""

STEPS_PER_PERIOD = 80
"""Coupling steps per period (the step's time average is the midpoint value to (omega dt)^2 / 24 = 3e-4)."""

CASE = Case(
    name="radiation",
    geometry={"radius_m": R, "amplitude_m": AMPLITUDE, "frequencies_KR": list(FREQUENCIES),
              "tank": "per frequency in its wavelength lambda: water, open water either side and air "
                      "max(lambda/2, 3D), max(lambda/2, 3D), 1.5D; damping zones max(lambda, 3D) at 2 omega"},
    reference="the multipole solution for the semicircle in deep water by Ursell's (1949) method, heave and its "
              "antisymmetric counterpart in sway (and, in heave, Faltinsen 1990's graph, fitted)",
    resolution_meaning="cells across the cylinder diameter D = 0.1524 m",
    requirements={"added_mass_rel_error": 0.15, "damping_rel_error": 0.15},
    reference_data=(REFERENCE_FILE,),
)


def tank(k_r: float, gravity: float, reach: float = 1.0) -> dict[str, float]:
    """The tank of a frequency (m): length, height, water depth, damping zone and the rate at its walls (1/s);
    ``reach`` scales the open water either side and the zones (the check of what the zones reflect)."""
    lam = 2.0 * math.pi * R / k_r
    zone, gap, depth = reach * max(lam, 3.0 * D), reach * max(0.5 * lam, 3.0 * D), max(0.5 * lam, 3.0 * D)
    omega = math.sqrt(k_r * gravity / R)
    return {"length": 2.0 * (zone + gap), "height": depth + 1.5 * D, "water_depth": depth, "damping_zone": zone,
            "damping_rate": 2.0 * omega, "wavelength": lam}


def faltinsen(k_r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The fit of Faltinsen's graph (``heave_decay``'s data file): A33 / (rho A) and B33 / (rho omega A)."""
    c = CASE.reference_table(REFERENCE_FILE)
    a_p, a_q, a_r, b_p, b_q, b_r = (float(c[k][0]) for k in ("a_p", "a_q", "a_r", "b_p", "b_q", "b_r"))
    return a_q * np.exp(-a_p * k_r) / k_r**a_r, b_q * np.exp(-b_p * k_r**b_r)


def waves_damping(k_r: np.ndarray, wave_ratio: np.ndarray) -> np.ndarray:
    """B / (rho omega pi R^2 / 2) that the two radiated wave trains of amplitude ratio ``wave_ratio`` carry
    away: 2 (wave_ratio / K R)^2 / pi (the energy balance of :mod:`.ursell`)."""
    return 2.0 * (np.asarray(wave_ratio) / np.asarray(k_r)) ** 2 / np.pi


def harmonic(t: np.ndarray, y: np.ndarray, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """c_s and c_c of the least-squares fit y = c_0 + c_s sin(omega t) + c_c cos(omega t) (y: one column or more)."""
    basis = np.column_stack([np.ones_like(t), np.sin(omega * t), np.cos(omega * t)])
    (_, c_s, c_c), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return c_s, c_c


def fit_coefficients(t: np.ndarray, force: np.ndarray, omega: float, amplitude: float, stiffness: float,
                     area: float, rho: float) -> tuple[float, float]:
    """A / (rho area) and B / (rho omega area) from the force's first harmonic (:func:`harmonic`)."""
    c_s, c_c = harmonic(t, force, omega)
    a = (c_s / amplitude + stiffness) / omega**2
    b = -c_c / (omega * amplitude)
    return float(a / (rho * area)), float(b / (rho * omega * area))


def motion(t: float, omega: float, amplitude: float) -> float:
    """The prescribed motion: the half-cosine ramp over the first period times a sin(omega t)."""
    ramp = 0.5 * (1.0 - math.cos(0.5 * omega * t)) if omega * t < 2.0 * math.pi else 1.0
    return amplitude * ramp * math.sin(omega * t)


def run_frequency(k_r: float, resolution: int, mode: str = "heave", amplitude: float = AMPLITUDE,
                  reach: float = 1.0, depth: float = 0.0) -> dict:
    """Move the cylinder in ``mode`` at K R = ``k_r``; returns the force series and the fitted coefficients.

    ``amplitude``, the tank's ``reach`` (:func:`tank`) and ``depth``, the centre's depth below the still
    level (0: half immersed; the water that much deeper), other than the case's are the checks of
    docs/flow.md; a cylinder deeper than R has no waterline and no restoring force.
    """
    if mode not in MODES:
        raise ValueError(f"mode {mode!r} is not allowed: expected one of {', '.join(MODES)}")
    if not (math.isfinite(depth) and depth >= 0.0):
        raise ValueError(f"depth {depth!r} is not allowed: expected a finite number >= 0 (m)")
    t_k = tank(k_r, Fluids().gravity, reach)
    level = t_k["water_depth"] + depth
    cfg = FlowConfig(length=t_k["length"], height=t_k["height"] + depth,
                     cells_x=round(t_k["length"] / D * resolution),
                     cells_z=round((t_k["height"] + depth) / D * resolution), water_level=level, front="wall",
                     damping_zones=(t_k["damping_zone"],) * 2, damping_rate=t_k["damping_rate"])
    f = cfg.fluids
    omega = math.sqrt(k_r * f.gravity / R)
    period = 2.0 * math.pi / omega
    dt = period / STEPS_PER_PERIOD
    heaving = mode == "heave"
    poly = circle()
    x_c, z_c = 0.5 * cfg.length, cfg.water_level - depth
    solver = FlowSolver(cfg, [ImmersedBody("cylinder", poly, (x_c, z_c, 0.0))])
    steps = (START_PERIODS + FIT_PERIODS) * STEPS_PER_PERIOD
    gap = 0.5 * cfg.length - t_k["damping_zone"]
    probes = x_c + np.array([-1.0, 1.0]) * 0.5 * (R + gap)
    ts, forces, levels = [], [], []
    for n in range(steps):
        s0, s1 = motion(n * dt, omega, amplitude), motion((n + 1) * dt, omega, amplitude)
        v = (s1 - s0) / dt
        pose, velocity = ((x_c, z_c + s0, 0.0), (0.0, v, 0.0)) if heaving else ((x_c + s0, z_c, 0.0), (v, 0.0, 0.0))
        r = solver.advance(dt, [ImmersedBody("cylinder", poly, pose, velocity)])
        ts.append((n + 0.5) * dt)
        load = r.loads["cylinder"]
        forces.append(load.fz if heaving else load.fx)
        levels.append(solver.free_surface_z(probes) - cfg.water_level)
    t_a, f_a = np.array(ts), np.array(forces)
    beam = 2.0 * math.sqrt(max(R * R - depth * depth, 0.0))  # the waterline's
    area, stiffness = 0.5 * math.pi * R * R, f.rho_water * f.gravity * beam if heaving else 0.0
    start = START_PERIODS * STEPS_PER_PERIOD
    half = FIT_PERIODS // 2 * STEPS_PER_PERIOD
    args = (omega, amplitude, stiffness, area, f.rho_water)
    whole = fit_coefficients(t_a[start:], f_a[start:], *args)
    early = fit_coefficients(t_a[start:start + half], f_a[start:start + half], *args)
    late = fit_coefficients(t_a[start + half:], f_a[start + half:], *args)
    t_end = np.arange(1, steps + 1) * dt  # the levels are those at each step's end
    eta = np.array(levels)[start:]
    wave_ratio = float(np.mean(np.hypot(*harmonic(t_end[start:], eta, omega)))) / amplitude
    return {"k_r": k_r, "omega": omega, "period_s": period, "added_mass": whole[0], "damping": whole[1],
            "early": early, "late": late, "wave_amplitude_ratio": wave_ratio, "t_s": t_a, "force_Npm": f_a, "tank": t_k,
            "cells": cfg.cells_x * cfg.cells_z, "volume_drift": r.volume_drift}


def run_case(resolution: int, out: Path, mode: str = "heave", frequencies: tuple[float, ...] = FREQUENCIES) -> dict:
    """Move the cylinder in ``mode`` (heave or sway) at each of ``frequencies`` (K R); write coefficients.csv,
    the force series of each frequency, radiation.png and result.json."""
    wall = time.perf_counter()
    runs = [run_frequency(k, resolution, mode) for k in frequencies]
    wall = time.perf_counter() - wall
    kr = np.array([r["k_r"] for r in runs])
    a_cfd, b_cfd = np.array([r["added_mass"] for r in runs]), np.array([r["damping"] for r in runs])
    w_cfd = np.array([r["wave_amplitude_ratio"] for r in runs])
    ursell = [coefficients(k, mode) for k in kr]
    a_ref, b_ref, w_ref = (np.array([u[key] for u in ursell]) for key in ("added_mass", "damping", "wave_amplitude_ratio"))
    window = max(max(abs(r["early"][i] - r["late"][i]) for i in (0, 1)) / a for r, a in zip(runs, a_ref))
    errors = {
        "added_mass_rel_error": float(np.max(np.abs(a_cfd - a_ref) / a_ref)),
        "damping_rel_error": float(np.max(np.abs(b_cfd - b_ref) / b_ref)),
        "added_mass_abs_error": float(np.max(np.abs(a_cfd - a_ref))),
        "damping_abs_error": float(np.max(np.abs(b_cfd - b_ref))),
        "added_mass_rel_errors": [float(e) for e in (a_cfd - a_ref) / a_ref],
        "damping_rel_errors": [float(e) for e in (b_cfd - b_ref) / b_ref],
        "wave_amplitude_rel_errors": [float(e) for e in (w_cfd - w_ref) / w_ref],
        "damping_from_waves": [float(b) for b in waves_damping(kr, w_cfd)],
        "window_change": float(window),
    }
    curve = np.linspace(0.1, 2.5, 97)
    ref_curve = [coefficients(k, mode) for k in curve]
    a_curve, b_curve = (np.array([u[key] for u in ref_curve]) for key in ("added_mass", "damping"))
    a_flt, b_flt = faltinsen(kr) if mode == "heave" else (np.full(kr.shape, np.nan),) * 2
    symbol = "33" if mode == "heave" else "22"

    def draw(ax) -> None:
        ax.plot(curve, a_curve, "k-", label=f"Ursell multipoles A{symbol} / (rho pi R^2 / 2)")
        ax.plot(curve, b_curve, "k--", label=f"Ursell multipoles B{symbol} / (rho omega pi R^2 / 2)")
        if mode == "heave":
            fa, fb = faltinsen(curve)
            ax.plot(curve, fa, ":", color="0.5", label="Faltinsen (1990), fitted: A33, B33")
            ax.plot(curve, fb, ":", color="0.5")
        ax.plot(kr, a_cfd, "o", color="C0", label=f"flow solver A{symbol} ({resolution} cells per D)")
        ax.plot(kr, b_cfd, "s", color="C3", label=f"flow solver B{symbol} ({resolution} cells per D)")
        ax.set_xlabel("K R = omega^2 R / g")
        ax.set_ylabel("coefficient")
        ax.set_ylim(0.0, 1.6)
        ax.set_title(f"forced {mode}, a = {AMPLITUDE / R:.1f} R: worst A{symbol} "
                     f"{100 * errors['added_mass_rel_error']:.0f} %, B{symbol} {100 * errors['damping_rel_error']:.0f} %")

    tables = {"coefficients.csv": (
        ["KR", "added_mass", "damping", "wave_amplitude_ratio", "ursell_added_mass", "ursell_damping",
         "ursell_wave_amplitude_ratio", "faltinsen_added_mass", "faltinsen_damping", "added_mass_early",
         "added_mass_late", "damping_early", "damping_late"],
        [kr, a_cfd, b_cfd, w_cfd, a_ref, b_ref, w_ref, a_flt, b_flt,
         *(np.array([r[w][i] for r in runs]) for i in (0, 1) for w in ("early", "late"))])}
    for r in runs:
        tables[f"force_KR{r['k_r']:g}.csv"] = (["t_s", "force_Npm", "motion_m"],
                                               [r["t_s"], r["force_Npm"], [motion(t, r["omega"], AMPLITUDE)
                                                                          for t in r["t_s"]]])
    return report(CASE, Measured(
        resolution=resolution,
        settings={"mode": mode, "amplitude_m": AMPLITUDE, "start_periods": START_PERIODS, "fit_periods": FIT_PERIODS,
                  "steps_per_period": STEPS_PER_PERIOD, "polygon_vertices": POLYGON_VERTICES,
                  "tanks": {f"{r['k_r']:g}": r["tank"] for r in runs},
                  "cells": {f"{r['k_r']:g}": r["cells"] for r in runs}},
        errors=errors,
        error=errors["added_mass_rel_error"],
        passed=CASE.meets(errors),
        wall_time_s=wall,
        tables=tables,
        draw=draw,
        extra={"mode": mode, "frequencies_KR": kr, "added_mass": a_cfd, "damping": b_cfd, "wave_amplitude_ratio": w_cfd,
               "ursell_added_mass": a_ref, "ursell_damping": b_ref, "ursell_wave_amplitude_ratio": w_ref,
               **({"faltinsen_added_mass": a_flt, "faltinsen_damping": b_flt} if mode == "heave" else {}),
               "volume_drift": max(abs(r["volume_drift"]) for r in runs)},
    ), out)
