"""Progress of a run on the terminal (pure Python, no ROS).

The supervisor hands a :class:`Progress` snapshot to a reporter at every poll of its wall clock
(every 20 ms), and a last one as the run ends; :class:`Reporter` writes it to a stream: one line
rewritten in place (``\\r``) a few times a second when the stream is a terminal, else a plain line
every ``every_s`` seconds of wall time (logs and CI); the last snapshot is always written, and ends
the terminal's line before the supervisor logs the run's end. :func:`format_progress` makes the line.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TextIO

TERMINAL_REFRESH_S = 0.25  # a terminal line is rewritten at most this often: readable, and cheap


@dataclass(frozen=True)
class Progress:
    """A run at one moment.

    Attributes:
        sim_s: simulated time reached, s.
        duration_s: ``run.duration_s`` as steps of ``sim.dt_s``, s.
        wall_s: wall time since the clock started (since the supervisor started while waiting), s.
        phase: the outcome evaluator's phase ("" when it has none).
        waiting_for: nodes not ready yet; non-empty while the run waits at its readiness barrier.
        final: the run has ended (the last snapshot).
    """

    sim_s: float
    duration_s: float
    wall_s: float
    phase: str = ""
    waiting_for: tuple[str, ...] = ()
    final: bool = False


def format_duration(seconds: float) -> str:
    """``42 s``, ``3 min 05 s``, ``2 h 03 min``."""
    s = int(round(seconds))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


def format_progress(p: Progress) -> str:
    """One line: simulated time of the duration, real-time factor, time left at that rate, phase.

    The real-time factor is wall time over simulated time so far; the time left is the simulated time
    still to go times that factor (a run that stops on its outcome may end sooner), not given once the
    run has ended.
    """
    if p.waiting_for:
        return f"egress run: waiting for {', '.join(p.waiting_for)} to be ready ({format_duration(p.wall_s)})"
    parts = [f"{p.sim_s:.2f} / {p.duration_s:.2f} s simulated ({100.0 * p.sim_s / p.duration_s:.0f} %)"]
    if p.sim_s > 0.0:
        factor = p.wall_s / p.sim_s
        parts.append(f"real-time factor {factor:.2f}")
        if not p.final:
            parts.append(f"about {format_duration(max(p.duration_s - p.sim_s, 0.0) * factor)} left")
    if p.phase:
        parts.append(f"phase: {p.phase}")
    return "egress run: " + ", ".join(parts)


class Reporter:
    """Writes progress lines to ``stream``.

    Args:
        stream: where to write (``sys.stderr`` for ``egress run``).
        every_s: wall time between two lines when the stream is not a terminal, s.
        clock: the wall clock (``time.monotonic``).
    """

    def __init__(self, stream: TextIO, every_s: float, clock):
        self.stream = stream
        self.terminal = stream.isatty()
        self.every_s = TERMINAL_REFRESH_S if self.terminal else every_s
        self.clock = clock
        self._last_at = clock()
        self._width = 0  # length of the terminal line on screen

    def __call__(self, p: Progress) -> None:
        now = self.clock()
        if not p.final and now - self._last_at < self.every_s:
            return
        self._last_at = now
        line = format_progress(p)
        if self.terminal:  # the last line stays, and what follows starts on a line of its own
            self.stream.write("\r" + line.ljust(self._width) + ("\n" if p.final else ""))
            self._width = len(line)
        else:
            self.stream.write(line + "\n")
        self.stream.flush()
