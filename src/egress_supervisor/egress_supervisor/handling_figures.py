"""The handling figures of a run with ``handling.enabled`` (like the ride paper's Figs. 5, 6 and 8), drawn by
``egress report`` beside the time histories:

* ``handling_time_histories.png``: yaw angle and yaw rate, each tyre's lateral force (the paper's L1, R1, L2,
  R2: front left, front right, rear left, rear right), the steering-wheel and road-wheel angles, roll and
  pitch, the lateral acceleration of the hull's CG and the speed, against time;
* ``handling_path.png``: the CG's path over the ground with the path the driver follows and, for the
  ISO 3888-1 double lane change, its lanes, its cones (those struck in red, from the outcome's footprint
  test) and the vehicle's footprint every half second in the course; the lateral scale is stretched.

Roll, pitch and yaw are the hull's Tait-Bryan angles (:func:`egress_msgs_py.frames.roll_pitch_yaw`): roll
positive left side up, pitch positive bow down, yaw positive to the left.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.patches import Polygon, Rectangle

from egress_msgs_py import handling_course
from egress_msgs_py import telemetry as tm
from egress_msgs_py.frames import roll_pitch_yaw

from .handling_outcome import HandlingManoeuvre

if TYPE_CHECKING:
    from .run_data import RunData

HISTORIES = "handling_time_histories.png"
PATH = "handling_path.png"
CAPTIONS = {
    HISTORIES: "yaw angle and rate, each tyre's lateral force (L1, R1, L2, R2 as the ride paper's Fig. 6), the "
               "steering-wheel and road-wheel angles, roll and pitch, lateral acceleration and speed",
    PATH: "the CG's path over the ground with the driver's path and, for the double lane change, the ISO 3888-1 "
          "lanes, cones (struck ones red) and the vehicle's footprint",
}
FOOTPRINT_EVERY_S = 0.5


def tyre_names(params: dict[str, Any]) -> list[str]:
    """The ride paper's tyre names: L/R by side, 1 for the front axle, 2 for the next (by decreasing x)."""
    x, y = np.asarray(params["vehicle.wheel_x_m"]), np.asarray(params["vehicle.wheel_y_m"])
    axles = np.unique(x)[::-1]
    return [f"{'L' if yi >= 0 else 'R'}{int(np.searchsorted(-axles, -xi)) + 1}" for xi, yi in zip(x, y, strict=True)]


def lateral_acceleration(data: RunData) -> np.ndarray:
    """The hull CG's acceleration along the heading's horizontal normal, differenced between steps, m/s²."""
    yaw = roll_pitch_yaw(data.hull_quaternion)[:, 2]
    acc = np.gradient(data.hull_velocity, data.t, axis=0)
    return -np.sin(yaw) * acc[:, 0] + np.cos(yaw) * acc[:, 1]


