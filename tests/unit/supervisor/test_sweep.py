"""Sweep SPECs, the bisection and the results table (no runs)."""

from __future__ import annotations

import math

import pytest

from egress_supervisor import sweep, sweep_spec
from egress_supervisor.sweep_spec import Bisect, SweepError


def write(tmp_path, text, name="spec.yaml"):
    (tmp_path / "base.yaml").write_text("/**:\n  ros__parameters: {}\n")
    f = tmp_path / name
    f.write_text(text)
    return f


def test_a_spec_reads_with_its_scenario_relative_to_it_and_its_values_checked(tmp_path):
    spec = sweep_spec.read(write(tmp_path, """
scenario: base.yaml
set: {run.duration_s: 8}
grid: {powertrain.torque_scale: [0.5, 1.0], substrate.angle_deg: [20, 25, 30]}
points: [{substrate.mu_p: 0.45}]
"""))
    assert spec.scenario == (tmp_path / "base.yaml").resolve() and spec.processes == "one"
    assert spec.fixed == {"run.duration_s": 8.0} and spec.grid["substrate.angle_deg"] == [20.0, 25.0, 30.0]
    assert spec.varied == ["powertrain.torque_scale", "substrate.angle_deg", "substrate.mu_p"]
    fixed, bisections = sweep.plan(spec)
    assert len(fixed) == 7 and not bisections
    assert len({t.point_id for t in fixed}) == 7
    assert fixed[0].overrides == {"run.duration_s": 8.0, "powertrain.torque_scale": 0.5, "substrate.angle_deg": 20.0}
    assert sweep_spec.point_id({"b": 1, "a": 2.0}) == sweep_spec.point_id({"a": 2.0, "b": 1})


@pytest.mark.parametrize("text, message", [
    ("scenario: base.yaml\ngrid: {substrate.angel_deg: [20]}\n", "unknown parameter 'substrate.angel_deg'"),
    ("scenario: base.yaml\ngrid: {substrate.angle_deg: [95]}\n", "substrate.angle_deg"),
    ("scenario: base.yaml\ngrids: {substrate.angle_deg: [20]}\n", "unknown key 'grids'; expected scenario, set"),
    ("scenario: nowhere.yaml\ngrid: {substrate.angle_deg: [20]}\n", "scenario 'nowhere.yaml' not found"),
    ("scenario: base.yaml\n", "nothing to run"),
    ("scenario: base.yaml\nprocesses: two\ngrid: {substrate.angle_deg: [20]}\n", "expected one of one, three"),
    ("scenario: base.yaml\nbisect: {parameter: substrate.angle_deg, low: 30, high: 20, tolerance: 1, field: climbed}\n",
     "expected low < high"),
    ("scenario: base.yaml\nbisect: {parameter: substrate.angle_deg, low: 10, high: 20, tolerance: 20, field: climbed}\n",
     "0 < tolerance < high - low"),
    ("scenario: base.yaml\nbisect: {parameter: vehicle.model, low: 10, high: 20, tolerance: 1, field: climbed}\n",
     "expected a parameter of kind double"),
    ("scenario: base.yaml\nbisect: {parameter: substrate.angle_deg, low: 10}\n", "exactly the keys"),
    ("- not a mapping\n", "expected a mapping"),
])
def test_a_bad_spec_gets_one_line_naming_what_is_wrong(tmp_path, text, message):
    with pytest.raises(SweepError) as exc:
        sweep_spec.read(write(tmp_path, text))
    assert message in str(exc.value) and "\n" not in str(exc.value)


def run_bisection(boundary, low=10.0, high=40.0, tol=0.5, climbs_below=True):
    b = sweep.Bisection(Bisect("substrate.angle_deg", low, high, tol, "climbed"), "g", {})
    calls = 0
    while b.wanted():
        for v in b.wanted():
            calls += 1
            b.record(v, {"status": "succeeded", "decided": True, "climbed": (v < boundary) == climbs_below})
    return b, calls


@pytest.mark.parametrize("boundary", [10.3, 23.37, 27.25, 39.9])
def test_the_bisection_brackets_a_known_boundary_within_its_tolerance_in_the_fewest_runs(boundary):
    b, calls = run_bisection(boundary)
    assert b.reason is None and b.low < boundary <= b.high and b.high - b.low <= 0.5
    assert calls == 2 + math.ceil(math.log2(30.0 / 0.5))
    row = b.row()
    assert row["low"] == b.low and row["critical"] == pytest.approx(0.5 * (b.low + b.high))
    b, _ = run_bisection(boundary, climbs_below=False)  # either direction of the flip
    assert b.low < boundary <= b.high


