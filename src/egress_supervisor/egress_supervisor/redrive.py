"""``egress redrive``: a wet run's recorded hull motion driven through the flow again, with changed flow
settings, and the hull's flow load written beside the recorded one (:mod:`egress_flow.prescribed_motion`).

The run's parameters (``params.yaml``) with ``overrides`` give the flow; the bag's body states give the
hull's pose and velocity of every step, its vehicle telemetry the propellers' state, its step statistics
the recorded hull load. With no overrides the loads repeat the recorded ones exactly.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from egress_flow.prescribed_motion import HullLoads, HullMotion, hull_loads
from egress_msgs_py import telemetry, topics
from egress_msgs_py.params import SCHEMA

from .bag import BagError
from .run_data import body_states, channels, run_params

COLUMNS = ("t_s", "recorded_force_x_N", "recorded_force_z_N", "force_x_N", "force_z_N", "moment_y_Nm", "thrust_x_N")


def recorded_motion(run_dir: Path, params: Mapping[str, Any], until: int | None) \
        -> tuple[HullMotion, np.ndarray, np.ndarray]:
    """The hull motion of steps 0 .. until-1 (default all) of the run recorded with ``params``, their times (s)
    and the recorded hull flow force (N).

    Raises:
        BagError: the run is dry, recorded decimated, or ``until`` is beyond its steps.
    """
    if not params["flow.enabled"]:
        raise BagError(f"'{run_dir}' is a dry run (flow.enabled false): there is no hull flow load to re-drive")
    if params["run.record"] == "decimated":
        raise BagError(f"'{run_dir}' was recorded with run.record = decimated; re-driving needs every step "
                       "(run.record all or lockstep)")
    states = body_states(run_dir)
    _, vehicle = channels(run_dir, topics.VEHICLE_TELEMETRY)
    _, step = channels(run_dir, topics.STEP_DONE)
    n = min(len(states), len(vehicle[telemetry.PROP_ON]), len(step[telemetry.HULL_FLOW_FORCE]))
    if until is not None:
        if not 1 <= until <= n:
            raise BagError(f"--until {until} is not allowed: the run has {n} complete steps (expected 1 to {n})")
        n = until
    s = states[:n]
    motion = HullMotion(np.array([b.hull_position for b in s]), np.array([b.hull_quaternion for b in s]),
                        np.array([b.hull_velocity for b in s]), np.array([b.hull_angular_velocity for b in s]),
                        vehicle[telemetry.PROP_ON][:n], vehicle[telemetry.PROP_RPM][:n])
    t = np.array([b.stamp_ns for b in s]) * 1e-9
    return motion, t, step[telemetry.HULL_FLOW_FORCE][:n]


def redrive(run_dir: str | Path, overrides: Mapping[str, Any] | None, until: int | None, out: Path) \
        -> tuple[HullLoads, np.ndarray, dict[str, Any]]:
    """Re-drive ``run_dir``'s hull motion with its flow changed by ``overrides``; write the loads to ``out`` (CSV).

    Returns:
        The loads, the recorded hull flow force (n, 3) and the parameters used.

    Raises:
        BagError: see :func:`recorded_motion`; ParameterError, ConfigError: ``overrides`` refused;
        ModelError: the flow refuses the motion under the changed settings (e.g. a body past a smaller domain).
    """
    run_dir = Path(run_dir)
    recorded_params = run_params(run_dir)
    motion, t, recorded = recorded_motion(run_dir, recorded_params, until)
    params = SCHEMA.validate({**recorded_params, **(overrides or {})})
    loads = hull_loads(params, motion)
    table = np.column_stack([t, recorded[:, 0], recorded[:, 2], loads.force[:, 0], loads.force[:, 2],
                             loads.moment[:, 1], loads.thrust[:, 0]])
    out.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(out, table, delimiter=",", header=",".join(COLUMNS), comments="", fmt="%.9g")
    return loads, recorded, params
