"""Small-amplitude sweeps through the real lockstep against the independent linear 7-DOF ride model
(egress_vehicle.ride_reference): scenarios/ride_bounce_sweep.yaml shortened to a 100 m sweep of 2 mm from
0.5 Hz to 16 Hz at 70 km/h (through body pitch, about 1 Hz, bounce, 2.4 Hz, and wheel hop, 11-13 Hz), as a
bounce sweep and a roll sweep, each from rest in its static equilibrium (init.static).

* Natural frequencies: each sweep's recorded coordinates and rates, with the road and the forward speed as
  inputs, identify a linear model by least squares (egress_supervisor.ride_response), whose eigenvalues
  give the node response's natural
  frequencies: the bounce sweep the symmetric modes (bounce, pitch, each axle's wheel hop), the roll sweep
  the antisymmetric ones (roll, each axle's tramp). The fit is exact on the reference's own response
  (test below), so what is left is the nodes' physics against the model's.
* Transmissibility: road under the front wheels to heave and pitch, Y(f)/R(f) over the bounce record, which
  starts at rest and ends there; heave away from the notch where the front and rear inputs cancel
  (v / 2L), pitch from 1.1 Hz to 2 Hz below its notch (v / L). Below 1.1 Hz, where the pitch input
  1 - e^(-iωL/v) is small, the nodes' pitch is 2-4 % below the model's: the road's second-order fore-aft
  tyre force (its mean a drag of 2 N, the dampers' work, which slows the vehicle by 0.14 %) pitches the
  body by up to 3e-5 rad, a response quadratic in the amplitude that the linear model has no term for
  (docs/ride.md). With the nodes' fore-aft tyre force beyond the model's slope term as an input of the
  model, pitch agrees within 2 % from 0.8 Hz. Roll from the roll sweep, away from its notch (v / 2L).

Why 2 % is attainable: at 2 mm the tyres never leave the road and every force is linear but for terms
of order (amplitude / wheel height)^2; the implicit midpoint rule at 2 ms shifts a 13 Hz mode by
(ωh)^2/12 = 0.2 %; and the model carries the terms a rigid-wheeled multibody vehicle has and the
textbook 7-DOF drops (several per cent here: tests/unit/vehicle/test_ride_reference.py).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal

from egress_msgs_py import topics
from egress_supervisor.bag import payloads
from egress_supervisor.ride_response import RideRecord, identified_frequencies, transmissibility
from egress_vehicle.ride_reference import RideConfig, RideReference

SWEEP = {"substrate.road.start_x_m": 12.0, "substrate.road.length_m": 100.0, "substrate.road.sweep_end_hz": 16.0,
         "substrate.road.amplitude_m": 0.002}
DURATION = 6.2     # 0.58 s to the sweep, 5.14 s of it, 0.4 s after the rear wheels leave it
SYMMETRIC = {"heave": "bounce", "pitch": "pitch", "front hop": "front hop", "rear hop": "rear hop"}
ANTISYMMETRIC = {"roll": "roll", "front tramp": "front tramp", "rear tramp": "rear tramp"}


@pytest.fixture(scope="module")
def run_dirs(recorded_run):
    return {kind: recorded_run("ride_bounce_sweep.yaml", DURATION, **SWEEP, **{"substrate.road.kind": kind})
            for kind in ("bounce_sweep", "roll_sweep")}


@pytest.fixture(scope="module")
def runs(run_dirs):
    return {kind: RideRecord.from_run(run_dir) for kind, run_dir in run_dirs.items()}


def _weights(ref: RideReference, names: list[str]) -> np.ndarray:
    """The modal mass of each coordinate of RideRecord.axle_coordinates, for naming the identified modes."""
    body = {"heave": ref.M[0, 0], "pitch": ref.M[1, 1], "roll": ref.M[2, 2]}
    return np.array([body.get(n, 2.0 * ref.config.wheel_mass_kg) for n in names])


def _inputs(run: RideRecord, road: np.ndarray) -> np.ndarray:
    """The identification's inputs: the road and the forward speed (from its start), whose change is the
    deceleration the road's second-order drag gives the freely rolling vehicle; it pitches the body, and
    left out it biases the identified pitch damping by -4 % (0.277 against 0.289)."""
    return np.column_stack([road, run.speed - run.speed[0]])


def _reference(run: RideRecord) -> RideReference:
    return RideReference(RideConfig.from_params(run.params), road_speed_mps=float(np.mean(run.speed)))


@pytest.mark.parametrize("kind, modes", [("bounce_sweep", SYMMETRIC), ("roll_sweep", ANTISYMMETRIC)])
def test_natural_frequencies_match_the_7dof_model_within_2_percent(runs, kind, modes):
    run = runs[kind]
    ref = _reference(run)
    names, q, qdot, road = run.axle_coordinates(anti_phase=kind == "roll_sweep")
    assert names == list(modes)
    node = identified_frequencies(run.t, q, qdot, _inputs(run, road), names, _weights(ref, names))
    expected = ref.modes()
    for name, model_name in modes.items():
        f, zeta = node[name]
        m = expected[model_name]
        print(f"{model_name:12s} node {f:.4f} Hz (zeta {zeta:.3f})  7-DOF {m.natural_hz:.4f} Hz (zeta "
              f"{m.damping_ratio:.3f})  {f / m.natural_hz - 1:+.2%}")
        assert f == pytest.approx(m.natural_hz, rel=0.02)
        assert zeta == pytest.approx(m.damping_ratio, rel=0.05)


def test_the_identification_is_exact_on_the_reference_response(runs):
    """The estimator returns the model's own frequencies from the model's response to the recorded road."""
    run = runs["bounce_sweep"]
    ref = _reference(run)
    a, b = ref.state_matrices
    system = scipy.signal.StateSpace(a, b, np.eye(a.shape[0]), np.zeros((a.shape[0], b.shape[1])))
    road_rate = np.gradient(run.road, run.t, axis=0)
    _, x, _ = scipy.signal.lsim(system, np.hstack([run.road, road_rate]), run.t)
    model_run = RideRecord(t=run.t, q=x[:, :7], qdot=x[:, 7:], road=run.road, wheel_x=run.wheel_x,
                           wheel_y=run.wheel_y, speed=run.speed, params=run.params)
    names, q, qdot, road = model_run.axle_coordinates(anti_phase=False)
    found = identified_frequencies(run.t, q, qdot, _inputs(run, road), names, _weights(ref, names))
    for name, model_name in SYMMETRIC.items():
        assert found[name][0] == pytest.approx(ref.modes()[model_name].natural_hz, rel=1e-4)


def _bounce_bands(run: RideRecord, ref: RideReference, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Heave away from its notch, where the front and rear inputs cancel (v / 2L), and pitch below 2 Hz under
    its notch (v / L)."""
    notch_heave = ref.road_speed / (2 * np.ptp(run.wheel_x))
    return np.abs(f - notch_heave) > 1.0, f < 2 * notch_heave - 2.0


