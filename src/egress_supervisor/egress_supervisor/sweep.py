"""``egress sweep``: every point of a SPEC (:mod:`.sweep_spec`) one complete ``egress run``, on a Dask cluster.

Each point runs as its own ``egress run`` process (its own ROS domain, bag and summary.json, under
``DIR/runs/<point id>/``), started by a Dask ``distributed`` worker: by default a ``LocalCluster`` of one
single-threaded worker per core in this process (the work is in the runs' processes, so thread workers
suffice and start in a second); with ``scheduler`` an existing cluster, whose workers must have the project
installed and see ``DIR`` and the scenario at the same paths (a shared file system). A point's row goes into
``DIR/results.csv`` as soon as it ends (the file is replaced whole, so it is never half-written); at the end
``DIR/results.parquet`` holds the same table and, for a bisection, ``DIR/critical.csv`` each group's
bracket of the boundary.

Resuming: ``DIR/sweep.json`` names the SPEC's fingerprint; rerunning the same SPEC into the same DIR keeps
every succeeded row and runs only the missing and failed points (a bisection replays its decisions from
the kept rows). A point that fails or is refused is a row with its reason; SIGINT or SIGTERM stops the
sweep with every finished row kept, the runs in flight stopped (their rows are missing, so they run again
on resume).
"""

from __future__ import annotations

import csv
import json
import math
import os
import shutil
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from . import launch
from .progress import format_duration
from .stop_signals import StopSignals
from .sweep_spec import Bisect, SweepError, SweepSpec, point_id

RESULTS, PARQUET, CRITICAL, STATE = "results.csv", "results.parquet", "critical.csv", "sweep.json"
LEADING = ("point_id", "role", "group")
TRAILING = ("status", "reason", "sim_time_s", "wall_time_s")
POLL_S = 0.2
"""Wall time (s) between two looks at the points in flight."""


@dataclass(frozen=True)
class Task:
    """One point to run: its id, what it is for, and its parameters (fixed and varied)."""

    point_id: str
    role: str  # "grid", "point" or "bisect"
    group: str
    varied: dict[str, Any]
    overrides: dict[str, Any]


# ---------------------------------------------------------------------------------------------- one point
_RUNNING: set[subprocess.Popen] = set()
_RUNNING_LOCK = threading.Lock()


def point_environment(environ: Mapping[str, str]) -> dict[str, str]:
    """The environment of a point's ``egress run``: ``environ`` with one BLAS thread unless it says otherwise.

    The sweep runs one point per core already, so the threads OpenBLAS would start per process (one per
    core, in the pressure factorisation's dense kernels on the finer grids) only contend: on the 2-core
    machine with the other core busy, the 2x grid's factorisation took 35-46 ms on one thread and 48-70 ms
    on two. ``OPENBLAS_NUM_THREADS`` set by the caller is kept.
    """
    return {**environ, "OPENBLAS_NUM_THREADS": environ.get("OPENBLAS_NUM_THREADS", "1")}


def run_point(scenario: str, overrides: Mapping[str, Any], point_dir: str, processes: str) -> dict[str, Any]:
    """Run one point as ``egress run`` (on a worker); returns its status, reason, times, outcome and run dir.

    The point's directory is emptied first, so a point rerun after a failure leaves one run behind. A point
    publishes no view topics (``view.rate_hz`` 0, their cost saved) unless the SPEC sets the rate.
    """
    overrides = {"view.rate_hz": 0.0, **overrides}
    out = Path(point_dir)
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    cmd = [sys.executable, "-m", "egress_supervisor.cli", "run", scenario, "--out", str(out), "--quiet"]
    if processes == "one":
        cmd.append("--in-process")
    for name, value in overrides.items():
        cmd += ["--set", f"{name}={json.dumps(value)}"]  # JSON is YAML: the value reads back as it was
    try:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=point_environment(os.environ))
    except OSError as exc:
        return {"status": "failed", "reason": f"egress run could not start: {exc}"}
    with _RUNNING_LOCK:
        _RUNNING.add(proc)
    try:
        stdout, stderr = proc.communicate()
    finally:
        with _RUNNING_LOCK:
            _RUNNING.discard(proc)
    lines = [line for line in stderr.splitlines() if line.startswith("egress run: ") and " -> " not in line]
    if proc.returncode == launch.EXIT_BAD_INPUT:
        return {"status": "refused", "reason": lines[-1].removeprefix("egress run: ") if lines else stderr.strip()}
    runs = [d for d in out.iterdir() if (d / "summary.json").is_file()]
    if proc.returncode not in (launch.EXIT_OK, launch.EXIT_FAILED) or len(runs) != 1:
        tail = stderr.strip().splitlines()[-1:] or ["no output"]
        return {"status": "failed", "reason": f"egress run exited with {proc.returncode}: {tail[0]}"}
    summary = json.loads((runs[0] / "summary.json").read_text())
    return {"status": summary["status"], "reason": summary["reason"], "sim_time_s": summary["sim_time_s"],
            "wall_time_s": summary["wall_time_s"], "outcome": summary.get("outcome") or {}, "run_dir": str(runs[0])}


