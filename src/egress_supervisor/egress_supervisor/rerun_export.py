"""Convert a recorded bag to a Rerun recording (``.rrd``): bodies in 3-D, time histories as plots.

View it with ``rerun FILE.rrd`` (or ``rerun --web-viewer FILE.rrd``). The timeline ``sim_time``
is the lockstep time. Entities:

* ``world/hull`` (transform of the hull CG) with ``world/hull/body`` (a box of the hull's size),
  ``world/wheels`` (wheel centres, drawn with the tyre radius), ``world/substrate`` (the ramp profile);
* ``plots/hull/*`` (speed, heave, pitch) and ``plots/wheels/*`` (every per-wheel telemetry channel).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr

from egress_msgs_py import topics
from egress_msgs_py.frames import pitch_of
from egress_msgs_py.params import read_scenario

from . import bag

HULL_HALF_SIZE = (3.9, 1.5, 1.05)  # drawing only: about the Table 1 hull (docs/hydrostatics.md)


def _run_params(bag_dir: Path) -> dict:
    """The run's resolved parameters (``params.yaml`` beside the bag), or {} for a bag without them."""
    f = bag_dir / "params.yaml"
    return read_scenario(f) if f.exists() else {}


def export(bag_dir: str | Path, out: str | Path | None = None) -> Path:
    """Write ``out`` (default ``<bag>/run.rrd``) from the bag at ``bag_dir``; returns its path.

    Raises:
        bag.BagError: the bag cannot be read or holds no body states.
    """
    bag_dir = Path(bag_dir)
    out = Path(out) if out else bag_dir / "run.rrd"
    states = bag.payloads(bag_dir, topics.BODY_STATES)
    if not states:
        raise bag.BagError(f"'{bag_dir}' holds no {topics.BODY_STATES} messages to show")
    telemetry = bag.payloads(bag_dir, topics.VEHICLE_TELEMETRY)
    params = _run_params(bag_dir)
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
        from egress_vehicle.substrate import Substrate

        ramp = Substrate.from_params(params)
        xs = np.linspace(min(pos[:, 0].min(), ramp.foot_x) - 5.0, max(pos[:, 0].max(), ramp.foot_x) + 10.0, 400)
        strip = np.column_stack([xs, np.zeros_like(xs), ramp.surface_z(xs)])
        rec.log("world/substrate", rr.LineStrips3D([strip]), static=True)

    vel = np.array([s.hull_velocity for s in states])
    pitch = np.degrees(pitch_of(quat_wxyz))
    for name, values in (("speed_mps", np.linalg.norm(vel, axis=1)), ("forward_speed_mps", vel[:, 0]),
                         ("heave_m", pos[:, 2]), ("pitch_deg", pitch)):
        rec.send_columns(f"plots/hull/{name}", indexes=times, columns=rr.Scalars.columns(scalars=values))
    if telemetry:
        t_tel = [rr.TimeColumn("sim_time", duration=np.array([c.stamp_ns for c in telemetry]) * 1e-9)]
        for channel in telemetry[0].values:
            values = np.array([c.values[channel] for c in telemetry])
            if values.ndim == 2 and values.shape[1]:
                rec.send_columns(f"plots/wheels/{channel}", indexes=t_tel,
                                 columns=rr.Scalars.columns(scalars=values).partition([values.shape[1]] * len(values)))
    rec.flush()
    return out
