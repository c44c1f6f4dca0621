"""The lockstep protocol's bookkeeping (pure Python, no ROS): which messages step k still waits for.

Step k is complete when all of its lockstep messages have arrived (docs/lockstep.md):
body states at t_k (flow), vehicle loads and telemetry for t_k (vehicle), and step
done stamped t_k+1 (flow). Messages of one step reach the supervisor from different
publishers in no fixed order, so it waits for the whole set before it advances the
clock; a step that does not complete within the timeout names the nodes whose
messages are missing.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from egress_msgs_py import topics

REQUIRED: dict[str, str] = {t.name: t.publisher for t in topics.CONTRACT if t.lockstep}
"""The messages of one step, in causal order, with their publishers."""


class ProtocolError(RuntimeError):
    """A message that breaks the lockstep (wrong step)."""


@dataclass
class Lockstep:
    """Arrivals of the current step.

    Args:
        n_steps: steps in the run (k = 0 .. n_steps - 1).
        dt_ns: coupling step, ns.
    """

    n_steps: int
    dt_ns: int
    k: int = 0
    arrived: set[str] = field(default_factory=set)
    step_started_at: float = 0.0
    overdue_step: int = -1
    """The step found overdue at the last check (-1: none)."""

    def step_of(self, topic: str, stamp_ns: int) -> int:
        """The step a lockstep message belongs to (step done is stamped t_k+1)."""
        k, rem = divmod(stamp_ns, self.dt_ns)
        if rem:
            raise ProtocolError(f"{topic} stamped {stamp_ns} ns, not a multiple of the {self.dt_ns} ns step")
        return k - 1 if topic == topics.STEP_DONE else k

    def on_message(self, topic: str, stamp_ns: int) -> bool:
        """Record an arrival; True when the current step is complete."""
        k = self.step_of(topic, stamp_ns)
        if k != self.k:
            raise ProtocolError(f"{topic} for step {k} arrived during step {self.k}")
        if topic in self.arrived:
            raise ProtocolError(f"{topic} arrived twice for step {k}")
        self.arrived.add(topic)
        return self.arrived >= REQUIRED.keys()

    def advance(self, now: float) -> None:
        self.k += 1
        self.arrived = set()
        self.step_started_at = now

    @property
    def last_step(self) -> bool:
        return self.k + 1 >= self.n_steps

    def missing(self) -> list[str]:
        """Topics step k still waits for."""
        return [t for t in REQUIRED if t not in self.arrived]

    def culprits(self) -> list[str]:
        """Nodes whose messages step k still waits for, in contract order."""
        out: list[str] = []
        for t in self.missing():
            if REQUIRED[t] not in out:
                out.append(REQUIRED[t])
        return out

    def timeout_reason(self, now: float, timeout_s: float) -> str | None:
        """The failure reason if step k has waited longer than ``timeout_s`` at two consecutive checks, else
        None.

        The first overdue check only marks the step: when the supervisor's own thread was held (in one process
        it shares the executor with the nodes, whose step can outlast the timeout on a loaded machine), the
        messages that ended the step may be queued behind the poll that finds it overdue; the next poll comes
        after them, so a step is failed only when its messages are still missing then.
        """
        if now - self.step_started_at <= timeout_s:
            return None
        if self.overdue_step != self.k:
            self.overdue_step = self.k
            return None
        # The first missing message in causal order names the node that did not answer.
        first = self.missing()[0]
        return (f"step {self.k}: no {first} from {REQUIRED[first]} within {timeout_s:g} s "
                f"(still waiting for {', '.join(self.missing())})")