def stop_running() -> None:
    """SIGTERM to the runs this process started (each ends failed with its bag closed)."""
    with _RUNNING_LOCK:
        for proc in _RUNNING:
            proc.terminate()


# ---------------------------------------------------------------------------------------------- bisection
class Bisection:
    """Where a boolean outcome field flips along one parameter (interval halving, one group)."""

    def __init__(self, spec: Bisect, group: str, at: Mapping[str, Any]):
        self.spec, self.group, self.at = spec, group, dict(at)
        self.low, self.high = spec.low, spec.high
        self.at_low: bool | None = None
        self.at_high: bool | None = None
        self.reason: str | None = None

    @property
    def done(self) -> bool:
        return self.reason is not None or (self.at_low is not None and self.at_high is not None
                                           and self.high - self.low <= self.spec.tolerance)

    def wanted(self) -> list[float]:
        """The parameter values to run next."""
        if self.done:
            return []
        ends = [v for v, known in ((self.low, self.at_low), (self.high, self.at_high)) if known is None]
        return ends or [0.5 * (self.low + self.high)]

    def remaining(self) -> int:
        """Points still to run, at most."""
        if self.done:
            return 0
        ends = (self.at_low is None) + (self.at_high is None)
        return ends + max(0, math.ceil(math.log2((self.high - self.low) / self.spec.tolerance)))

    def record(self, value: float, row: Mapping[str, Any]) -> None:
        """Take the outcome of the point at ``value`` (a results row)."""
        name, f = self.spec.parameter, self.spec.field
        where = f"{name} = {value:g}"
        if row.get("status") != "succeeded":
            self.reason = f"stopped: the point at {where} {row.get('status')} ({row.get('reason')})"
            return
        if row.get("decided") is False or not isinstance(row.get(f), bool):
            self.reason = (f"stopped: the outcome at {where} is undecided" if row.get("decided") is False
                           else f"stopped: the outcome at {where} has no boolean field {f!r}")
            return
        flag = row[f]
        if value == self.low and self.at_low is None:
            self.at_low = flag
        elif value == self.high and self.at_high is None:
            self.at_high = flag
        elif flag == self.at_low:
            self.low = value
        else:
            self.high = value
        if self.at_low is not None and self.at_low == self.at_high:
            self.reason = f"no boundary: {f} is {flag} at both {name} = {self.spec.low:g} and {self.spec.high:g}"

    def row(self) -> dict[str, Any]:
        """The group's line of critical.csv."""
        converged = self.done and self.reason is None
        return {"group": self.group, **self.at, "parameter": self.spec.parameter, "field": self.spec.field,
                "low": self.low if converged else None, "high": self.high if converged else None,
                "critical": 0.5 * (self.low + self.high) if converged else None,
                f"{self.spec.field}_at_low": self.at_low, "reason": self.reason or ""}


# ---------------------------------------------------------------------------------------------- tables
def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, dict)):
        return json.dumps(value)
    return str(value)


def _parse(cell: str) -> Any:
    if cell == "":
        return None
    if cell in ("True", "False"):
        return cell == "True"
    try:
        return int(cell) if cell.lstrip("-").isdigit() else float(cell)
    except ValueError:
        return json.loads(cell) if cell[:1] in "[{" else cell


def write_table(path: Path, rows: Iterable[Mapping[str, Any]], leading: Iterable[str] = ()) -> None:
    """A CSV of ``rows`` (columns: ``leading``, then every other key in first-seen order), replaced whole."""
    rows = list(rows)
    columns = list(leading)
    for r in rows:
        columns += [k for k in r if k not in columns]
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        w.writerows([_cell(r.get(c)) for c in columns] for r in rows)
    os.replace(tmp, path)


