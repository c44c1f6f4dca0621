"""Running a scenario: validate, isolate, start the nodes (processes or one executor), supervise.

Isolation: each run takes a ROS domain id of its own (an exclusive lock file per
id under the system temp dir, so parallel runs on one machine never share a
domain) and, unless the user set it, ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``
so discovery stays on this host. ``EGRESS_ROS_DOMAIN_ID`` pins the domain (e.g. to
reach nodes on other hosts together with ``ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET``
or ``ROS_STATIC_PEERS``); see docs/architecture.md.
"""

from __future__ import annotations

import fcntl
import json
import os
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from egress_msgs_py import topics
from egress_msgs_py.errors import ConfigError
from egress_msgs_py.params import SCHEMA, ParameterError, read_scenario
from egress_msgs_py.ros_node import executor_for, internal_error

from . import outcome
from .progress import Progress
from .stop_signals import StopSignals

DOMAIN_IDS = range(1, 101)  # 0 is the ROS default; ids above 101 collide with ephemeral ports on Linux
SHUTDOWN_GRACE_S = 5.0
EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
_NODE_MODULES = {topics.FLOW_NODE: "egress_flow.node", topics.VEHICLE_NODE: "egress_vehicle.node"}


@dataclass
class Prepared:
    """A validated scenario ready to run."""

    params: dict[str, Any]
    run_id: str
    bag_dir: Path


def prepare(scenario: str | Path, out_dir: str | Path = "bags", duration: float | None = None,
            overrides: Mapping[str, Any] | None = None) -> Prepared:
    """Read and validate a scenario and build its models (:func:`check_models`); nothing is created on disk.

    Raises:
        ParameterError: bad scenario (one line naming the parameter, the value and what is allowed), or one
            that a model refuses.
    """
    values = read_scenario(scenario)
    values.update(overrides or {})
    if duration is not None:
        values["run.duration_s"] = duration
    params = SCHEMA.validate(values)
    check_models(params)
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--out '{out}' exists and is not a directory")
    stem = Path(scenario).stem
    run_id = f"{stem}-{time.strftime('%Y%m%dT%H%M%S')}-{os.getpid()}-{time.monotonic_ns() % 100000:05d}"
    return Prepared(params, run_id, out / run_id)


def check_models(params: Mapping[str, Any]) -> None:
    """Build every node's models from validated parameters as the nodes do, and check the start state.

    What a node would refuse as it starts, after a run directory exists, is refused here: a model that
    cannot work with its configuration (:class:`~egress_msgs_py.errors.ConfigError`, e.g. a tyre pressure
    that the vehicle's mass makes negative) and a start with a body inside the substrate
    (:mod:`egress_vehicle.penetration`).

    Raises:
        ParameterError: the model's message, in one line.
    """
    from egress_flow.node import FlowConfigs
    from egress_flow.rigid_body import VehicleBodies
    from egress_vehicle import penetration
    from egress_vehicle.node import make_model

    try:
        flow = FlowConfigs.from_params(params)
        vehicle = make_model(params)
        outcome.make(params)
    except ConfigError as exc:
        raise ParameterError(str(exc)) from None
    start = VehicleBodies.from_config(flow.bodies).body_states(0, 0)
    contact = vehicle.substrate.contact(start.wheel_position, vehicle.radius)
    try:
        penetration.check(vehicle.substrate, contact, start, vehicle.deflection_limit)
    except penetration.BodyInSubstrate as exc:
        raise ParameterError(f"the start (init.*) is not allowed: {exc}") from None