def test_heave_and_pitch_transmissibility_match_the_7dof_model_within_2_percent(runs):
    sweep = runs["bounce_sweep"]
    assert np.all(np.max(np.abs(sweep.q[-50:, :2]), axis=0) < 0.02 * np.max(np.abs(sweep.q[:, :2]), axis=0))  # at rest
    front_road = sweep.road[:, sweep.front].mean(axis=1)
    ref = _reference(sweep)
    f = np.arange(0.8, 15.01, 0.1)
    model = ref.response(f, ref.track_inputs(f, float(np.mean(sweep.speed)), anti_phase=False))
    heave_band, pitch_band = _bounce_bands(sweep, ref, f)
    for j, name, band in ((0, "heave", heave_band), (1, "pitch", pitch_band & (f >= 1.1))):
        node = np.abs(transmissibility(sweep.t, front_road, sweep.q[:, j], f))
        ratio = node / np.abs(model[j])
        worst = int(np.argmax(np.abs(ratio[band] - 1)))
        peak = int(np.argmax(node))
        print(f"{name}: peak {node[peak]:.4g} at {f[peak]:.1f} Hz (7-DOF {np.max(np.abs(model[j])):.4g} at "
              f"{f[np.argmax(np.abs(model[j]))]:.1f} Hz), worst ratio {ratio[band][worst]:.4f} at {f[band][worst]:.1f} Hz")
        np.testing.assert_allclose(ratio[band], 1.0, atol=0.02)