def test_a_bisection_without_a_flip_or_with_a_failed_point_stops_with_its_reason():
    b, calls = run_bisection(50.0)
    assert calls == 2 and b.reason == "no boundary: climbed is True at both substrate.angle_deg = 10 and 40"
    assert b.row()["critical"] is None
    b = sweep.Bisection(Bisect("substrate.angle_deg", 10.0, 40.0, 0.5, "climbed"), "g", {})
    b.record(10.0, {"status": "failed", "reason": "step 9: hull flow force x ..."})
    assert b.done and b.reason == "stopped: the point at substrate.angle_deg = 10 failed (step 9: hull flow force x ...)"
    b = sweep.Bisection(Bisect("substrate.angle_deg", 10.0, 40.0, 0.5, "climbed"), "g", {})
    b.record(10.0, {"status": "succeeded", "decided": False, "climbed": False})
    assert b.reason == "stopped: the outcome at substrate.angle_deg = 10 is undecided"


def test_the_results_table_reads_back_what_it_wrote(tmp_path):
    rows = [{"point_id": "a", "x": 0.1 + 0.2, "climbed": True, "reason": "outcome decided, twice", "n": 3},
            {"point_id": "b", "x": -2.5, "climbed": False, "reason": None, "extra": [1.0, 2.0]}]
    sweep.write_table(tmp_path / "r.csv", rows, ("point_id",))
    back = sweep.read_table(tmp_path / "r.csv")
    assert back[0] == {**rows[0], "extra": None} and back[1] == {**rows[1], "n": None}


def test_a_sweep_directory_of_another_spec_is_refused(tmp_path):
    one = sweep_spec.read(write(tmp_path, "scenario: base.yaml\ngrid: {substrate.angle_deg: [20, 25]}\n", "one.yaml"))
    other = sweep_spec.read(write(tmp_path, "scenario: base.yaml\ngrid: {substrate.angle_deg: [20, 30]}\n", "two.yaml"))
    out = tmp_path / "out"
    assert sweep.open_dir(one, out) == {}
    sweep.write_table(out / sweep.RESULTS, [{"point_id": "p", "status": "succeeded"}, {"point_id": "q", "status": "failed"}])
    assert list(sweep.open_dir(one, out)) == ["p"]  # the same SPEC again: its succeeded rows are kept
    with pytest.raises(SweepError, match="holds a sweep of another SPEC or scenario .*one.yaml.*use another --out"):
        sweep.open_dir(other, out)


class Tty:
    def __init__(self, terminal):
        self.text, self.terminal = "", terminal

    def isatty(self):
        return self.terminal

    def write(self, s):
        self.text += s

    def flush(self):
        pass


def test_the_progress_line_counts_points_and_estimates_the_time_left_from_the_points_run():
    now = [100.0]
    tty = Tty(True)
    p = sweep.SweepProgress(tty, lambda: now[0])
    now[0] = 160.0  # 3 points finished in 60 s (on however many workers): 5 more take 100 s at that rate
    line = p.line(finished=4, failed=1, remaining=5, ran=3)
    assert line == "egress sweep: 4 finished (1 failed), 5 remaining, 1 min 00 s, about 1 min 40 s left"
    p.show(line)
    p.show("done", final=True)
    assert tty.text == "\r\x1b[K" + line + "\r\x1b[Kdone\n"  # rewritten in place, the last line ended
    log = Tty(False)
    q = sweep.SweepProgress(log, lambda: now[0])
    q.show("egress sweep: point abc: succeeded")
    assert log.text == "egress sweep: point abc: succeeded\n"
    assert "left" not in p.line(finished=9, failed=0, remaining=0, ran=9)


def test_a_point_runs_with_one_blas_thread_unless_told_otherwise():
    env = sweep.point_environment({"PATH": "/bin"})
    assert env == {"PATH": "/bin", "OPENBLAS_NUM_THREADS": "1"}
    assert sweep.point_environment({"OPENBLAS_NUM_THREADS": "4"})["OPENBLAS_NUM_THREADS"] == "4"
