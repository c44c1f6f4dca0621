"""The step steer through the real lockstep (scenarios/handling_step_steer.yaml: 70 km/h, a 3° steering-wheel
step, 0.08 g) against the linear single-track model's closed forms (Gillespie 1992, ch. 6; Rajamani 2012,
sec. 3.3): the steady yaw-rate gain and the understeer gradient within 5 %, the directions a left turn
gives the tyre forces, the roll and the load transfer, and the outcome's peak yaw rate, roll, pitch and
tyre lateral forces against hand calculations (each test's docstring gives its formula)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.linalg

from egress_msgs_py.frames import roll_pitch_yaw
from egress_supervisor.run_data import read_run
from egress_vehicle.ride_reference import RideConfig, RideReference
from egress_vehicle.single_track import SingleTrack


@pytest.fixture(scope="module")
def step(recorded_run):
    return read_run(recorded_run("handling_step_steer.yaml"))


def test_steady_yaw_rate_gain_and_understeer_gradient_match_the_single_track_model(step):
    steady = step.summary["outcome"]["steady"]
    ref = SingleTrack.of(step.params)
    gain = ref.yaw_rate_gain(steady["speed_mps"])
    print(json.dumps(steady), f"closed form: gain {gain:.4f} 1/s, K {np.degrees(ref.understeer_gradient) * 9.81:.4f} deg/g")
    assert ref.understeer_gradient == pytest.approx(9.96e-5, rel=0.01)      # 0.056 deg/g: nearly neutral
    assert steady["lateral_acceleration_mps2"] == pytest.approx(0.80, abs=0.02)
    assert steady["yaw_rate_gain_per_s"] == pytest.approx(gain, rel=0.05)
    assert steady["understeer_gradient_rad_per_mps2"] == pytest.approx(ref.understeer_gradient, rel=0.05)
    # Neutral steer's gain V / L is 2.4 % higher: an oversteering K would fail this.
    assert steady["yaw_rate_gain_per_s"] < steady["speed_mps"] / ref.wheelbase_m
    assert abs(steady["speed_mps"] - step.params["handling.target_speed_mps"]) < 0.01   # the speed loop holds it


def test_a_left_turn_pushes_every_tyre_left_rolls_the_hull_right_and_loads_the_right_wheels(step):
    late = step.t_vehicle > 4.0
    fy = step.vehicle["wheel_lateral_force_N"][late].mean(axis=0)
    fz = step.vehicle["wheel_normal_force_N"][late].mean(axis=0)
    assert np.all(fy > 0)
    assert fy[1] > fy[0] and fy[3] > fy[2]                                  # the loaded outer (right) tyres
    assert fz[1] > fz[0] and fz[3] > fz[2]
    # Lateral load transfer (m a_y h + Σ F_i h_i φ) / t, the whole vehicle's CG h above the ground and the hull's
    # weight tipping it with the roll φ (the steady roll's test below): 187.1 N measured, 187.2 N by hand
    # (m a_y h / t alone is 178.5 N, 4.8 % low).
    _, loads = _closed_form_roll(step)
    transfer = (fz[1] + fz[3] - fz[0] - fz[2]) / 2
    assert transfer == pytest.approx((loads[1] + loads[3] - loads[0] - loads[2]) / 2, rel=0.01)
    roll = roll_pitch_yaw(step.hull_quaternion)[:, 0]
    assert roll[-1] - roll[np.searchsorted(step.t, 1.5)] > 0                 # left side up: rolls out of the turn
    assert step.summary["outcome"]["peak_road_wheel_angle_deg"] == pytest.approx(3.0 / 15.0, rel=1e-9)


def _closed_form_roll(step) -> tuple[float, np.ndarray]:
    """The steady roll (rad) and each tyre's normal load (N) of the steady turn, by hand (the test below)."""
    p = step.params
    k_s, k_t = p["linear.suspension_k_Npm"], p["linear.tire_k_Npm"]
    y = np.asarray(p["vehicle.wheel_y_m"])
    mass = p["vehicle.hull_mass_kg"] + y.size * p["vehicle.wheel_mass_kg"]
    a_y = step.summary["outcome"]["steady"]["lateral_acceleration_mps2"]
    height = (p["vehicle.hull_mass_kg"] * step.hull_position[-1, 2]
              + p["vehicle.wheel_mass_kg"] * step.wheel_position[-1, :, 2].sum()) / mass
    k_corner = k_s * k_t / (k_s + k_t)                   # spring and tyre in series at each corner
    k_roll = float(k_corner * np.sum(y ** 2))
    ref = RideReference(RideConfig.from_params(p))
    tipping = float(ref.spring_force_N @ ref.wheel_height_m)
    roll = mass * a_y * height / (k_roll - tipping)
    return roll, ref.tire_force_N - k_corner * y * roll


