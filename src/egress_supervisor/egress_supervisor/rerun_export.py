"""Convert a recorded bag to a Rerun recording (``.rrd``): bodies in 3-D, time histories as plots.

View it with ``rerun FILE.rrd`` (or ``rerun --web-viewer FILE.rrd``). The timeline ``sim_time``
is the lockstep time. Entities:

* ``world/hull`` (transform of the hull CG) with ``world/hull/body`` (a box: the flow's hull, ``hull.*``, with
  the water on; without it the wheel layout's extent, drawing only), ``world/wheels`` (wheel centres, drawn
  with the tyre radius), ``world/substrate`` (the ramp profile with the road of each wheel track, at each
  track's y, :func:`substrate_strips`) and, for a handling run, ``world/course`` (the driver's path and the
  double lane change's cones, :func:`course_geometry`);
* ``plots/hull/*`` (speed, heave, lateral position, roll, pitch, yaw) and ``plots/wheels/*`` (every per-wheel telemetry channel);
* with the water on, at every flow-telemetry message: ``flow/alpha`` (an image of the water fraction,
  water blue and air white as in ``egress report``'s free-surface figure, one pixel per telemetry pixel,
  z up) and ``flow/free_surface`` (the free surface as line strips in that image's pixel coordinates,
  so a 2-D view of ``flow`` overlays them).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr

from egress_msgs_py import handling_course, topics
from egress_msgs_py.frames import roll_pitch_yaw
from egress_msgs_py.ramp_profile import RampProfile

from . import bag
from .report import WATER_RGB
from .run_data import FlowFrame, body_states, channels, flow_frames, run_params

SUBSTRATE_SPACING_M = 0.05
"""Spacing of the substrate strips' points: a tenth of the shortest road wavelength of the ride sweeps
(20 Hz at 70 km/h is 0.97 m), so a drawn road shows its waves."""


def water_image(frame: FlowFrame) -> np.ndarray:
    """The water fraction as an RGB image (rows from the top of the domain down, columns along x), uint8."""
    a = np.clip(frame.alpha.T[::-1], 0.0, 1.0)[..., None]
    return np.round(255.0 * ((1.0 - a) + a * np.asarray(WATER_RGB))).astype(np.uint8)


def surface_strips(frame: FlowFrame) -> list[np.ndarray]:
    """The free surface in the pixel coordinates of :func:`water_image`, one strip per run of wet columns."""
    dx, dz = frame.x[1] - frame.x[0], frame.z[1] - frame.z[0]
    col = (frame.surface_x - (frame.x[0] - dx / 2)) / dx
    row = ((frame.z[-1] + dz / 2) - frame.surface_z) / dz
    wet = np.isfinite(row)
    breaks = np.flatnonzero(np.diff(wet.astype(int))) + 1
    return [np.column_stack([c, r]) for c, r, w in zip(np.split(col, breaks), np.split(row, breaks),
                                                        np.split(wet, breaks)) if w[0] and c.size > 1]


def hull_box(params: dict[str, Any]) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """(centre, half sizes) of the hull's box in the hull frame, m: the flow's hull (``hull.*``) with the
    water on; without it the extent of the wheel layout (wheel centres to tyre tops), for drawing only."""
    if params["flow.enabled"]:
        length, beam, depth = params["hull.length_m"], params["hull.beam_m"], params["hull.depth_m"]
        return ((params["hull.stern_x_m"] + length / 2, 0.0, params["hull.keel_z_m"] + depth / 2),
                (length / 2, beam / 2, depth / 2))
    r = params["vehicle.wheel_radius_m"]
    x, y, z = (np.asarray(params[f"vehicle.wheel_{a}_m"], dtype=float) for a in "xyz")
    lo = np.array([x.min() - r, y.min(), z.min()])
    hi = np.array([x.max() + r, y.max(), max(z.max() + r, 0.0)])
    return tuple((0.5 * (lo + hi)).tolist()), tuple((0.5 * (hi - lo)).tolist())


def substrate_strips(params: dict[str, Any], ramp: RampProfile, x_lo: float, x_hi: float) -> list[np.ndarray]:
    """The substrate ``ramp`` (the run's, with its road) under each wheel track between world x_lo and x_hi:
    one (k, 3) strip per distinct wheel y (:meth:`~egress_msgs_py.ramp_profile.RampProfile.surface_z`)."""
    xs = np.linspace(x_lo, x_hi, max(2, int(np.ceil((x_hi - x_lo) / SUBSTRATE_SPACING_M)) + 1))
    tracks = sorted(set(float(y) for y in params["vehicle.wheel_y_m"])) or [0.0]
    return [np.column_stack([xs, np.full_like(xs, y), ramp.surface_z(xs, y)]) for y in tracks]


def course_geometry(params: dict[str, Any], ramp: RampProfile) -> tuple[np.ndarray | None, np.ndarray | None]:
    """(the driver's path, the cones) of a handling run as (k, 3) world points on the run's substrate
    ``ramp``, or None each (a step steer has no path; only the double lane change has cones)."""
    if not params.get("handling.enabled"):
        return None, None
    path = handling_course.path_of(params)
    cones = (handling_course.DoubleLaneChange.from_params(params).cones()
             if params["handling.driver"] == "course" else None)

    def on_ground(xy: np.ndarray | None) -> np.ndarray | None:
        if xy is None:
            return None
        return np.column_stack([xy, ramp.surface_z(xy[:, 0], xy[:, 1])])

    return on_ground(path), on_ground(cones)


def export(bag_dir: str | Path, out: str | Path | None = None) -> Path:
    """Write ``out`` (default ``<bag>/run.rrd``) from the bag at ``bag_dir``; returns its path.

    Raises:
        bag.BagError: the bag cannot be read or holds no body states.
    """
    bag_dir = Path(bag_dir)
    out = Path(out) if out else bag_dir / "run.rrd"
    states = body_states(bag_dir)
    if not states:
        raise bag.BagError(f"'{bag_dir}' holds no {topics.BODY_STATES} messages to show")
    t_tel, telemetry = channels(bag_dir, topics.VEHICLE_TELEMETRY)
    params = run_params(bag_dir) if (bag_dir / "params.yaml").exists() else {}
    t = np.array([s.stamp_ns for s in states]) * 1e-9
    times = [rr.TimeColumn("sim_time", duration=t)]
    rec = rr.RecordingStream("egress", recording_id=bag_dir.name)
    rec.save(out)

    pos = np.array([s.hull_position for s in states])
    quat_wxyz = np.array([s.hull_quaternion for s in states])
    rec.send_columns("world/hull", indexes=times,
                     columns=rr.Transform3D.columns(translation=pos, quaternion=quat_wxyz[:, [1, 2, 3, 0]]))
    if params:
        centre, half = hull_box(params)
        rec.log("world/hull/body", rr.Boxes3D(centers=[centre], half_sizes=[half]), static=True)
    n = states[0].wheel_position.shape[0]
    if n:
        radius = params.get("vehicle.wheel_radius_m", 0.5)
        wheels = np.concatenate([s.wheel_position for s in states])
        rec.send_columns("world/wheels", indexes=times,
                         columns=rr.Points3D.columns(positions=wheels).partition([n] * len(states)))
        rec.log("world/wheels", rr.Points3D.from_fields(radii=[radius]), static=True)
    if params:
        ramp = RampProfile.from_params(params)
        x_lo, x_hi = min(pos[:, 0].min(), ramp.foot_x) - 5.0, max(pos[:, 0].max(), ramp.foot_x) + 10.0
        rec.log("world/substrate", rr.LineStrips3D(substrate_strips(params, ramp, x_lo, x_hi)), static=True)
        path, cones = course_geometry(params, ramp)
        if path is not None:
            rec.log("world/course/path", rr.LineStrips3D([path], colors=[(40, 110, 200)]), static=True)
        if cones is not None:
            rec.log("world/course/cones", rr.Points3D(cones, radii=[0.15], colors=[(255, 140, 0)]), static=True)

    vel = np.array([s.hull_velocity for s in states])
    roll, pitch, yaw = np.degrees(roll_pitch_yaw(quat_wxyz)).T
    for name, values in (("speed_mps", np.linalg.norm(vel, axis=1)), ("forward_speed_mps", vel[:, 0]),
                         ("heave_m", pos[:, 2]), ("roll_deg", roll), ("pitch_deg", pitch), ("yaw_deg", yaw),
                         ("lateral_m", pos[:, 1])):
        rec.send_columns(f"plots/hull/{name}", indexes=times, columns=rr.Scalars.columns(scalars=values))
    for channel, values in telemetry.items():
        if values.shape[1]:
            rec.send_columns(f"plots/wheels/{channel}", indexes=[rr.TimeColumn("sim_time", duration=t_tel)],
                             columns=rr.Scalars.columns(scalars=values).partition([values.shape[1]] * len(values)))
    for frame in flow_frames(bag_dir):
        rec.set_time("sim_time", duration=frame.t)
        rec.log("flow/alpha", rr.Image(water_image(frame)))
        rec.log("flow/free_surface", rr.LineStrips2D(surface_strips(frame), colors=[(0, 0, 0)]))
    rec.flush()
    return out