@contextmanager
def ros_domain() -> Iterator[int]:
    """Hold a ROS domain id for the duration of a run (``EGRESS_ROS_DOMAIN_ID`` pins it)."""
    fixed = os.environ.get("EGRESS_ROS_DOMAIN_ID")
    if fixed is not None:
        yield int(fixed)
        return
    lock_dir = Path(tempfile.gettempdir()) / "egress-ros-domains"
    lock_dir.mkdir(exist_ok=True)
    start = os.getpid() % len(DOMAIN_IDS)
    for i in range(len(DOMAIN_IDS)):
        domain = DOMAIN_IDS[(start + i) % len(DOMAIN_IDS)]
        fd = os.open(lock_dir / f"{domain}.lock", os.O_CREAT | os.O_RDWR, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            continue
        try:
            yield domain
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
            os.close(fd)
        return
    raise RuntimeError(f"all ROS domain ids {DOMAIN_IDS.start}..{DOMAIN_IDS.stop - 1} are taken by other runs")


def ros_env(domain: int) -> dict[str, str]:
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(domain)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return env


def _nest(flat: Mapping[str, Any]) -> dict[str, Any]:
    tree: dict[str, Any] = {}
    for name, value in flat.items():
        node = tree
        *parents, leaf = name.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = value
    return tree


def write_params_file(path: Path, params: Mapping[str, Any]) -> None:
    """The resolved parameters as a ROS 2 parameter file (every node reads the ``/**`` section)."""
    path.write_text(yaml.safe_dump({"/**": {"ros__parameters": _nest(params)}}, sort_keys=False))


def _spin(executor, supervisor) -> None:
    """Spin until the supervisor has finished the run.

    An exception escaping the executor fails the run cleanly: the bag is closed and summary.json names
    the cause with its traceback (also on stderr). An exception in a node's callback does not get here:
    the node reports it as its error (:class:`egress_msgs_py.ros_node.ContractNode`). A stop signal does
    not either: :func:`run` hands it to the supervisor's ``watch`` (:mod:`.stop_signals`).
    """
    try:
        while not supervisor.done:
            executor.spin_once(timeout_sec=0.05)
    except Exception as exc:  # noqa: BLE001 (any escaping error must still close the bag)
        traceback.print_exc()
        supervisor.finish("failed", internal_error(exc))


@contextmanager
def ros_context() -> Iterator[tuple[Any, dict[str, str]]]:
    """An rclpy context on a domain of the run's own, and the environment for its child processes."""
    import rclpy
    from rclpy.context import Context

    with ros_domain() as domain:
        env = ros_env(domain)
        os.environ.update({k: v for k, v in env.items() if k.startswith("ROS_")})
        ctx = Context()
        rclpy.init(context=ctx, domain_id=domain)
        try:
            yield ctx, env
        finally:
            rclpy.shutdown(context=ctx)


def run_in_process(prep: Prepared, progress: Callable[[Progress], None] | None = None,
                   stop: Callable[[], str | None] | None = None) -> dict[str, Any]:
    """All nodes in one process and one executor (used by tests); ``progress`` and ``stop`` as :func:`run`'s."""
    from egress_flow.node import FlowNode
    from egress_vehicle.node import VehicleNode

    from .node import SupervisorNode

    with ros_context() as (ctx, _env):
        nodes = [FlowNode(overrides=prep.params, context=ctx), VehicleNode(overrides=prep.params, context=ctx)]
        sup = SupervisorNode(prep.run_id, prep.bag_dir, overrides=prep.params, context=ctx, watch=stop,
                             progress=progress)
        write_params_file(prep.bag_dir / "params.yaml", prep.params)
        with executor_for([*nodes, sup], ctx) as executor:
            _spin(executor, sup)
            end = time.monotonic() + 1.0  # let the nodes see the terminal run status
            while time.monotonic() < end and not all(n.run_finished for n in nodes):
                executor.spin_once(timeout_sec=0.05)
        return sup.summary


class Children:
    """The node processes of a multi-process run."""

    def __init__(self, bag_dir: Path, env: dict[str, str]):
        self.procs: dict[str, subprocess.Popen] = {}
        self.logs: dict[str, Path] = {}
        params = bag_dir / "params.yaml"
        env = dict(env, EGRESS_PARENT_PID=str(os.getpid()), PYTHONUNBUFFERED="1")
        for name, module in _NODE_MODULES.items():
            log = bag_dir / f"{name}.log"
            self.logs[name] = log
            with log.open("wb") as fh:
                self.procs[name] = subprocess.Popen(
                    [sys.executable, "-m", module, "--ros-args", "--params-file", str(params)],
                    stdout=fh, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=env)
        (bag_dir / "pids.json").write_text(json.dumps({n: p.pid for n, p in self.procs.items()}) + "\n")

    def dead(self) -> str | None:
        """A failure reason if a node process exited before the run ended."""
        for name, proc in self.procs.items():
            code = proc.poll()
            if code is not None:
                lines = self.logs[name].read_text(errors="replace").strip().splitlines()
                last = f": {lines[-1]}" if lines else ""
                return f"{name} (pid {proc.pid}) exited with code {code}{last}"
        return None

    def stop(self) -> None:
        end = time.monotonic() + SHUTDOWN_GRACE_S
        for proc in self.procs.values():
            try:
                proc.wait(timeout=max(0.0, end - time.monotonic()))
            except subprocess.TimeoutExpired:
                proc.terminate()
        for proc in self.procs.values():
            try:
                proc.wait(timeout=2.0)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def run_processes(prep: Prepared, progress: Callable[[Progress], None] | None = None,
                  stop: Callable[[], str | None] | None = None) -> dict[str, Any]:
    """flow_node and vehicle_node as separate processes; the supervisor in this one (``progress`` and ``stop``
    as :func:`run`'s). A stop signal is looked at before the children, so a signal that reached the whole
    process group (Ctrl-C on a terminal) is the reason, not the children it ended."""
    from .node import SupervisorNode

    with ros_context() as (ctx, env):
        holder: dict[str, Children] = {}

        def watch() -> str | None:
            return (stop() if stop else None) or (holder["c"].dead() if "c" in holder else None)

        try:
            sup = SupervisorNode(prep.run_id, prep.bag_dir, overrides=prep.params, context=ctx, watch=watch,
                                 progress=progress)
            write_params_file(prep.bag_dir / "params.yaml", prep.params)
            holder["c"] = Children(prep.bag_dir, env)
            with executor_for([sup], ctx) as executor:
                _spin(executor, sup)
                end = time.monotonic() + 0.5  # deliver the terminal status
                while time.monotonic() < end:
                    executor.spin_once(timeout_sec=0.05)
            return sup.summary
        finally:
            if "c" in holder:
                holder["c"].stop()


def create_out_dir(prep: Prepared) -> None:
    """Create the parent of the run directory (``--out``) if it does not exist.

    Raises:
        ParameterError: it cannot be created (e.g. under a read-only or virtual file system), in one line.
    """
    try:
        prep.bag_dir.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParameterError(f"--out '{prep.bag_dir.parent}' cannot be created: {exc.strerror}") from None


def run(prep: Prepared, in_process: bool = False, progress: Callable[[Progress], None] | None = None) -> dict[str, Any]:
    """Run a prepared scenario; returns the summary (also written to ``bag_dir/summary.json``).

    ``progress`` is called with a :class:`~.progress.Progress` snapshot at every poll of the
    supervisor's wall clock (every 20 ms) while the run lasts, and with the last one as it ends.
    SIGINT, SIGTERM and SIGHUP while it runs fail the run, ``terminated by signal SIGTERM``, with the
    bag closed and summary.json written (:mod:`.stop_signals`).

    Raises:
        ParameterError: from :func:`create_out_dir`; nothing was started.
    """
    create_out_dir(prep)
    with StopSignals() as stop:
        return (run_in_process if in_process else run_processes)(prep, progress, stop.reason)


def exit_code(summary: Mapping[str, Any]) -> int:
    return EXIT_OK if summary["status"] == "succeeded" else EXIT_FAILED
