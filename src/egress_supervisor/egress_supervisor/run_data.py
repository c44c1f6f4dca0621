"""A run directory left by ``egress run`` read back as arrays: its parameters, summary and recorded payloads.

The directory holds the rosbag2 bag (``metadata.yaml`` and the MCAP file), the resolved ``params.yaml``
and ``summary.json`` (README.md). The payloads are decoded with the contract's codec
(:mod:`egress_msgs_py.codec`) and stacked over time, one row per message.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from egress_msgs_py import codec, telemetry, topics
from egress_msgs_py.params import SCHEMA, ParameterError, read_scenario
from egress_msgs_py.payloads import BodyStates

from .bag import BagError, payloads


def body_states(run_dir: Path) -> list[BodyStates]:
    """The body states of every step."""
    return payloads(run_dir, topics.BODY_STATES)


def channels(run_dir: Path, topic: str) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Times (s) and every channel of a channels topic stacked over its messages: (messages, values per message)."""
    msgs = payloads(run_dir, topic)
    t = np.array([c.stamp_ns for c in msgs]) * 1e-9
    names = msgs[0].values if msgs else {}
    return t, {name: np.array([c.values[name] for c in msgs]) for name in names}


def run_params(run_dir: Path) -> dict[str, Any]:
    """The run's resolved parameters (``params.yaml`` beside the bag), checked against the schema.

    Raises:
        BagError: the file is missing, unreadable or holds parameters the schema refuses.
    """
    f = run_dir / "params.yaml"
    if not f.is_file():
        raise BagError(f"'{run_dir}' has no params.yaml; expected a run directory written by 'egress run'")
    try:
        return SCHEMA.validate(read_scenario(f))
    except ParameterError as exc:
        raise BagError(f"'{f}': {exc}") from None


@dataclass(frozen=True)
class FlowFrame:
    """One flow-telemetry message (world coordinates, SI).

    Attributes:
        t: simulated time, s.
        surface_x, surface_z: the free surface over the flow grid's columns, m (z NaN where a column is dry).
        x, z: centres of the down-sampled pixels along x and z, m.
        alpha: water fraction of each pixel, (len(x), len(z)).
        u, w: flow velocity along world x and z of each pixel, m/s, (len(x), len(z)).
    """

    t: float
    surface_x: np.ndarray
    surface_z: np.ndarray
    x: np.ndarray
    z: np.ndarray
    alpha: np.ndarray
    u: np.ndarray
    w: np.ndarray


FLOW_CHANNELS = (telemetry.FREE_SURFACE_X, telemetry.FREE_SURFACE_Z, telemetry.FIELD_X, telemetry.FIELD_Z,
                 telemetry.ALPHA, telemetry.VELOCITY_X, telemetry.VELOCITY_Z)


def flow_frames(run_dir: Path) -> list[FlowFrame]:
    """Every flow-telemetry message of the bag (none for a dry run)."""
    frames = []
    for c in payloads(run_dir, topics.FLOW_TELEMETRY):
        v = c.values
        missing = [n for n in FLOW_CHANNELS if n not in v]
        if missing:
            raise BagError(f"'{run_dir}': the flow telemetry at t = {c.stamp_ns * 1e-9:g} s lacks the channels "
                           f"{', '.join(missing)} (a bag recorded before they existed?)")
        shape = (v[telemetry.FIELD_X].size, v[telemetry.FIELD_Z].size)
        frames.append(FlowFrame(c.stamp_ns * 1e-9, v[telemetry.FREE_SURFACE_X], v[telemetry.FREE_SURFACE_Z],
                                v[telemetry.FIELD_X], v[telemetry.FIELD_Z], v[telemetry.ALPHA].reshape(shape),
                                v[telemetry.VELOCITY_X].reshape(shape), v[telemetry.VELOCITY_Z].reshape(shape)))
    return frames


@dataclass(frozen=True)
class RunData:
    """A whole run: parameters, summary, and the recorded payloads as arrays over time.

    Attributes:
        run_dir: the run directory.
        params: resolved parameters (flat dotted names).
        summary: ``summary.json``.
        t: body-state times, s, (n,); the body arrays below have one row per time.
        hull_position: hull CG, world, m, (n, 3).
        hull_quaternion: hull attitude (w, x, y, z), (n, 4).
        hull_velocity: hull CG velocity, world, m/s, (n, 3).
        wheel_position: wheel centres, world, m, (n, wheels, 3).
        t_vehicle, vehicle: vehicle-telemetry times (s) and channels (:mod:`egress_msgs_py.telemetry`).
        t_step, step: step-done times (s) and channels.
        flow: the flow-telemetry messages (empty for a dry run).
    """

    run_dir: Path
    params: dict[str, Any]
    summary: dict[str, Any]
    t: np.ndarray
    hull_position: np.ndarray
    hull_quaternion: np.ndarray
    hull_velocity: np.ndarray
    wheel_position: np.ndarray
    t_vehicle: np.ndarray
    vehicle: dict[str, np.ndarray]
    t_step: np.ndarray
    step: dict[str, np.ndarray]
    flow: list[FlowFrame]


def read_run(run_dir: str | Path) -> RunData:
    """Read the run directory ``run_dir``.

    Raises:
        BagError: the directory is missing, is not a run directory, or its bag, parameters or summary
            cannot be read (one line), or the bag holds no body states.
    """
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise BagError(f"run directory '{run_dir}' does not exist; expected a directory written by 'egress run'")
    params = run_params(run_dir)
    f = run_dir / "summary.json"
    try:
        summary = json.loads(f.read_text())
    except OSError as exc:
        raise BagError(f"'{f}' cannot be read: {exc.strerror}; expected the summary 'egress run' writes") from None
    except json.JSONDecodeError as exc:
        raise BagError(f"'{f}' is not valid JSON (line {exc.lineno})") from None
    if not (isinstance(summary, dict) and "status" in summary):
        raise BagError(f"'{f}' holds no run summary (an object with 'status'), as 'egress run' writes")
    try:
        states = body_states(run_dir)
        t_vehicle, vehicle = channels(run_dir, topics.VEHICLE_TELEMETRY)
        t_step, step = channels(run_dir, topics.STEP_DONE)
        flow = flow_frames(run_dir)
    except codec.DecodeError as exc:
        raise BagError(f"'{run_dir}' holds a message that cannot be decoded: {exc}") from None
    if not states:
        raise BagError(f"'{run_dir}' holds no {topics.BODY_STATES} messages to show")
    return RunData(
        run_dir=run_dir, params=params, summary=summary,
        t=np.array([s.stamp_ns for s in states]) * 1e-9,
        hull_position=np.array([s.hull_position for s in states]),
        hull_quaternion=np.array([s.hull_quaternion for s in states]),
        hull_velocity=np.array([s.hull_velocity for s in states]),
        wheel_position=np.array([s.wheel_position for s in states]),
        t_vehicle=t_vehicle, vehicle=vehicle, t_step=t_step, step=step, flow=flow,
    )
