"""Replay: one node of a recorded run re-driven from its bag under the lockstep, its output compared with the bag.

Only the replayed node runs, in one process with a driver node that stands in for the supervisor and the
other node (docs/lockstep.md). For step k:

- ``vehicle_node``: the driver publishes the recorded ``/clock`` and body states of step k and waits for the
  node's vehicle loads and telemetry of step k;
- ``flow_node``: the driver grants step k, waits for the node's clock and body states of step k, publishes
  the recorded vehicle loads of step k and waits for its step done (and the flow telemetry it sends).

Each message the node publishes is compared with the recorded one at the same position of its topic, as
serialized bytes; where they differ both are decoded and the first differing field named with both values.
The node gets the recorded run's parameters (``params.yaml``), changed by ``overrides`` if given, so a
replay shows whether a model change alters anything (a regression check) and lets one node be debugged
without the other. Replay needs every step: a bag recorded with ``run.record = decimated`` is refused.
"""

from __future__ import annotations

import json
import tempfile
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from egress_msgs_py import codec, qos, topics
from egress_msgs_py.params import SCHEMA
from egress_msgs_py.payloads import Channels
from egress_msgs_py.ros_node import executor_for

from . import bag, launch
from .recorder import Recorder
from .run_data import run_params

NODES = topics.STEPPED_NODES
POLL_S = 0.01
"""Executor timeout (s) while the driver waits for the replayed node."""
TRAILING_S = 0.2
"""Wall time (s) the driver waits after the last step for what the node sends after its answer (flow telemetry)."""


@dataclass(frozen=True)
class Difference:
    """Where the replay first departs from the recording."""

    step: int
    topic: str
    field: str
    recorded: str
    replayed: str

    def __str__(self) -> str:
        return (f"first difference at step {self.step}: {self.topic} {self.field}: recorded {self.recorded}, "
                f"replayed {self.replayed}")


@dataclass(frozen=True)
class Result:
    """A replay's verdict: ``steps`` replayed identically before ``difference`` (None: all identical);
    ``failure``: the node's error at the step after them, the same as the recorded run's."""

    node: str
    steps: int
    difference: Difference | str | None
    failure: str | None = None

    @property
    def identical(self) -> bool:
        return self.difference is None

    def line(self) -> str:
        if self.difference is None:
            then = f", then fails at step {self.steps} as recorded: {self.failure}" if self.failure else ""
            return f"{self.node}: identical over {self.steps} steps{then}"
        return f"{self.node}: {self.difference}"


def recorded_reason(run_dir: Path) -> str:
    """The recorded run's failure reason ('' if it did not fail or left no summary)."""
    f = run_dir / "summary.json"
    summary = json.loads(f.read_text()) if f.is_file() else {}
    return summary.get("reason") or "" if summary.get("status") == "failed" else ""


def _fields(topic: str, raw: bytes) -> tuple[int, dict[str, np.ndarray]]:
    """The step and the named values of a raw contract message (``/clock``: its time in ns)."""
    if topic == topics.CLOCK:
        c = deserialize_message(raw, Clock)
        return -1, {"clock": np.array(codec.stamp_to_ns(c.clock))}
    p = bag.decode(topic, raw)
    return p.step, {"stamp_ns": np.array(p.stamp_ns), "step": np.array(p.step), **bag.fields(p)}


def difference(topic: str, step: int, recorded: bytes, replayed: bytes) -> Difference | None:
    """None if the two raw messages are the same bytes, else the first field (and element) where they differ."""
    if recorded == replayed:
        return None
    _, a = _fields(topic, recorded)
    _, b = _fields(topic, replayed)
    for name in [*a, *(n for n in b if n not in a)]:
        if name not in a or name not in b:
            return Difference(step, topic, name, "present" if name in a else "absent",
                              "present" if name in b else "absent")
        x, y = np.asarray(a[name]), np.asarray(b[name])
        if x.shape != y.shape:
            return Difference(step, topic, name, f"shape {x.shape}", f"shape {y.shape}")
        same = (x == y) | (np.isnan(x) & np.isnan(y)) if x.dtype.kind == "f" else x == y
        if not np.all(same):
            index = np.argwhere(~np.atleast_1d(same))[0]
            where = "".join(f"[{i}]" for i in index) if x.ndim else ""
            return Difference(step, topic, name + where, repr(np.atleast_1d(x)[tuple(index)].item()),
                              repr(np.atleast_1d(y)[tuple(index)].item()))
    return Difference(step, topic, "(encoding)", f"{len(recorded)} bytes", f"{len(replayed)} bytes")


class Driver(Node):
    """Stands in for the supervisor and the other node: publishes the replayed node's inputs and collects its
    outputs as serialized bytes."""

    def __init__(self, node: str, context):
        super().__init__("replay_driver", context=context, start_parameter_services=False)
        inputs = [t for t in topics.CONTRACT if node in t.subscribers and not t.status]
        outputs = [t for t in topics.CONTRACT if t.publisher == node and not t.status]
        types = {"sensor_msgs/msg/JointState": JointState, "rosgraph_msgs/msg/Clock": Clock}
        self.pubs = {t.name: self.create_publisher(types[t.msgtype], t.name, qos.LOCKSTEP) for t in inputs}
        self.received: dict[str, list[bytes]] = {t.name: [] for t in outputs}
        self.subs = [self.create_subscription(types[t.msgtype], t.name, self._collect(t.name), qos.LOCKSTEP, raw=True)
                     for t in outputs]

    def _collect(self, topic: str):
        return lambda raw: self.received[topic].append(bytes(raw))

    def matched(self) -> bool:
        return (all(p.get_subscription_count() >= 1 for p in self.pubs.values())
                and all(s.get_publisher_count() >= 1 for s in self.subs))