def test_the_peak_roll_is_the_steady_roll_of_the_suspensions_roll_stiffness(step):
    """The roll rises without overshoot to its steady value, so the peak roll is the steady roll of the turn.

    The wheels follow the hull rigidly sideways and in roll (travel along its z only) and the tyre is a point
    under the wheel centre, so nothing holds the hull sideways but the tyres' slip forces: the whole vehicle
    (mass m, CG h above the ground) rolls about its CG. Moments about the CG: the lateral tyre forces m a_y
    at the ground give m a_y h; the wheel centres, h_i below the hull's CG, swing inward by h_i φ as the
    hull rolls out of the turn, moving the tyre loads with them, and the hull's weight, carried as spring
    forces F_i down to the wheels, tips it further by Σ F_i h_i φ (the 7-DOF reference's preload term,
    1178 N m/rad). The corners' spring k_s and tyre k_t in series at arms y_i resist with
    K_φ = Σ y_i² k_s k_t / (k_s + k_t) (25.4 kN m/rad), so

        φ = m a_y h / (K_φ - Σ F_i h_i)

    (Gillespie 1992, ch. 9, with the roll centre's height zero and the pendulum term of a hull whose
    sideways guidance is the tyres'). Measured 0.5060° against 0.5063°; 2 % holds it and fails the
    textbook's m_s a_y h_s / (K_φ - m_s g h_s) of a sprung mass rolling about a ground-level roll axis
    (0.473°, 6.5 % low) and the roll without the tipping term (0.483°, 4.6 % low)."""
    roll, _ = _closed_form_roll(step)
    peak = step.summary["outcome"]["peak_roll_deg"]
    print(f"peak roll {peak:.4f} deg, closed form {np.degrees(roll):.4f} deg")
    assert peak == pytest.approx(np.degrees(roll), rel=0.02)


def test_the_peak_tyre_lateral_forces_follow_the_axle_load_split_and_the_load_transfer(step):
    """No tyre's lateral force exceeds its steady value (the front ones jump to 75 N as the wheels steer, before
    the body yaws, then rise with the yaw rate), so each peak is the steady force.

    Steady turning (no yaw acceleration): the axles carry the lateral force m a_y in the inverse ratio of
    their distances from the CG, F_yf = m a_y b / L and F_yr = m a_y a / L (Gillespie 1992, ch. 6; a, b the
    whole vehicle's CG from the front and rear axle, 0.72 and 0.88 m). On an axle both tyres run at one slip
    angle, so they share it as their cornering stiffnesses BCD = a3 sin(a4 atan(a5 F_z)) at their loads: the
    static load ∓ the load transfer k_s k_t / (k_s + k_t) |y_i| φ of the steady roll φ above (94 N a wheel,
    on both axles: their roll stiffnesses are equal). Measured 104.4, 117.6, 83.4 and 97.2 N against 104.0,
    117.4, 83.6 and 97.6 N; 2 % holds them and fails an even split on each axle (6-8 % off) or the axle
    split the wrong way round, F_yf = m a_y a / L (18 % off)."""
    p = step.params
    _, loads = _closed_form_roll(step)
    x, m_w = np.asarray(p["vehicle.wheel_x_m"]), p["vehicle.wheel_mass_kg"]
    mass = p["vehicle.hull_mass_kg"] + x.size * m_w
    x_cg = m_w * x.sum() / mass                          # the hull's CG at its frame's origin
    x_f, x_r = x.max(), x.min()
    a_y = step.summary["outcome"]["steady"]["lateral_acceleration_mps2"]
    axle = np.where(x == x_f, mass * a_y * (x_cg - x_r), mass * a_y * (x_f - x_cg)) / (x_f - x_r)
    c = p["handling.tire_mf_coefficients"]
    stiffness = c[3] * np.sin(c[4] * np.arctan(c[5] * loads * 1e-3))
    on_axle = np.array([stiffness[x == xi].sum() for xi in x])
    expected = axle * stiffness / on_axle
    peak = np.asarray(step.summary["outcome"]["peak_tyre_lateral_force_N"])
    print("peak tyre lateral force", peak.round(2), "closed form", expected.round(2))
    assert peak == pytest.approx(expected, rel=0.02)


