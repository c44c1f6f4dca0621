"""The progress line of ``egress run``: its values, and how it reaches a terminal or a log."""

from __future__ import annotations

import io

from egress_supervisor.progress import Progress, Reporter, format_duration, format_progress


def test_the_line_gives_simulated_time_real_time_factor_time_left_and_phase():
    line = format_progress(Progress(sim_s=3.5, duration_s=14.0, wall_s=14.0, phase="on the ramp"))
    # 14 s of wall time for 3.5 s simulated: factor 4; the 10.5 s still to simulate take 42 s at that rate.
    assert line == ("egress run: 3.50 / 14.00 s simulated (25 %), real-time factor 4.00, about 42 s left, "
                    "phase: on the ramp")


def test_no_factor_before_the_first_step_no_phase_when_the_evaluator_has_none_and_no_time_left_at_the_end():
    assert format_progress(Progress(0.0, 8.0, 0.3)) == "egress run: 0.00 / 8.00 s simulated (0 %)"
    assert format_progress(Progress(8.0, 8.0, 2.0)).endswith("real-time factor 0.25, about 0 s left")
    assert format_progress(Progress(2.46, 8.0, 2.0, final=True)) == ("egress run: 2.46 / 8.00 s simulated (31 %), "
                                                                     "real-time factor 0.81")


def test_waiting_at_the_readiness_barrier_names_the_nodes():
    line = format_progress(Progress(0.0, 8.0, 4.2, waiting_for=("flow_node", "vehicle_node")))
    assert line == "egress run: waiting for flow_node, vehicle_node to be ready (4 s)"


def test_durations_read_in_seconds_minutes_or_hours():
    assert [format_duration(s) for s in (42.4, 125.0, 7380.0)] == ["42 s", "2 min 05 s", "2 h 03 min"]


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_log_gets_a_plain_line_every_period_and_the_last():
    out, clock = io.StringIO(), Clock()
    report = Reporter(out, every_s=10.0, clock=clock)
    for t in range(0, 35):  # polled every second of wall time, 0.1 s simulated each
        clock.t = float(t)
        report(Progress(0.1 * t, 8.0, float(t), final=t == 34))
    lines = out.getvalue().splitlines()
    assert [line.split(" / ")[0] for line in lines] == ["egress run: 1.00", "egress run: 2.00", "egress run: 3.00",
                                                        "egress run: 3.40"]
    assert "\r" not in out.getvalue()


def test_a_terminal_gets_one_line_rewritten_in_place():
    out, clock = Terminal(), Clock()
    report = Reporter(out, every_s=10.0, clock=clock)
    clock.t = 0.3
    report(Progress(1.0, 8.0, 0.3, phase="approaching the ramp"))
    clock.t = 0.4  # within the refresh interval: nothing written
    report(Progress(1.2, 8.0, 0.4))
    clock.t = 0.6
    report(Progress(2.0, 8.0, 0.6))
    clock.t = 0.61  # the run's end is written at once
    report(Progress(2.02, 8.0, 0.61, final=True))
    first = format_progress(Progress(1.0, 8.0, 0.3, phase="approaching the ramp"))
    second = format_progress(Progress(2.0, 8.0, 0.6))
    last = format_progress(Progress(2.02, 8.0, 0.61, final=True))
    # A shorter line is padded over a longer one; the last stays, and what follows starts on a line of its own.
    assert out.getvalue() == "\r" + first + "\r" + second.ljust(len(first)) + "\r" + last.ljust(len(second)) + "\n"
