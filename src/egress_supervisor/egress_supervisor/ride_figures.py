"""The ride paper's figures from a run of the linear ride model (``vehicle.model: linear``, handling off:
a handling run gets :mod:`egress_supervisor.handling_figures`), for ``egress report``:

* ``ride_histories.png`` (as its Figs. 7-8, and heave): on the road, the hull's heave, pitch and roll
  against time with the road under the front wheels of each track, and each wheel's normal force;
* ``transmissibility.png``, for a bounce or a roll sweep: the road under the front wheels to heave and
  pitch (bounce) or roll (roll sweep), ``Y(f) / R(f)`` from the front wheels' first contact with the
  sweep to the end, the response about its final state
  (:func:`~egress_supervisor.ride_response.transmissibility`), with the linear 7-DOF model's
  (:mod:`egress_vehicle.ride_reference`) at the run's mean speed. The road scenarios start at rest in
  their static equilibrium (``init.static``); a start off it would settle into the sweep, and its
  settling would show below about 1.5 Hz;
* ``float_heave.png`` (as its Fig. 9), with the water on: the CG's heave with the free decay fitted over
  its first period and
  the Archimedes equilibrium (:mod:`~egress_supervisor.float_response`), and the water's vertical force
  on the hull against the weight.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from egress_flow.hydrostatics import archimedes_depth
from egress_msgs_py import telemetry as tm
from egress_msgs_py.frames import roll_pitch_yaw
from egress_msgs_py.ramp_profile import RampProfile
from egress_vehicle.ride_reference import RideConfig, RideReference

from .float_response import FIT_SPAN_S, NotADecay, fit_heave_decay
from .report import DPI, canvas
from .ride_response import RideRecord, transmissibility

if TYPE_CHECKING:
    from .run_data import RunData

HISTORIES = "ride_histories.png"
TRANSMISSIBILITY = "transmissibility.png"
FLOAT = "float_heave.png"
SWEEPS = ("bounce_sweep", "roll_sweep")


CAPTIONS = {
    HISTORIES: "heave, pitch and roll of the hull, the road under the front wheels and each tyre's normal force "
               "(as the ride paper's Figs. 7-8)",
    TRANSMISSIBILITY: "transmissibility of the sweep from the road under the front wheels, with the linear "
                      "7-DOF model's (a start off its static equilibrium, init.static false, would show its "
                      "settling below about 1.5 Hz)",
    FLOAT: "the CG's heave with the fitted free decay and the Archimedes equilibrium, and the water's vertical "
           "force on the hull against the weight (as the ride paper's Fig. 9)",
}


def draw_ride_figures(data: RunData, out: Path) -> dict[str, str]:
    """Draw the figures that apply to the run into ``out``: file name -> caption (none unless the linear model)."""
    p = data.params
    if p["vehicle.model"] != "linear" or p["handling.enabled"]:     # a handling run has its own figures
        return {}
    if p["flow.enabled"]:
        float_figure(data, out / FLOAT)
        drawn = [FLOAT]
    else:
        histories_figure(data, out / HISTORIES)
        drawn = [HISTORIES]
        if p["substrate.road.kind"] in SWEEPS:
            transmissibility_figure(RideRecord.from_run(data.run_dir), data.run_dir.name, out / TRANSMISSIBILITY)
            drawn.append(TRANSMISSIBILITY)
    return {name: CAPTIONS[name] for name in drawn}


def histories_figure(data: RunData, path: Path) -> None:
    """Heave, pitch, roll, the road under the front wheels and the wheel loads against time."""
    p = data.params
    roll, pitch, _ = np.degrees(roll_pitch_yaw(data.hull_quaternion)).T
    x = np.asarray(p["vehicle.wheel_x_m"])
    y = np.asarray(p["vehicle.wheel_y_m"])
    front = np.flatnonzero(x == x.max())
    ground = RampProfile.from_params(p)
    road = ground.surface_z(data.wheel_position[:, front, 0], data.wheel_position[:, front, 1]) - ground.foot_z
    fig = canvas(11.0, 9.0)
    axes = fig.subplots(5, 1, sharex=True)
    axes[0].plot(data.t, 1e3 * (data.hull_position[:, 2] - data.hull_position[0, 2]), color="k")
    axes[0].set_ylabel("heave from start (mm)")
    axes[1].plot(data.t, pitch, color="k")
    axes[1].set_ylabel("pitch, nose down (deg)")
    axes[2].plot(data.t, roll, color="k")
    axes[2].set_ylabel("roll (deg)")
    for k, w in enumerate(front):
        axes[3].plot(data.t, 1e3 * road[:, k], label=f"wheel {w} ({'left' if y[w] >= 0 else 'right'})")
    axes[3].set_ylabel("road under the\nfront wheels (mm)")
    axes[3].legend(fontsize=8, loc="upper right")
    loads = data.vehicle[tm.NORMAL_FORCE]
    for w in range(loads.shape[1]):
        axes[4].plot(data.t_vehicle, loads[:, w], lw=0.8, label=f"wheel {w}")
    axes[4].set_ylabel("tyre normal force (N)")
    axes[4].legend(fontsize=8, loc="upper right", ncol=4)
    axes[4].set_xlabel("simulated time t (s)")
    for ax in axes:
        ax.grid(True, lw=0.3)
    fig.suptitle(f"{data.run_dir.name}: ride response ({p['substrate.road.kind']} road)")
    fig.savefig(path, dpi=DPI)


def transmissibility_figure(record: RideRecord, run_name: str, path: Path) -> None:
    """|Y / R_front| of the sweep's body coordinates against the 7-DOF model's."""
    p = record.params
    anti = p["substrate.road.kind"] == "roll_sweep"
    speed = float(np.mean(record.speed))
    ref = RideReference(RideConfig.from_params(p), road_speed_mps=speed)
    top = min(p["substrate.road.sweep_end_hz"], 25.0)
    f = np.linspace(max(p["substrate.road.sweep_start_hz"], 0.3), top, 400)
    model = ref.response(f, ref.track_inputs(f, speed, anti_phase=anti))
    on_road = np.flatnonzero(np.any(record.road != 0.0, axis=1))
    window = slice(max(int(on_road[0]) - 1, 0) if on_road.size else 0, None)   # from the front wheels' first contact
    t, q, front = record.t[window], record.q[window], record.road[window][:, record.front]
    panels = [(2, "roll (rad/m)", front[:, 0])] if anti else [(0, "heave (m/m)", front.mean(axis=1)),
                                                              (1, "pitch (rad/m)", front.mean(axis=1))]
    fig = canvas(9.0, 3.2 * len(panels) + 0.6)
    axes = np.atleast_1d(fig.subplots(len(panels), 1, sharex=True))
    for ax, (j, label, road) in zip(axes, panels):
        ax.semilogy(f, np.abs(transmissibility(t, road, q[:, j] - q[-1, j], f)), color="k",
                    label="nodes (Y/R from the sweep's start, about the final state)")
        ax.semilogy(f, np.abs(model[j]), color="tab:red", ls="--", label="linear 7-DOF model")
        ax.set_ylabel(f"|{label}|")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("excitation frequency (Hz)")
    wheels = "left wheel" if anti else "wheels"
    fig.suptitle(f"{run_name}:\ntransmissibility from the road under the front {wheels} at {speed * 3.6:.1f} km/h",
                 fontsize=10)
    fig.savefig(path, dpi=DPI)


def float_figure(data: RunData, path: Path) -> None:
    """Heave with the fitted decay and Archimedes' equilibrium; the water's vertical force against the weight."""
    p = data.params
    mass = p["vehicle.hull_mass_kg"] + len(p["vehicle.wheel_x_m"]) * p["vehicle.wheel_mass_kg"]
    area = p["hull.length_m"] * p["hull.beam_m"]
    draft = archimedes_depth(mass, area, p["flow.water.density"])
    z_eq = -draft - p["hull.keel_z_m"]     # still water at world z = 0 (flow.domain.z0_m + flow.water_level)
    z_eq += p["flow.domain.z0_m"] + p["flow.water_level"]
    z = data.hull_position[:, 2]
    fig = canvas(10.0, 6.0)
    top, bottom = fig.subplots(2, 1, sharex=True)
    top.plot(data.t, 1e3 * z, color="k", label="hull CG")
    top.axhline(1e3 * z_eq, color="tab:blue", ls=":", label=f"Archimedes equilibrium (draft {draft:.3f} m)")
    try:
        span = data.t <= FIT_SPAN_S
        fit = fit_heave_decay(data.t[span], z[span], period_guess_s=2.0)
        top.plot(data.t, 1e3 * fit(data.t), color="tab:red", ls="--", lw=0.9,
                 label=f"1-DOF decay fitted over the first {FIT_SPAN_S:g} s (period {fit.natural_period_s:.2f} s, "
                       f"ζ {fit.damping_ratio:.2f})")
    except NotADecay:
        pass    # not a decaying oscillation: the heave alone is drawn
    top.set_ylabel("CG height (mm)")
    top.legend(fontsize=8)
    force = data.step["hull_flow_force_N"][:, 2]
    bottom.plot(data.t_step, force, color="tab:blue", label="water's vertical force on the hull")
    bottom.axhline(mass * p["sim.gravity_mps2"], color="k", ls="--", label=f"weight m g ({mass:g} kg)")
    bottom.set_ylabel("force (N)")
    bottom.set_xlabel("simulated time t (s)")
    bottom.legend(fontsize=8)
    for ax in (top, bottom):
        ax.grid(True, lw=0.3)
    fig.suptitle(f"{data.run_dir.name}: heave afloat (hull {p['hull.length_m']:g} m x {p['hull.beam_m']:g} m)")
    fig.savefig(path, dpi=DPI)
