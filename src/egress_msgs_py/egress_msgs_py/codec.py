"""Encoding of the payloads onto standard common_interfaces messages.

Custom ``.msg`` packages need a C build, so the contract rides on messages that
ship with ``ros-jazzy-common-interfaces``:

* :class:`~egress_msgs_py.payloads.BodyStates`, :class:`~egress_msgs_py.payloads.VehicleLoads`
  and :class:`~egress_msgs_py.payloads.Channels` go on ``sensor_msgs/JointState``:
  ``header.stamp`` is the lockstep time, ``header.frame_id`` the payload tag
  (``egress/<Type>/1``), ``name[j]`` the j-th field (or channel), ``effort[j]`` its
  element count and ``position`` all values concatenated (float64, so nothing is
  rounded). The step index is the field ``step``.
* :class:`~egress_msgs_py.payloads.NodeStatus` and :class:`~egress_msgs_py.payloads.RunStatus`
  go on ``diagnostic_msgs/DiagnosticArray`` with one ``DiagnosticStatus``.
"""

from __future__ import annotations

import array
from typing import TypeVar

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import JointState

from .payloads import ArrayPayload, Channels, NodeStatus, RunStatus

TAG_VERSION = 1
P = TypeVar("P", bound=ArrayPayload)


class DecodeError(ValueError):
    """A message that does not carry the payload it should."""


def tag(name: str) -> str:
    return f"egress/{name}/{TAG_VERSION}"


def stamp_to_ns(stamp: Time) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def ns_to_stamp(ns: int) -> Time:
    sec, nsec = divmod(int(ns), 1_000_000_000)
    return Time(sec=sec, nanosec=nsec)


def _pack(msg: JointState, items: list[tuple[str, np.ndarray]], step: int) -> JointState:
    names = ["step"]
    counts = [1.0]
    chunks = [np.array([float(step)])]
    for name, arr in items:
        flat = np.asarray(arr, dtype=np.float64).ravel()
        names.append(name)
        counts.append(float(flat.size))
        chunks.append(flat)
    msg.name = names
    msg.effort = counts
    msg.position = array.array("d", np.concatenate(chunks).tobytes())  # no per-element Python floats
    return msg


def _unpack(msg: JointState, expected_tag: str) -> tuple[int, int, dict[str, np.ndarray]]:
    if msg.header.frame_id != expected_tag:
        raise DecodeError(f"message tagged {msg.header.frame_id!r}, expected {expected_tag!r}")
    if len(msg.name) != len(msg.effort):
        raise DecodeError(f"{expected_tag}: {len(msg.name)} names but {len(msg.effort)} counts")
    values = np.frombuffer(msg.position, dtype=np.float64) if len(msg.position) else np.zeros(0)
    out: dict[str, np.ndarray] = {}
    start = 0
    for name, count in zip(msg.name, msg.effort):
        n = int(count)
        out[name] = values[start : start + n]
        start += n
    if start != values.size or "step" not in out:
        raise DecodeError(f"{expected_tag}: counts add up to {start}, but {values.size} values were sent")
    step = int(out.pop("step")[0])
    return stamp_to_ns(msg.header.stamp), step, out


def encode_arrays(payload: ArrayPayload) -> JointState:
    """Encode a :class:`BodyStates` or :class:`VehicleLoads`."""
    msg = JointState()
    msg.header.stamp = ns_to_stamp(payload.stamp_ns)
    msg.header.frame_id = tag(type(payload).__name__)
    return _pack(msg, [(n, getattr(payload, n)) for n in payload.array_fields()], payload.step)


def decode_arrays(msg: JointState, cls: type[P]) -> P:
    """Decode a message made by :func:`encode_arrays` into ``cls``."""
    stamp, step, data = _unpack(msg, tag(cls.__name__))
    kwargs = {}
    for name, shape in cls.SHAPES.items():
        if name not in data:
            raise DecodeError(f"{tag(cls.__name__)}: field {name!r} missing")
        kwargs[name] = data[name].reshape(shape) if shape[0] != -1 else data[name].reshape((-1, *shape[1:]))
    return cls(stamp_ns=stamp, step=step, **kwargs)


def encode_channels(payload: Channels, kind: str) -> JointState:
    """Encode named channels; ``kind`` tags what they are (e.g. ``"VehicleTelemetry"``)."""
    msg = JointState()
    msg.header.stamp = ns_to_stamp(payload.stamp_ns)
    msg.header.frame_id = tag(kind)
    return _pack(msg, list(payload.values.items()), payload.step)


def decode_channels(msg: JointState, kind: str) -> Channels:
    stamp, step, data = _unpack(msg, tag(kind))
    return Channels(stamp_ns=stamp, step=step, values=data)


def encode_node_status(status: NodeStatus) -> DiagnosticArray:
    level = DiagnosticStatus.ERROR if status.state == "error" else DiagnosticStatus.OK
    msg = DiagnosticArray()
    msg.header.stamp = ns_to_stamp(status.stamp_ns)
    msg.header.frame_id = tag("NodeStatus")
    msg.status = [DiagnosticStatus(level=level, name=status.node, message=status.state, hardware_id="",
                                   values=[KeyValue(key="message", value=status.message)])]
    return msg


def decode_node_status(msg: DiagnosticArray) -> NodeStatus:
    if msg.header.frame_id != tag("NodeStatus") or len(msg.status) != 1:
        raise DecodeError(f"not a NodeStatus message ({msg.header.frame_id!r})")
    s = msg.status[0]
    if s.message not in NodeStatus.STATES:
        raise DecodeError(f"node status state {s.message!r}, expected one of {', '.join(NodeStatus.STATES)}")
    values = {kv.key: kv.value for kv in s.values}
    return NodeStatus(stamp_ns=stamp_to_ns(msg.header.stamp), node=s.name, state=s.message,
                      message=values.get("message", ""))


def encode_run_status(status: RunStatus) -> DiagnosticArray:
    level = DiagnosticStatus.ERROR if status.state == "failed" else DiagnosticStatus.OK
    msg = DiagnosticArray()
    msg.header.stamp = ns_to_stamp(status.stamp_ns)
    msg.header.frame_id = tag("RunStatus")
    msg.status = [DiagnosticStatus(level=level, name="run", message=status.state, hardware_id=status.run_id,
                                   values=[KeyValue(key="reason", value=status.reason),
                                           KeyValue(key="step", value=str(status.step))])]
    return msg


def decode_run_status(msg: DiagnosticArray) -> RunStatus:
    if msg.header.frame_id != tag("RunStatus") or len(msg.status) != 1:
        raise DecodeError(f"not a RunStatus message ({msg.header.frame_id!r})")
    s = msg.status[0]
    if s.message not in RunStatus.STATES:
        raise DecodeError(f"run status state {s.message!r}, expected one of {', '.join(RunStatus.STATES)}")
    values = {kv.key: kv.value for kv in s.values}
    return RunStatus(stamp_ns=stamp_to_ns(msg.header.stamp), run_id=s.hardware_id, state=s.message,
                     reason=values.get("reason", ""), step=int(values.get("step", "0")))


__all__ = [
    "DecodeError",
    "decode_arrays",
    "decode_channels",
    "decode_node_status",
    "decode_run_status",
    "encode_arrays",
    "encode_channels",
    "encode_node_status",
    "encode_run_status",
    "ns_to_stamp",
    "stamp_to_ns",
    "tag",
]
