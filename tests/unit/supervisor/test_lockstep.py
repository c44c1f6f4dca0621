"""Lockstep bookkeeping and the recorder's stamp reading."""

from __future__ import annotations

import pytest
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock

from egress_msgs_py import codec, topics
from egress_msgs_py.payloads import BodyStates
from egress_supervisor.lockstep import Lockstep, ProtocolError
from egress_supervisor.recorder import stamp_of

DT = 2_000_000


def test_step_completes_only_with_all_messages_in_any_order():
    ls = Lockstep(n_steps=3, dt_ns=DT)
    assert not ls.on_message(topics.STEP_DONE, DT)  # step done of step 0 is stamped t_1
    assert not ls.on_message(topics.VEHICLE_TELEMETRY, 0)
    assert not ls.on_message(topics.BODY_STATES, 0)
    assert ls.culprits() == [topics.VEHICLE_NODE]
    assert ls.on_message(topics.VEHICLE_LOADS, 0)
    ls.advance(now=10.0)
    assert ls.k == 1 and len(ls.missing()) == 4
    assert not ls.last_step
    ls.advance(now=11.0)
    assert ls.last_step


def test_wrong_step_duplicate_and_misaligned_stamps_break_the_protocol():
    ls = Lockstep(n_steps=3, dt_ns=DT)
    with pytest.raises(ProtocolError, match="for step 1 arrived during step 0"):
        ls.on_message(topics.BODY_STATES, DT)
    ls.on_message(topics.BODY_STATES, 0)
    with pytest.raises(ProtocolError, match="twice"):
        ls.on_message(topics.BODY_STATES, 0)
    with pytest.raises(ProtocolError, match="not a multiple"):
        ls.on_message(topics.VEHICLE_LOADS, 5)


def test_timeout_names_the_node_that_did_not_answer():
    ls = Lockstep(n_steps=10, dt_ns=DT, step_started_at=100.0)
    ls.on_message(topics.BODY_STATES, 0)
    assert ls.timeout_reason(104.0, 5.0) is None
    assert ls.timeout_reason(105.5, 5.0) is None  # the first overdue poll: messages may be queued behind it
    reason = ls.timeout_reason(105.52, 5.0)
    assert reason.startswith("step 0: no /egress/vehicle_loads from vehicle_node within 5 s")


def test_a_step_whose_messages_were_queued_behind_the_overdue_poll_is_not_failed():
    """One process: the nodes' step held the executor past the timeout and its messages arrive right after the
    poll that finds the step overdue; the run goes on, and the next step gets its own full timeout."""
    ls = Lockstep(n_steps=10, dt_ns=DT, step_started_at=100.0)
    assert ls.timeout_reason(106.0, 5.0) is None
    ls.on_message(topics.BODY_STATES, 0)
    ls.on_message(topics.VEHICLE_LOADS, 0)
    ls.on_message(topics.VEHICLE_TELEMETRY, 0)
    assert ls.on_message(topics.STEP_DONE, DT)
    ls.advance(106.01)
    assert ls.timeout_reason(106.03, 5.0) is None
    assert ls.timeout_reason(111.02, 5.0) is None  # step 1 overdue once
    assert ls.timeout_reason(111.04, 5.0).startswith("step 1: no /egress/body_states from flow_node")


def test_stamp_read_from_raw_cdr():
    raw = serialize_message(codec.encode_arrays(BodyStates(stamp_ns=12_345_678_901, step=3)))
    assert stamp_of(raw) == 12_345_678_901
    assert stamp_of(serialize_message(Clock(clock=codec.ns_to_stamp(4_000_000)))) == 4_000_000
