"""The ``egress`` command.

``egress run SCENARIO [--set NAME=VALUE ...] [--in-process] [--out DIR] [--duration S] [--record WHAT]
[--quiet] [--progress-every S]``
    run a scenario (ROS 2 parameter file), with parameters overridden; separate processes by default.
    Progress goes to stderr (one line rewritten in place on a terminal, else a line every
    ``--progress-every`` seconds); stdout carries only the summary JSON. SIGINT, SIGTERM and SIGHUP
    fail the run with the bag closed and summary.json written (exit 1).
``egress bag info BAG``
    topics, message counts and time span of a recorded bag.
``egress bag recover BAG``
    rebuild a readable, indexed bag from the MCAP file of a run that never closed it (SIGKILL, power cut).
``egress bag rerun BAG [--out FILE]``
    convert a bag to a Rerun recording.
``egress bag scene BAG [--time S] [--out FILE]``
    a PNG of the 3-D scene (``/egress/scene``) at the view step nearest a time.
``egress bag export BAG [--topics TOPIC ...] [--format csv|parquet] [--out DIR]``
    time histories of the payload topics, one table per topic with named columns.
``egress sweep SPEC [--out DIR] [--workers N] [--scheduler ADDRESS]``
    every point of a sweep SPEC one ``egress run``, on a Dask cluster; results.csv, resumable.
``egress replay BAG --node vehicle_node|flow_node [--until STEP] [--set NAME=VALUE ...] [--to-rerun FILE]``
    re-drive one node from a recorded run under the lockstep and compare what it publishes with the bag:
    ``identical over N steps`` (exit 0) or the first differing step, topic and field with both values (exit 1).
``egress redrive RUN_DIR [--until STEP] [--set NAME=VALUE ...] [--out FILE]``
    a wet run's recorded hull motion driven through the flow again with changed flow settings (a finer grid,
    the propellers out of the flow): the hull's flow load of every step beside the recorded one (CSV).
``egress report RUN_DIR [--out DIR] [--times T,T,...] [--field NAME]``
    the egress paper's result figures (PNG) and report.md from a run directory, or a sweep's map.
``egress validate CASE [--resolution N] [--single] --out DIR``
    a validation case of the flow solver at N and 2N cells (order of convergence).

Exit codes: 0 succeeded, 1 run failed, 2 bad input.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from egress_msgs_py import topics
from egress_msgs_py.params import SCHEMA, ParameterError, parse_assignment

from . import bag, launch
from .bag_export import FORMATS
from .progress import Reporter


def _cmd_run(args: argparse.Namespace) -> int:
    try:
        if not args.progress_every > 0.0:
            raise ParameterError(f"--progress-every {args.progress_every:g} is not allowed: expected seconds > 0")
        overrides = dict(parse_assignment(a) for a in args.set)
        if args.record is not None:
            overrides["run.record"] = args.record
        prep = launch.prepare(args.scenario, args.out, args.duration, overrides)
        launch.create_out_dir(prep)
    except ParameterError as exc:
        print(f"egress run: {exc}", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    print(f"egress run: {prep.run_id} ({'one process' if args.in_process else 'separate processes'}) -> {prep.bag_dir}",
          file=sys.stderr)
    reporter = None if args.quiet else Reporter(sys.stderr, args.progress_every, time.monotonic)
    summary = launch.run(prep, in_process=args.in_process, progress=reporter)
    print(json.dumps({k: summary[k] for k in ("status", "reason", "steps", "sim_time_s", "wall_time_s", "outcome")},
                     indent=2, allow_nan=False))
    return launch.exit_code(summary)


def _cmd_bag_info(args: argparse.Namespace) -> int:
    try:
        info = bag.info(args.bag)
    except bag.BagError as exc:
        print(f"egress bag info: {exc}", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    print(bag.format_info(info))
    return launch.EXIT_OK


def _cmd_bag_recover(args: argparse.Namespace) -> int:
    from . import bag_recovery

    try:
        bag.info(args.bag)
    except bag.BagError:
        pass  # unreadable: recover it
    else:
        print(f"egress bag recover: '{args.bag}' reads back with its index; nothing to recover")
        return launch.EXIT_OK
    try:
        kept = bag_recovery.recover(args.bag)
    except bag.BagError as exc:
        print(f"egress bag recover: {exc}", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    print(f"egress bag recover: '{args.bag}' rebuilt with its index: kept {kept.messages} messages ({kept.steps} "
          f"clock steps), simulated time {kept.start_s:.6f} .. {kept.end_s:.6f} s; the unindexed original is "
          f"{kept.original}")
    return launch.EXIT_OK


def _cmd_bag_scene(args: argparse.Namespace) -> int:
    from . import scene_figure

    try:
        stamp, markers = scene_figure.step_markers(args.bag, args.time)
    except bag.BagError as exc:
        print(f"egress bag scene: {exc}", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    out = args.out or Path(args.bag) / "scene.png"
    scene_figure.draw(markers, out, f"/egress/scene at t = {stamp * 1e-9:.3f} s ({Path(args.bag).name})")
    print(f"egress bag scene: wrote {out}")
    return launch.EXIT_OK


def _cmd_bag_rerun(args: argparse.Namespace) -> int:
    from . import rerun_export

    try:
        out = rerun_export.export(args.bag, args.out)
    except bag.BagError as exc:
        print(f"egress bag rerun: {exc}", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    print(f"egress bag rerun: wrote {out} (view with: rerun {out})")
    return launch.EXIT_OK


def _cmd_bag_export(args: argparse.Namespace) -> int:
    from . import bag_export

    try:
        written = bag_export.export(args.bag, args.out or args.bag / "export", args.topics, args.format)
    except (bag.BagError, ValueError) as exc:
        print(f"egress bag export: {exc}", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    for f, t in written:
        print(f"egress bag export: wrote {f} ({len(t.stamp_ns)} rows, {len(t.columns) + 3} columns)")
    return launch.EXIT_OK


def _cmd_replay(args: argparse.Namespace) -> int:
    from egress_msgs_py.errors import ConfigError

    from . import replay

    try:
        overrides = dict(parse_assignment(a) for a in args.set)
        result = replay.replay(args.bag, args.node, args.until, overrides, args.to_rerun)
    except (bag.BagError, replay.ReplayError, ParameterError, ConfigError) as exc:
        print(f"egress replay: {exc}", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    print(f"egress replay: {result.line()}")
    if args.to_rerun:
        print(f"egress replay: wrote {args.to_rerun} (view with: rerun {args.to_rerun})")
    return launch.EXIT_OK if result.identical else launch.EXIT_FAILED


def _cmd_redrive(args: argparse.Namespace) -> int:
    from egress_msgs_py.errors import ConfigError, ModelError

    from . import redrive

    out = args.out or args.run_dir / "redrive.csv"
    try:
        overrides = dict(parse_assignment(a) for a in args.set)
        loads, recorded, params = redrive.redrive(args.run_dir, overrides, args.until, out)
    except (bag.BagError, ParameterError, ConfigError) as exc:
        print(f"egress redrive: {exc}", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    except ModelError as exc:
        print(f"egress redrive: the flow failed: {exc}", file=sys.stderr)
        return launch.EXIT_FAILED
    diff = abs(loads.force - recorded).max(axis=0)
    print(f"egress redrive: {len(recorded)} steps on {params['flow.grid.cells_x']} x {params['flow.grid.cells_z']} "
          f"cells; the hull flow force differs from the recorded by at most {diff[0] / 1e3:.3f} kN along x and "
          f"{diff[2] / 1e3:.3f} kN along z; wrote {out}")
    return launch.EXIT_OK


def _cmd_sweep(args: argparse.Namespace) -> int:
    from . import sweep, sweep_spec

    if args.workers is not None and args.workers < 1:
        print(f"egress sweep: --workers {args.workers} is not allowed: expected 1 or more", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    try:
        spec = sweep_spec.read(args.spec)
        out = args.out or Path("bags") / f"sweep-{args.spec.stem}"
        code, rows = sweep.sweep(spec, out, args.workers, args.scheduler)
    except sweep_spec.SweepError as exc:
        print(f"egress sweep: {exc}", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    print(f"egress sweep: {len(rows)} points in {out / sweep.RESULTS}")
    return code


def _times(text: str) -> list[float]:
    """``--times``: comma-separated simulated times in s."""
    try:
        return [float(t) for t in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a comma-separated list of times in s, e.g. 0,2.5,8") from None


def _cmd_report(args: argparse.Namespace) -> int:
    from . import report, run_data, sweep_report

    if sweep_report.is_sweep(args.run_dir):
        try:
            files = sweep_report.write_report(args.run_dir, args.out or args.run_dir / "report", args.field)
        except sweep_report.SweepReportError as exc:
            print(f"egress report: {exc}", file=sys.stderr)
            return launch.EXIT_BAD_INPUT
        print(f"egress report: wrote {', '.join(str(f) for f in files)}")
        return launch.EXIT_OK
    try:
        data = run_data.read_run(args.run_dir)
        files = report.write_report(data, args.out or args.run_dir / "report", args.times)
    except (bag.BagError, report.TimesError) as exc:
        print(f"egress report: {exc}", file=sys.stderr)
        return launch.EXIT_BAD_INPUT
    print(f"egress report: wrote {', '.join(str(f) for f in files)}")
    return launch.EXIT_OK


def _cmd_validate(args: argparse.Namespace) -> int:
    from egress_flow.validation import command

    return command.command(args, "egress validate")


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="egress", description="Amphibious-vehicle water-egress simulator.")
    sub = ap.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scenario")
    run.add_argument("scenario", type=Path, help="ROS 2 parameter file under scenarios/")
    run.add_argument("--in-process", action="store_true", help="all nodes in one process and one executor")
    run.add_argument("--out", type=Path, default=Path("bags"), help="parent directory of the run's bag (default: bags)")
    run.add_argument("--duration", type=float, default=None, help="override run.duration_s (s)")
    run.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     help="override a parameter of the scenario (repeatable), e.g. --set flow.window_steps=10")
    run.add_argument("--record", choices=SCHEMA["run.record"].choices, default=None,
                     help="what the bag records (run.record): all messages (default), all but the flow telemetry, "
                          "or the per-step topics every run.record_decimated_s (docs/architecture.md)")
    run.add_argument("--quiet", action="store_true", help="no progress on stderr")
    run.add_argument("--progress-every", type=float, default=10.0, metavar="S",
                     help="wall time between progress lines when stderr is not a terminal (default: 10 s)")
    run.set_defaults(func=_cmd_run)
    bag_p = sub.add_parser("bag", help="recorded bags")
    bag_sub = bag_p.add_subparsers(dest="bag_command", required=True)
    info = bag_sub.add_parser("info", help="topics, message counts, time span")
    info.add_argument("bag", type=Path)
    info.set_defaults(func=_cmd_bag_info)
    rec = bag_sub.add_parser("recover", help="rebuild a readable, indexed bag from a run that never closed it")
    rec.add_argument("bag", type=Path)
    rec.set_defaults(func=_cmd_bag_recover)
    rrd = bag_sub.add_parser("rerun", help="convert to a Rerun recording (.rrd)")
    rrd.add_argument("bag", type=Path)
    rrd.add_argument("--out", type=Path, default=None, help="output file (default: BAG/run.rrd)")
    rrd.set_defaults(func=_cmd_bag_rerun)
    scn = bag_sub.add_parser("scene", help="a PNG of the 3-D scene at a time")
    scn.add_argument("bag", type=Path)
    scn.add_argument("--time", type=float, default=None, help="simulated time, s (default: the last view step)")
    scn.add_argument("--out", type=Path, default=None, help="output file (default: BAG/scene.png)")
    scn.set_defaults(func=_cmd_bag_scene)
    exp = bag_sub.add_parser("export", help="time histories as tables (CSV or Parquet), one per payload topic")
    exp.add_argument("bag", type=Path)
    exp.add_argument("--topics", nargs="+", default=None, metavar="TOPIC",
                     help="payload topics to export, by name or last path element (default: all recorded), "
                          "e.g. body_states vehicle_telemetry")
    exp.add_argument("--format", choices=FORMATS, default="csv", help="table format (default: csv)")
    exp.add_argument("--out", type=Path, default=None, help="output directory (default: BAG/export)")
    exp.set_defaults(func=_cmd_bag_export)
    swp = sub.add_parser("sweep", help="run every point of a sweep SPEC on a Dask cluster (resumable)")
    swp.add_argument("spec", type=Path, help="a sweep SPEC (YAML; docs/studies.md), e.g. sweeps/critical_angle.yaml")
    swp.add_argument("--out", type=Path, default=None, help="sweep directory (default: bags/sweep-<SPEC name>)")
    swp.add_argument("--workers", type=int, default=None, metavar="N",
                     help="points run at once on the local cluster (default: the machine's cores)")
    swp.add_argument("--scheduler", default=None, metavar="ADDRESS",
                     help="an existing Dask scheduler, e.g. tcp://host:8786, instead of a local cluster")
    swp.set_defaults(func=_cmd_sweep)
    rpl = sub.add_parser("replay", help="re-drive one node from a recorded run and compare its output with the bag")
    rpl.add_argument("bag", type=Path, help="a run directory written by 'egress run' (bag and params.yaml)")
    rpl.add_argument("--node", required=True, choices=topics.STEPPED_NODES, help="the node to replay")
    rpl.add_argument("--until", type=int, default=None, metavar="STEP",
                     help="replay steps 0 .. STEP-1 (default: every recorded step)")
    rpl.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     help="change a parameter of the replayed node (repeatable), e.g. --set tire.mu_p=0.5")
    rpl.add_argument("--to-rerun", type=Path, default=None, metavar="FILE",
                     help="also write the replay (recorded inputs, replayed outputs) as a Rerun recording")
    rpl.set_defaults(func=_cmd_replay)
    rdr = sub.add_parser("redrive", help="a wet run's hull motion through the flow again, with changed flow settings")
    rdr.add_argument("run_dir", type=Path, help="a wet run directory written by 'egress run' (bag and params.yaml)")
    rdr.add_argument("--until", type=int, default=None, metavar="STEP",
                     help="re-drive steps 0 .. STEP-1 (default: every recorded step)")
    rdr.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     help="change a flow parameter (repeatable), e.g. --set flow.grid.cells_x=360")
    rdr.add_argument("--out", type=Path, default=None, help="the CSV to write (default RUN_DIR/redrive.csv)")
    rdr.set_defaults(func=_cmd_redrive)
    rep = sub.add_parser("report", help="the egress paper's result figures and report.md from a run, or a sweep's map")
    rep.add_argument("run_dir", type=Path, help="a run directory written by 'egress run' (bag, params.yaml, "
                                                "summary.json), or a sweep directory written by 'egress sweep'")
    rep.add_argument("--out", type=Path, default=None, help="output directory (default: RUN_DIR/report)")
    rep.add_argument("--times", type=_times, default=None, metavar="T,T,...",
                     help="snapshot times in s (default: four spread over the run and the time of the greatest "
                          "extent up the ramp)")
    rep.add_argument("--field", default=None, metavar="NAME",
                     help="for a sweep: the outcome field drawn over the varied parameters (default: max_extent_m)")
    rep.set_defaults(func=_cmd_report)
    val = sub.add_parser("validate", help="run a validation case of the flow solver")
    from egress_flow.validation.command import add_arguments

    add_arguments(val)
    val.set_defaults(func=_cmd_validate)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    raise SystemExit(main())
