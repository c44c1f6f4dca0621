"""Convert a recorded bag to a Rerun recording (``.rrd``): bodies in 3-D, time histories as plots.

View it with ``rerun FILE.rrd`` (or ``rerun --web-viewer FILE.rrd``). The timeline ``sim_time``
is the lockstep time. Entities:

* ``world/hull`` (transform of the hull CG) with ``world/hull/body`` (a box of the hull's size),
  ``world/wheels`` (wheel centres, drawn with the tyre radius), ``world/substrate`` (the ramp profile);
* ``plots/hull/*`` (speed, heave, pitch) and ``plots/wheels/*`` (every per-wheel telemetry channel);
* with the water on, at every flow-telemetry message: ``flow/alpha`` (an image of the water fraction,
  water blue and air white as in ``egress report``'s free-surface figure, one pixel per telemetry pixel,
  z up) and ``flow/free_surface`` (the free surface as line strips in that image's pixel coordinates,
  so a 2-D view of ``flow`` overlays them).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr

from egress_msgs_py import topics
from egress_msgs_py.frames import pitch_of
from egress_msgs_py.ramp_profile import RampProfile

from . import bag
from .report import WATER_RGB
from .run_data import FlowFrame, body_states, channels, flow_frames, run_params

HULL_HALF_SIZE = (3.9, 1.5, 1.05)  # drawing only: about the Table 1 hull (docs/hydrostatics.md)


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
    rec.log("world/hull/body", rr.Boxes3D(half_sizes=[HULL_HALF_SIZE]), static=True)
    n = states[0].wheel_position.shape[0]
    if n:
        radius = params.get("vehicle.wheel_radius_m", 0.5)
        wheels = np.concatenate([s.wheel_position for s in states])
        rec.send_columns("world/wheels", indexes=times,
                         columns=rr.Points3D.columns(positions=wheels).partition([n] * len(states)))
        rec.log("world/wheels", rr.Points3D.from_fields(radii=[radius]), static=True)
    if params:
        ramp = RampProfile.from_params(params)
        xs = np.linspace(min(pos[:, 0].min(), ramp.foot_x) - 5.0, max(pos[:, 0].max(), ramp.foot_x) + 10.0, 400)
        strip = np.column_stack([xs, np.zeros_like(xs), ramp.surface_z(xs)])
        rec.log("world/substrate", rr.LineStrips3D([strip]), static=True)

    vel = np.array([s.hull_velocity for s in states])
    pitch = np.degrees(pitch_of(quat_wxyz))
    for name, values in (("speed_mps", np.linalg.norm(vel, axis=1)), ("forward_speed_mps", vel[:, 0]),
                         ("heave_m", pos[:, 2]), ("pitch_deg", pitch)):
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