def test_the_peak_yaw_rate_is_the_steady_gain_times_the_steer(step):
    """The yaw rate rises without overshoot to r = δ V / (L + K V²) (the single-track model's steady gain,
    Gillespie 1992, eq. 6-18, at the steady speed V and road-wheel angle δ = 3° / 15), so the peak yaw rate is
    the steady one: 2.3733 against 2.3744°/s. 1 % holds it and fails neutral steer's δ V / L (2.4 % high)."""
    out = step.summary["outcome"]
    steady, ref = out["steady"], SingleTrack.of(step.params)
    expected = ref.yaw_rate_gain(steady["speed_mps"]) * steady["road_wheel_angle_deg"]
    print(f"peak yaw rate {out['peak_yaw_rate_degps']:.4f} deg/s, closed form {expected:.4f} deg/s")
    assert out["peak_yaw_rate_degps"] == pytest.approx(expected, rel=0.01)


def test_the_peak_pitch_is_what_is_left_of_the_starts_pitch_decay(step):
    """The peak pitch counts from the attitude at the step's start (1.5 s). The run starts level at the static
    equilibrium's height with the four springs 49 mm compressed, where the static pitch is about 0.5° nose down
    with 55 and 43 mm at the front and rear: the 1.0 Hz pitch mode (ζ 0.29, decay rate 1.9/s) is still
    ringing at 1.5 s, and what is left of it, 0.04° peak from the value at 1.5 s, is the peak pitch. The
    steer itself changes the pitch by at most 0.001° (the same run without the steer, in the lockstep-free
    loop of tests/unit/supervisor/test_handling_manoeuvres.py, peaks at 0.04119° against 0.04124°).

    The reference is the independent linear 7-DOF model's free response from the same start
    (egress_vehicle.ride_reference: x(t) = e^(A t) x_0, x_0 the start's offsets from its static equilibrium,
    the tyre loads by the lever rule and the wheel centres at the tyres' deflection), over the same span:
    0.03955° against 0.04115° in the nodes (-3.9 %: the linear static pitch is 0.498°, the nodes' 0.511° with
    the wheel centres moving back under the pitched hull, a start 2.7 % nearer the equilibrium). 6 % holds it;
    dampers 20 % stiffer or softer halve or double it (the pitch's ζ 0.35 or 0.23), a pitch inertia 2 % off
    changes it by 2 % only."""
    p = step.params
    ref = RideReference(RideConfig.from_params(p))
    x, z_w = np.asarray(p["vehicle.wheel_x_m"]), np.asarray(p["vehicle.wheel_z_m"])
    k_t, radius = p["linear.tire_k_Npm"], p["vehicle.wheel_radius_m"]
    wheel_height = radius - ref.tire_force_N / k_t                # static wheel centres above the ground
    corner = wheel_height + ref.wheel_height_m                    # the body's corners: z - x θ
    pitch = np.polyfit(-x, corner, 1)[0]                          # the static pitch, nose down
    z_static = float(np.mean(corner + x * pitch))
    z0 = p["init.hull_position_m"][2]
    assert p["init.hull_pitch_deg"] == 0.0 and p["handling.driver"] == "step"
    q0 = np.concatenate([[z0 - z_static, -pitch, 0.0], z0 + z_w + p["init.suspension_travel_m"] - wheel_height])
    a, _ = ref.state_matrices
    dt, start, end = p["sim.dt_s"], p["handling.step_start_s"], p["run.duration_s"]
    e = scipy.linalg.expm(a * dt)
    state, theta = np.concatenate([q0, np.zeros_like(q0)]), []
    for _ in range(int(round(end / dt)) + 1):
        theta.append(state[1])
        state = e @ state
    theta = np.asarray(theta)[int(round(start / dt)):]
    expected = float(np.degrees(np.abs(theta - theta[0]).max()))
    peak = step.summary["outcome"]["peak_pitch_deg"]
    print(f"peak pitch {peak:.5f} deg, 7-DOF free decay {expected:.5f} deg (static pitch {np.degrees(pitch):.4f} deg)")
    assert peak == pytest.approx(expected, rel=0.06)