def test_pitch_below_1_1_hz_matches_the_7dof_model_given_the_nodes_second_order_fore_aft_force(run_dirs, runs):
    """The model driven by the road and by the part of the nodes' fore-aft tyre force its slope term leaves out
    (the recorded force less -F_t ṙ / v: its mean the road's drag) pitches as the nodes within 2 % from
    0.8 Hz; the road alone leaves the nodes 2-4 % below the model there (the test above starts at 1.1 Hz)."""
    sweep = runs["bounce_sweep"]
    ref = _reference(sweep)
    fore_aft = np.array([m.wheel_force[:, 0] for m in payloads(run_dirs["bounce_sweep"], topics.VEHICLE_LOADS)])
    assert fore_aft.shape == sweep.road.shape
    road_rate = np.gradient(sweep.road, sweep.t, axis=0)
    beyond_slope = fore_aft + ref.tire_force_N * road_rate / ref.road_speed
    assert np.mean(beyond_slope.sum(axis=1)) < -1.0          # a drag, N: the dampers' work slows the vehicle
    a, b = ref.state_matrices
    nq = ref.M.shape[0]
    b = np.hstack([b, np.vstack([np.zeros((nq, sweep.road.shape[1])), np.linalg.solve(ref.M, ref.fore_aft)])])
    system = scipy.signal.StateSpace(a, b, np.eye(a.shape[0]), np.zeros((a.shape[0], b.shape[1])))
    _, x, _ = scipy.signal.lsim(system, np.hstack([sweep.road, road_rate, beyond_slope]), sweep.t)
    front_road = sweep.road[:, sweep.front].mean(axis=1)
    f = np.arange(0.8, 15.01, 0.1)
    band = _bounce_bands(sweep, ref, f)[1]
    node = np.abs(transmissibility(sweep.t, front_road, sweep.q[:, 1], f))
    ratio = node[band] / np.abs(transmissibility(sweep.t, front_road, x[:, 1], f[band]))
    print(f"pitch against the model with the fore-aft force: ratio {ratio.min():.4f}-{ratio.max():.4f} from 0.8 Hz; "
          f"mean drag {-np.mean(beyond_slope.sum(axis=1)):.2f} N")
    np.testing.assert_allclose(ratio, 1.0, atol=0.02)


def test_roll_transmissibility_matches_the_7dof_model_within_2_percent(runs):
    """The roll sweep from the road under the front left wheel (the right track its negative) to roll; a
    symmetric start leaves no roll to settle, so the record is at rest at both ends as it is."""
    sweep = runs["roll_sweep"]
    left_front = sweep.front[np.argmax(sweep.wheel_y[sweep.front])]
    ref = _reference(sweep)
    f = np.arange(0.8, 15.01, 0.1)
    model = np.abs(ref.response(f, ref.track_inputs(f, float(np.mean(sweep.speed)), anti_phase=True))[2])
    node = np.abs(transmissibility(sweep.t, sweep.road[:, left_front], sweep.q[:, 2], f))
    band = np.abs(f - ref.road_speed / (2 * np.ptp(sweep.wheel_x))) > 1.0     # the axles' inputs cancel in roll
    ratio = node / model
    print(f"roll: peak {node.max():.4g} rad/m at {f[np.argmax(node)]:.1f} Hz (7-DOF {model.max():.4g} at "
          f"{f[np.argmax(model)]:.1f} Hz), ratio {ratio[band].min():.4f}-{ratio[band].max():.4f}")
    np.testing.assert_allclose(ratio[band], 1.0, atol=0.02)
