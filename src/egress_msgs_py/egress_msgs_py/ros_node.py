"""The part of the contract every node shares: parameters from the schema, readiness, status.

:class:`ContractNode` declares the node's parameters from :data:`~egress_msgs_py.params.SCHEMA`
with ROS descriptors (ranges, read-only), reports ``ready`` on ``/egress/node_status`` once
all of its lockstep publishers and subscriptions are matched (the readiness barrier of
docs/lockstep.md), reports errors there, and follows ``/egress/run_status`` so it knows
when the run has ended. An exception that escapes one of its callbacks is a bug (the models'
deliberate errors, :mod:`egress_msgs_py.errors`, are caught where a node expects them): the node
reports it as its error with the traceback, so it reaches the node's log and the run's failure
reason.
"""

from __future__ import annotations

import os
import sys
import traceback
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import Any

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from . import codec, qos, topics
from .errors import ConfigError
from .params import SCHEMA, Param, ParameterError, read_scenario
from .payloads import NodeStatus

WALL_POLL_S = 0.02
"""Period (s) of the wall-clock poll, :meth:`ContractNode.on_wall_tick`."""
PARENT_ENV = "EGRESS_PARENT_PID"


def descriptor(p: Param) -> ParameterDescriptor:
    """The ROS descriptor of a schema parameter (range, read-only, description with unit and source)."""
    d = ParameterDescriptor(
        description=f"{p.description} [{p.unit}]. Default from: {p.source}",
        additional_constraints=f"expected {p.allowed()}",
        read_only=True,
    )
    if p.kind == "double" and (p.min is not None or p.max is not None):
        lo = -sys.float_info.max if p.min is None else float(p.min)
        hi = sys.float_info.max if p.max is None else float(p.max)
        d.floating_point_range = [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]
    if p.kind == "integer" and (p.min is not None or p.max is not None):
        d.integer_range = [IntegerRange(from_value=int(p.min if p.min is not None else -(2**63)),
                                        to_value=int(p.max if p.max is not None else 2**63 - 1), step=0)]
    return d


def to_overrides(values: Mapping[str, Any]) -> list[Parameter]:
    """ROS parameter overrides for a validated parameter dict (for in-process nodes)."""
    return [Parameter(name, value=value) for name, value in values.items()]


class ContractNode(Node):
    """Base of the egress nodes.

    Args:
        name: node name (one of :mod:`egress_msgs_py.topics`' node names).
        role: ``"flow"``, ``"vehicle"`` or ``"supervisor"``: which schema parameters to declare.
        overrides: parameter values (in-process runs); otherwise they come from ``--ros-args``.
        context: the rclpy context (in-process runs use one per run).

    Raises:
        ParameterError: a parameter value refused by its descriptor or the schema, or values that break
            one of the schema's rules across parameters.
    """

    def __init__(self, name: str, role: str, *, overrides: Mapping[str, Any] | None = None,
                 context: rclpy.context.Context | None = None):
        ovr = to_overrides(overrides or {})
        if role != "supervisor":
            ovr.append(Parameter("use_sim_time", value=True))
        super().__init__(name, context=context, parameter_overrides=ovr, start_parameter_services=False)
        self.params = self._declare(role)
        self.run_finished = False
        self.error: str | None = None
        self._ready_sent = False
        self._status_pub = self.create_publisher(DiagnosticArray, topics.NODE_STATUS, qos.STATUS)
        self.create_subscription(DiagnosticArray, topics.RUN_STATUS, self._on_run_status, qos.STATUS)
        self._wall = Clock(clock_type=ClockType.STEADY_TIME)
        self._wall_timer = self.create_timer(WALL_POLL_S, self._reported(self.on_wall_tick), clock=self._wall)
        self._parent = int(os.environ.get(PARENT_ENV, "0"))

    # ------------------------------------------------------------------ parameters
    def _declare(self, role: str) -> dict[str, Any]:
        values: dict[str, Any] = {}
        for p in SCHEMA.for_node(role):
            try:
                self.declare_parameter(p.name, p.default, descriptor(p))
            except (InvalidParameterValueException, InvalidParameterTypeException) as exc:
                raise ParameterError(f"parameter '{p.name}' refused ({exc}); expected {p.allowed()}") from None
            value = self.get_parameter(p.name).value
            values[p.name] = p.check(list(value) if p.kind.endswith("_array") else value)
        SCHEMA.check_rules(values)
        return values

    # ------------------------------------------------------------------ callbacks
    def create_subscription(self, msg_type, topic, callback, *args, **kwargs):
        """As :meth:`rclpy.node.Node.create_subscription`, with the callback under :meth:`_reported`."""
        return super().create_subscription(msg_type, topic, self._reported(callback), *args, **kwargs)

    def _reported(self, callback: Callable[..., None]) -> Callable[..., None]:
        """``callback`` reporting an exception it lets through as this node's error, with its traceback."""

        def call(*args: Any) -> None:
            try:
                callback(*args)
            except Exception as exc:  # noqa: BLE001 (a bug: it is reported with its traceback, not hidden)
                self.fail(internal_error(exc))

        return call

    def on_wall_tick(self) -> None:
        """Called every :data:`WALL_POLL_S` of wall-clock time, also while the simulated clock stands still.

        A stepped node stops when the process that started it is gone and reports ``ready`` once its
        lockstep endpoints are matched; the supervisor runs the run's wall-clock loop here instead.
        """
        self._watch_parent()
        self._announce_ready()

    # ------------------------------------------------------------------ readiness and status
    def lockstep_endpoints(self) -> list[Any]:
        """Publishers and subscriptions that must be matched before the node is ready (subclasses fill)."""
        return []

    def _matched(self) -> bool:
        need = topics.expected_subscribers(self.get_name())
        for ep in self.lockstep_endpoints():
            if hasattr(ep, "get_subscription_count"):
                if ep.get_subscription_count() < need.get(ep.topic_name, 1):
                    return False
            elif ep.get_publisher_count() < 1:
                return False
        return True

    def _watch_parent(self) -> None:
        if self._parent and os.getppid() != self._parent:
            self.fail("the process that started this node is gone")
            self.run_finished = True

    def _announce_ready(self) -> None:
        if not self._ready_sent and self._matched():
            self._ready_sent = True
            self.publish_status("ready")

    def step_stamp_ns(self) -> int:
        """The lockstep time of the step the node is at, which stamps its status reports: a stepped node's error
        is taken by the supervisor at that step (docs/lockstep.md). The node's ROS time unless a subclass knows
        its step."""
        return self.get_clock().now().nanoseconds

    def publish_status(self, state: str, message: str = "") -> None:
        stamp = self.step_stamp_ns()
        self._status_pub.publish(codec.encode_node_status(NodeStatus(stamp, self.get_name(), state, message)))

    def fail(self, message: str) -> None:
        """Report an error that ends the run (the supervisor stops and names this node)."""
        if self.error is None:
            self.error = message
            self.get_logger().error(message)
            self.publish_status("error", message)

    def _on_run_status(self, msg: DiagnosticArray) -> None:
        try:
            terminal = codec.decode_run_status(msg).terminal
        except codec.DecodeError as exc:
            self.fail(f"malformed message on {topics.RUN_STATUS}: {exc}")
            terminal = True
        if terminal:
            self.run_finished = True