def _histories(data: RunData, path: Path) -> None:
    from .report import canvas

    p, v = data.params, data.vehicle
    rpy = np.degrees(roll_pitch_yaw(data.hull_quaternion))
    names = tyre_names(p)
    fig = canvas(15.0, 11.0)
    axes = fig.subplots(4, 2, sharex=True).ravel()
    axes[0].plot(data.t, rpy[:, 2], color="k")
    axes[0].set_ylabel("yaw angle (deg)")
    axes[1].plot(data.t, np.gradient(np.unwrap(np.radians(rpy[:, 2])), data.t) * 180 / np.pi, color="k")
    axes[1].set_ylabel("yaw rate (deg/s)")
    for i, name in enumerate(names):
        axes[2].plot(data.t_vehicle, v[tm.LATERAL_FORCE][:, i], lw=1.0, ls="-" if name[0] == "L" else "--", label=name)
    axes[2].set_ylabel("tyre lateral force (N)")
    axes[2].legend(fontsize=8, ncol=4, loc="best")
    sw = np.degrees(v[tm.STEERING_WHEEL_ANGLE][:, 0])
    axes[3].plot(data.t_vehicle, sw, color="k", label="steering wheel")
    axes[3].plot(data.t_vehicle, sw / p["handling.steering_ratio"] * 10, color="tab:blue", ls="--",
                 label="road wheel x 10")
    axes[3].set_ylabel("steer angle (deg)")
    axes[3].legend(fontsize=8, loc="best")
    axes[4].plot(data.t, rpy[:, 0], color="k")
    axes[4].set_ylabel("roll (deg, left side up)")
    axes[5].plot(data.t, rpy[:, 1], color="k")
    axes[5].set_ylabel("pitch (deg, bow down)")
    axes[6].plot(data.t, lateral_acceleration(data), color="k")
    axes[6].set_ylabel("lateral acceleration (m/s²)")
    axes[7].plot(data.t, np.linalg.norm(data.hull_velocity[:, :2], axis=1), color="k", label="hull CG")
    axes[7].axhline(p["handling.target_speed_mps"], color="0.5", ls=":", label="set speed")
    axes[7].set_ylabel("speed (m/s)")
    axes[7].legend(fontsize=8, loc="best")
    for ax in axes:
        ax.grid(True, lw=0.3)
    for ax in axes[-2:]:
        ax.set_xlabel("simulated time t (s)")
    fig.suptitle(f"{data.run_dir.name}: handling, driver '{p['handling.driver']}'")
    fig.savefig(path)


def _path(data: RunData, path: Path) -> None:
    from .report import canvas

    p = data.params
    fig = canvas(15.0, 5.5)
    ax = fig.subplots()
    xy = data.hull_position[:, :2]
    waypoints = handling_course.path_of(p)
    if p["handling.driver"] == "course":
        outcome = HandlingManoeuvre.from_params(p)   # its course checks over the bag's poses: the cones struck
        course = outcome.course
        for lane in course.lanes:
            ax.add_patch(Rectangle((lane.x_start, lane.y_right), lane.x_end - lane.x_start, lane.y_left - lane.y_right,
                                   facecolor="tab:green", alpha=0.12, edgecolor="none"))
        yaw = roll_pitch_yaw(data.hull_quaternion)[:, 2]
        shown = -np.inf
        for t, pos, psi in zip(data.t, data.hull_position, yaw, strict=True):
            corners = outcome.footprint(pos, float(psi))
            outcome.check_course(float(t), pos, float(psi))
            inside = corners[:, 0].max() >= course.x0 and corners[:, 0].min() <= course.x0 + course.length_m
            if inside and t - shown >= FOOTPRINT_EVERY_S:
                ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor="0.4", lw=0.8))
                shown = t
        struck = outcome.struck
        cones = course.cones()
        ax.plot(*cones[~struck].T, "^", color="tab:orange", ms=5, label="cone")
        if struck.any():
            ax.plot(*cones[struck].T, "^", color="tab:red", ms=7, label="cone struck")
        span = (course.x0 - 15.0, course.x0 + course.length_m + 15.0)
        ax.set_xlim(*span)
        keep = (waypoints[:, 0] >= span[0]) & (waypoints[:, 0] <= span[1])
        waypoints = waypoints[keep]
    if waypoints is not None:
        ax.plot(*waypoints.T, color="tab:blue", ls="--", lw=1.0, label="driver's path")
    ax.plot(*xy.T, color="k", lw=1.2, label="hull CG")
    ax.set_xlabel("world x (m)")
    ax.set_ylabel("world y (m)")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8, loc="best")
    if p["handling.driver"] != "course":
        ax.set_aspect("equal", adjustable="datalim")
    fig.suptitle(f"{data.run_dir.name}: path over the ground"
                 + (" (lateral scale stretched)" if p["handling.driver"] == "course" else ""))
    fig.savefig(path)


def draw(data: RunData, out: Path) -> list[str]:
    """Draw the handling figures into ``out`` (created); returns their file names."""
    out.mkdir(parents=True, exist_ok=True)
    _histories(data, out / HISTORIES)
    _path(data, out / PATH)
    return [HISTORIES, PATH]
