"""`egress redrive`: a wet run's recorded hull motion through the flow again (egress_flow.prescribed_motion).

With the run's own settings the re-driven hull load is the recorded one bit for bit: the prescribed motion
puts the hull where the run had it and the flow node's own coupling computes the load. With the
propellers taken out of the flow the water's load on the hull changes while the motion stays the run's.
Bad input (a dry run, steps the run does not have) is one line and exit 2; a flow that refuses the motion
under the changed settings one line and exit 1."""

from __future__ import annotations

import numpy as np
import pytest

from egress_supervisor import cli, redrive

STEPS = 40


@pytest.fixture(scope="module")
def swim(recorded_run):
    return recorded_run("swim_to_ramp_25deg.yaml", STEPS * 0.002)


@pytest.fixture(scope="module")
def dry(recorded_run):
    return recorded_run("dry_ramp_25deg.yaml", 0.01)


def test_the_run_own_settings_repeat_the_recorded_hull_load_exactly(swim, tmp_path, capsys):
    out = tmp_path / "same.csv"
    assert cli.main(["redrive", str(swim), "--out", str(out)]) == 0
    assert "differs from the recorded by at most 0.000 kN along x and 0.000 kN along z" in capsys.readouterr().out
    table = np.loadtxt(out, delimiter=",", skiprows=1)
    assert table.shape == (STEPS, len(redrive.COLUMNS))
    np.testing.assert_array_equal(table[:, 3], table[:, 1])
    np.testing.assert_array_equal(table[:, 4], table[:, 2])
    assert np.all(table[1:, 6] > 1e3)  # the propellers push from the second step on (the first has no advance speed)


def test_the_propellers_out_of_the_flow_change_the_load_not_the_motion(swim, tmp_path):
    loads, recorded, params = redrive.redrive(swim, {"flow.disc.in_flow": False}, None, tmp_path / "nodisc.csv")
    assert params["flow.disc.in_flow"] is False
    assert loads.force.shape == recorded.shape == (STEPS, 3)
    # the same motion: the first step's load (before any thrust reached the water) is the recorded one
    np.testing.assert_array_equal(loads.force[0], recorded[0])
    assert np.max(np.abs(loads.force[1:] - recorded[1:])) > 100.0


def test_bad_input_is_one_line(swim, dry, capsys):
    assert cli.main(["redrive", str(swim), "--until", str(STEPS + 1)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"the run has {STEPS} complete steps" in err
    assert cli.main(["redrive", str(dry)]) == 2
    assert "is a dry run" in capsys.readouterr().err


def test_a_flow_that_refuses_the_motion_fails_in_one_line(swim, tmp_path, capsys):
    """A domain 6 m high (5 m of water) has its top within the load's sampling offset of the hull's deck."""
    out = tmp_path / "low.csv"
    assert cli.main(["redrive", str(swim), "--set", "flow.domain.height=6", "--set", "flow.grid.cells_z=24",
                     "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "the flow failed: body 'hull' reaches z" in err
    assert not out.exists()