def internal_error(exc: BaseException) -> str:
    """The failure reason of an unexpected exception: its type and message, then its traceback."""
    trace = "".join(traceback.format_exception(exc)).rstrip()
    return f"internal error: {type(exc).__name__}: {exc}\n{trace}"


@contextmanager
def executor_for(nodes: Sequence[Node], context: rclpy.context.Context | None = None) -> Iterator[EventsExecutor]:
    """The executor every egress process spins, rclpy's events executor, with ``nodes`` added; leaving
    the block shuts it down, then destroys the nodes.

    rclpy spends CPU per message (rclpy#1389); the events executor dispatches each
    callback without rebuilding a wait set, which halves the per-step cost of the
    lockstep against ``SingleThreadedExecutor`` (bench/lockstep.py measures it).

    The order matters: the events executor holds every subscription and QoS event handle of its
    nodes in use until it is shut down, so a node destroyed first keeps them alive, and they are
    finalised when the executor is collected, after the node and its context are gone; that has
    crashed the supervisor with a segmentation fault.
    """
    executor = EventsExecutor(context=context)
    for node in nodes:
        executor.add_node(node)
    try:
        yield executor
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()


def check_ros_parameters(argv: list[str]) -> None:
    """Refuse what rclpy would silently ignore: unknown names in the ``--params-file`` files and ``-p``
    assignments of the ``--ros-args`` sections of ``argv``, checked like ``egress run`` checks a scenario.

    Raises:
        ParameterError: an unreadable file, an unknown name or a bad value, in one line.
    """
    in_ros, i = False, 0
    while i < len(argv):
        arg = argv[i]
        if arg == "--ros-args":
            in_ros = True
        elif arg == "--":
            in_ros = False
        elif in_ros and arg == "--params-file" and i + 1 < len(argv):
            SCHEMA.validate(read_scenario(argv[i + 1]))
            i += 1
        elif in_ros and arg in ("-p", "--param") and i + 1 < len(argv):
            SCHEMA.known(argv[i + 1].partition(":=")[0])  # its value meets the node's descriptor check
            i += 1
        i += 1


def run_node(factory: Callable[[], ContractNode], name: str, args: list[str] | None = None) -> int:
    """Console-script body shared by the node executables: 0 when the run ended, 2 on bad parameters (including
    a configuration the node's models refuse)."""
    try:
        check_ros_parameters(sys.argv if args is None else args)
    except ParameterError as exc:
        print(f"{name}: {exc}", file=sys.stderr)
        return 2
    rclpy.init(args=args)
    try:
        try:
            node = factory()
        except (ParameterError, ConfigError) as exc:  # a value the node's descriptors or its models refuse
            print(f"{name}: {exc}", file=sys.stderr)
            return 2
        with executor_for([node]) as executor:
            try:
                while rclpy.ok() and not node.run_finished:
                    executor.spin_once(timeout_sec=0.1)
            except KeyboardInterrupt:
                pass
        return 1 if node.error else 0
    finally:
        if rclpy.ok():
            rclpy.shutdown()