def read_table(path: Path) -> list[dict[str, Any]]:
    """The rows of a CSV written by :func:`write_table`, cells parsed back to bool, int, float or text."""
    with path.open(newline="", encoding="utf-8") as fh:
        return [{k: _parse(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def write_parquet(path: Path, rows: list[Mapping[str, Any]]) -> None:
    """The results as Parquet (pyarrow infers each column's type; a column of mixed types is text)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    columns: list[str] = []
    for r in rows:
        columns += [k for k in r if k not in columns]
    arrays = {}
    for c in columns:
        values = [r.get(c) for r in rows]
        try:
            arrays[c] = pa.array(values)
        except (pa.ArrowInvalid, pa.ArrowTypeError):
            arrays[c] = pa.array([None if v is None else _cell(v) for v in values])
    pq.write_table(pa.table(arrays), path)


# ---------------------------------------------------------------------------------------------- progress
class SweepProgress:
    """Finished, failed and remaining points and the time left: one line rewritten in place on a terminal,
    else a line per finished point."""

    def __init__(self, stream: TextIO, clock: Callable[[], float] = time.monotonic):
        self.stream, self.clock = stream, clock
        self.terminal = stream.isatty()
        self.start = clock()

    def line(self, finished: int, failed: int, remaining: int, ran: int) -> str:
        """The progress line; the time left is the remaining points at the rate the ``ran`` points of this
        session finished (which already holds the cluster's parallelism)."""
        elapsed = self.clock() - self.start
        parts = [f"{finished} finished ({failed} failed)", f"{remaining} remaining", f"{format_duration(elapsed)}"]
        if ran and remaining:
            parts.append(f"about {format_duration(elapsed / ran * remaining)} left")
        return "egress sweep: " + ", ".join(parts)

    def show(self, text: str, final: bool = False) -> None:
        if self.terminal:
            self.stream.write("\r\x1b[K" + text + ("\n" if final else ""))
        else:
            self.stream.write(text + "\n")
        self.stream.flush()


# ---------------------------------------------------------------------------------------------- the sweep
def plan(spec: SweepSpec) -> tuple[list[Task], list[Bisection]]:
    """The fixed points (grid combinations and listed points) and the bisections of a SPEC."""

    def task(role: str, group: str, varied: dict[str, Any]) -> Task:
        overrides = {**spec.fixed, **varied}
        return Task(point_id(overrides), role, group, varied, overrides)

    combos = spec.combinations()
    label = [", ".join(f"{n}={v}" for n, v in c.items()) for c in combos]
    fixed = [task("point", "", dict(p)) for p in spec.points]
    if spec.bisect is None:
        return [task("grid", "", c) for c in combos if c] + fixed, []
    return fixed, [Bisection(spec.bisect, g, c) for g, c in zip(label, combos)]


def bisect_task(spec: SweepSpec, b: Bisection, value: float) -> Task:
    varied = {**b.at, b.spec.parameter: value}
    overrides = {**spec.fixed, **varied}
    return Task(point_id(overrides), "bisect", b.group, varied, overrides)


def open_dir(spec: SweepSpec, out: Path) -> dict[str, dict[str, Any]]:
    """Create or reopen the sweep directory; the succeeded rows it holds, by point id."""
    state = {"spec": str(spec.path), "fingerprint": spec.fingerprint(), "varied": spec.varied,
             "bisect": spec.bisect.__dict__ if spec.bisect else None}
    f = out / STATE
    if f.is_file():
        held = json.loads(f.read_text())
        if held.get("fingerprint") != state["fingerprint"]:
            raise SweepError(f"'{out}' holds a sweep of another SPEC or scenario ({held.get('spec')}); "
                             f"use another --out, or remove it to start again")
    out.mkdir(parents=True, exist_ok=True)
    f.write_text(json.dumps(state, indent=2) + "\n")
    rows = read_table(out / RESULTS) if (out / RESULTS).is_file() else []
    return {r["point_id"]: r for r in rows if r.get("status") == "succeeded"}


def _client(scheduler: str | None, workers: int):
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout="10s"), None
        except (OSError, TimeoutError) as exc:
            raise SweepError(f"no Dask scheduler at {scheduler}: {exc}") from None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=False, dashboard_address=None)
    return Client(cluster), cluster


def sweep(spec: SweepSpec, out: Path, workers: int | None = None, scheduler: str | None = None,
          stream: TextIO = sys.stderr) -> tuple[int, list[dict[str, Any]]]:
    """Run every point of ``spec`` not already done in ``out``; returns the exit code and the rows.

    Exit code: 0 every point succeeded (a run's outcome, climbed or not, is a success), 1 some failed or
    were refused, or the sweep was stopped by a signal.

    Raises:
        SweepError: ``out`` holds another SPEC's sweep, or the scheduler cannot be reached.
    """
    from distributed import CancelledError
    from distributed.comm import CommClosedError
    from distributed.scheduler import KilledWorker

    out = out.resolve()
    kept = open_dir(spec, out)
    fixed, bisections = plan(spec)
    rows: dict[str, dict[str, Any]] = {}
    progress = SweepProgress(stream)
    client, cluster = _client(scheduler, workers or os.cpu_count() or 1)
    in_flight: dict[Any, Task] = {}
    ran = 0

    def row_of(t: Task, result: Mapping[str, Any]) -> dict[str, Any]:
        r = {"point_id": t.point_id, "role": t.role, "group": t.group, **t.varied,
             **{k: result.get(k) for k in TRAILING}, **result.get("outcome", {})}
        if result.get("run_dir"):
            r["run_dir"] = os.path.relpath(result["run_dir"], out)
        return r

    def settle(t: Task, r: dict[str, Any]) -> None:
        rows[t.point_id] = r
        if t.role == "bisect":
            for b in bisections:
                if b.group == t.group and t.varied[b.spec.parameter] in b.wanted():
                    b.record(t.varied[b.spec.parameter], r)

    def launch_wanted() -> None:
        """Submit what is wanted and not running; settle from the kept rows what they already answer."""
        changed = True
        while changed:
            changed = False
            wanted = list(fixed) + [bisect_task(spec, b, v) for b in bisections for v in b.wanted()]
            for t in wanted:
                if t.point_id in rows or t in in_flight.values():
                    continue
                if t.point_id in kept:
                    settle(t, {**kept[t.point_id], "role": t.role, "group": t.group})
                    changed = True
                    continue
                fut = client.submit(run_point, str(spec.scenario), t.overrides, str(out / "runs" / t.point_id),
                                    spec.processes, key=f"point-{t.point_id}", pure=False)
                in_flight[fut] = t

    def remaining() -> int:
        return len([t for t in fixed if t.point_id not in rows]) + sum(b.remaining() for b in bisections)

    def failed() -> int:
        return sum(r.get("status") != "succeeded" for r in rows.values())

    def save() -> None:
        write_table(out / RESULTS, rows.values(), LEADING)

    stopped = None
    try:
        with StopSignals() as signals:
            launch_wanted()
            if kept:
                stream.write(f"egress sweep: {len(rows)} points already done in {out}\n")
            while in_flight:
                stopped = signals.reason()
                if stopped:
                    break
                done = [f for f in in_flight if f.done()]
                if not done:
                    time.sleep(POLL_S)
                    continue
                for fut in done:
                    t = in_flight.pop(fut)
                    try:
                        result = fut.result()
                    except (KilledWorker, CancelledError, CommClosedError) as exc:
                        result = {"status": "failed", "reason": f"the Dask worker was lost: {type(exc).__name__}: {exc}"}
                    ran += 1
                    settle(t, row_of(t, result))
                    save()
                    if not progress.terminal:
                        v = ", ".join(f"{k}={val}" for k, val in t.varied.items())
                        progress.show(f"egress sweep: point {t.point_id} ({v}): {result['status']}"
                                      + (f" ({result['reason']})" if result.get("reason") else ""))
                launch_wanted()
                if progress.terminal:
                    progress.show(progress.line(len(rows), failed(), remaining(), ran))
    finally:
        if stopped or in_flight:
            stop_running()
            client.cancel(list(in_flight))
        client.close()
        if cluster is not None:
            cluster.close()
    save()
    ordered = list(rows.values())
    write_parquet(out / PARQUET, ordered)
    if bisections:
        write_table(out / CRITICAL, [b.row() for b in bisections], ("group",))
    progress.show(progress.line(len(rows), failed(), remaining(), ran)
                  + (f"; stopped: {stopped}, rerun the same command to resume" if stopped else ""), final=True)
    return (launch.EXIT_FAILED if stopped or failed() else launch.EXIT_OK), ordered