class ReplayError(ValueError):
    """A bag that cannot be replayed; ``str()`` is one line."""


def _node(name: str, params: Mapping[str, Any], context):
    if name == topics.FLOW_NODE:
        from egress_flow.node import FlowNode

        return FlowNode(overrides=params, context=context)
    from egress_vehicle.node import VehicleNode

    return VehicleNode(overrides=params, context=context)


def replay(run_dir: str | Path, node: str, until: int | None = None, overrides: Mapping[str, Any] | None = None,
           rerun_out: Path | None = None) -> Result:
    """Re-drive ``node`` over the recorded steps ``0 .. until - 1`` (all by default) and compare its output.

    Raises:
        BagError: the run directory or its bag cannot be read.
        ReplayError: the node is not a stepped node, the bag lacks steps, or ``until`` is out of range.
        ParameterError, ConfigError: ``overrides`` the schema or the node's models refuse.
    """
    run_dir = Path(run_dir)
    if node not in NODES:
        raise ReplayError(f"node '{node}' cannot be replayed; expected one of {', '.join(NODES)}")
    params = run_params(run_dir)
    if params["run.record"] == "decimated":
        raise ReplayError(f"'{run_dir}' was recorded with run.record = decimated (every "
                          f"{params['run.record_decimated_s']} s); replay needs every step (run.record all or lockstep)")
    params = SCHEMA.validate({**params, **(overrides or {})})
    rec = {t.name: [raw for _, _, raw in bag.raw_messages(run_dir, t.name)]
           for t in topics.CONTRACT if not t.status and t.name != topics.STEP_GRANT}
    if node == topics.VEHICLE_NODE:
        available = min(len(rec[topics.BODY_STATES]), len(rec[topics.VEHICLE_LOADS]))
    else:
        available = len(rec[topics.VEHICLE_LOADS])
    if available == 0:
        raise ReplayError(f"'{run_dir}' holds no whole step to replay")
    if until is not None and not 1 <= until <= available:
        raise ReplayError(f"--until {until} is out of range; the bag holds steps 0 .. {available - 1} (until 1 .. {available})")
    steps = available if until is None else until
    timeout_s = params["run.step_timeout_s"]
    with launch.ros_context() as (ctx, _env), tempfile.TemporaryDirectory() as tmp:
        replayed = _node(node, params, ctx)
        driver = Driver(node, ctx)
        recorder = Recorder(Path(tmp) / "replay") if rerun_out else None
        with executor_for([replayed, driver], ctx) as executor:

            def wait(ready) -> bool:
                end = time.monotonic() + timeout_s
                while not ready() and not replayed.error and time.monotonic() < end:
                    executor.spin_once(timeout_sec=POLL_S)
                return ready()

            def send(topic: str, raw: bytes) -> None:
                driver.pubs[topic].publish(raw)
                if recorder:
                    recorder.write(topic, raw)

            compared = {t: 0 for t in driver.received}

            def compare(k: int) -> Difference | None:
                for topic, got in driver.received.items():
                    while compared[topic] < len(got):
                        i = compared[topic]
                        compared[topic] += 1
                        if recorder:
                            recorder.write(topic, got[i])
                        if i >= len(rec[topic]):
                            if topic == topics.FLOW_TELEMETRY and not rec[topic]:
                                continue  # recorded with run.record = lockstep: no flow telemetry to compare
                            return Difference(k, topic, "(message)", "absent", f"message {i}")
                        step = _fields(topic, rec[topic][i])[0]
                        d = difference(topic, k if step < 0 else step, rec[topic][i], got[i])
                        if d:
                            return d
                return None

            try:
                if not wait(driver.matched):
                    return Result(node, 0, f"the driver and {node} did not match their topics within {timeout_s} s")
                outcome: Difference | str | None = None
                k = 0
                for k in range(steps):
                    if node == topics.VEHICLE_NODE:
                        send(topics.CLOCK, rec[topics.CLOCK][k])
                        send(topics.BODY_STATES, rec[topics.BODY_STATES][k])
                        answered = wait(lambda k=k: all(len(driver.received[t]) > k for t in driver.received))
                    else:
                        grant = codec.encode_channels(Channels(k * replayed.dt_ns, k), "StepGrant")
                        send(topics.STEP_GRANT, grant)
                        answered = wait(lambda k=k: len(driver.received[topics.BODY_STATES]) > k)
                        if answered:
                            send(topics.VEHICLE_LOADS, rec[topics.VEHICLE_LOADS][k])
                            answered = wait(lambda k=k: len(driver.received[topics.STEP_DONE]) > k)
                    outcome = compare(k)
                    if outcome is None and not answered:
                        outcome = (f"step {k}: {node} reported: {replayed.error}" if replayed.error
                                   else f"step {k}: {node} did not answer within run.step_timeout_s = {timeout_s} s")
                    if outcome is not None:
                        break
                else:
                    k = steps
                    end = time.monotonic() + TRAILING_S
                    while time.monotonic() < end:
                        executor.spin_once(timeout_sec=POLL_S)
                    outcome = compare(steps - 1)
                failure = None
                if isinstance(outcome, str) and replayed.error and replayed.error in recorded_reason(run_dir):
                    outcome, failure = None, replayed.error  # the recorded run failed there, with the same reason
                if recorder:
                    recorder.close()
                    launch.write_params_file(recorder.path / "params.yaml", params)
                    from . import rerun_export

                    rerun_export.export(recorder.path, rerun_out)
                return Result(node, k, outcome, failure)
            finally:
                if recorder:
                    recorder.close()
