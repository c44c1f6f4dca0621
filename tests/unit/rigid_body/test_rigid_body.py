"""Rigid-body core against analytic solutions (issue 2, item 4)."""

from __future__ import annotations

import numpy as np
import pytest

from egress_flow.rigid_body import Loads, VehicleBodies, cayley_quat, quat_about_axis, quat_mul, quat_to_matrix


def test_free_fall_matches_parabola():
    b = VehicleBodies(100.0, [1.0, 2.0, 3.0], gravity=(0.0, 0.0, -9.81))
    b.set_state([0.0, 0.0, 10.0], [1, 0, 0, 0], [3.0, -1.0, 2.0], [0.0, 0.0, 0.0])
    h, n = 0.002, 1000
    for _ in range(n):
        b.step(h)
    t = h * n
    expected = np.array([3.0 * t, -1.0 * t, 10.0 + 2.0 * t - 0.5 * 9.81 * t * t])
    np.testing.assert_allclose(b.x, expected, rtol=0, atol=1e-10)
    np.testing.assert_allclose(b.u[0:3], [3.0, -1.0, 2.0 - 9.81 * t], atol=1e-10)


def test_free_fall_while_tumbling_is_still_a_parabola():
    b = VehicleBodies(50.0, [1.0, 2.0, 3.0], gravity=(0.0, 0.0, -9.81))
    b.set_state([0.0, 0.0, 0.0], quat_about_axis([1, 1, 0], 0.3), [1.0, 0.0, 0.0], [0.5, 1.0, -2.0])
    for _ in range(500):
        b.step(0.002)
    t = 1.0
    np.testing.assert_allclose(b.x, [t, 0.0, -0.5 * 9.81 * t * t], atol=1e-10)


def test_torque_free_body_conserves_energy_and_momentum_and_flips():
    inertia = np.array([1.0, 2.0, 3.0])
    b = VehicleBodies(1.0, inertia, gravity=(0.0, 0.0, 0.0))
    b.set_state([0, 0, 0], [1, 0, 0, 0], [0, 0, 0], [0.01, 1.0, 0.01])
    e0, l0 = b.kinetic_energy(), b.angular_momentum()
    omega_y = []
    for _ in range(10_000):
        b.step(0.002)
        omega_y.append(b.u[4])
    assert abs(b.kinetic_energy() - e0) / e0 < 1e-6
    assert np.linalg.norm(b.angular_momentum() - l0) / np.linalg.norm(l0) < 1e-6
    # Intermediate-axis (Dzhanibekov) instability: the spin about y reverses.
    omega_y = np.array(omega_y)
    assert omega_y.min() < -0.9 and omega_y.max() > 0.9


def test_spin_about_major_axis_is_stable():
    b = VehicleBodies(1.0, [1.0, 2.0, 3.0], gravity=(0.0, 0.0, 0.0))
    b.set_state([0, 0, 0], [1, 0, 0, 0], [0, 0, 0], [0.01, 0.01, 1.0])
    for _ in range(5000):
        b.step(0.002)
        assert b.u[5] > 0.99


@pytest.mark.parametrize("freq_hz, zeta", [(10.0, 0.1), (2.0, 0.3)])
def test_mass_spring_damper_frequency_and_decay(freq_hz, zeta):
    """One wheel on its suspension spring against a very heavy hull: a 1-DOF oscillator."""
    m_w = 234.0
    wn = 2 * np.pi * freq_hz
    k, c = m_w * wn**2, 2 * zeta * m_w * wn
    b = VehicleBodies(1e12, [1e12] * 3, m_w, [1.0, 1.0, 1.0], attachments=[[0.0, 0.0, -1.0]], gravity=(0, 0, 0))
    b.set_state([0, 0, 0], [1, 0, 0, 0], [0, 0, 0], [0, 0, 0], travel=[[0.0, 0.05]])
    h, n = 0.002, 1500
    zs = []
    for _ in range(n):
        s, sd = b.s[0, 1], b.u[7]
        loads = Loads(travel_force=np.array([[0.0, -k * s - c * sd]]), travel_stiffness=np.array([[0.0, k]]),
                      travel_damping=np.array([[0.0, c]]))
        b.step(h, loads)
        zs.append(b.s[0, 1])
    t = h * np.arange(1, n + 1)
    wd = wn * np.sqrt(1 - zeta**2)
    # Damped frequency from the zero crossings, decay from the envelope between the first and last peaks
    # (peaks located by parabolic interpolation through the three samples around each maximum).
    z = np.array(zs)
    crossings = t[:-1][np.sign(z[:-1]) != np.sign(z[1:])]
    crossings = crossings[: max(4, len(crossings) // 2)]
    wd_measured = np.pi / np.mean(np.diff(crossings))
    assert abs(wd_measured - wd) / wd < 0.01
    peaks = []
    for i in range(1, n - 1):
        if z[i] > z[i - 1] and z[i] >= z[i + 1] and z[i] > 1e-3 * z.max():
            a, b0, c0 = z[i - 1], z[i], z[i + 1]
            off = 0.5 * (a - c0) / (a - 2 * b0 + c0)
            peaks.append((t[i] + off * h, b0 - 0.25 * (a - c0) * off))
    (t0, z0), (t1, z1) = peaks[0], peaks[-1]
    decay = np.log(z0 / z1) / (t1 - t0)
    assert abs(decay - zeta * wn) / (zeta * wn) < 0.01


def test_stiff_coupling_is_stable_at_2ms():
    """A bump-stop 1000x stiffer than explicit integration tolerates at 2 ms stays bounded (A-stability)."""
    m_w = 234.0
    k = m_w * (2 / 0.002) ** 2 * 1000  # omega*h = 63
    b = VehicleBodies(1e12, [1e12] * 3, m_w, [1.0] * 3, attachments=[[0.0, 0.0, -1.0]], gravity=(0, 0, 0))
    b.set_state([0, 0, 0], [1, 0, 0, 0], [0, 0, 0], [0, 0, 0], travel=[[0.0, 0.01]])
    for _ in range(200):
        s = b.s[0, 1]
        b.step(0.002, Loads(travel_force=np.array([[0.0, -k * s]]), travel_stiffness=np.array([[0.0, k]]),
                            travel_damping=np.zeros((1, 2))))
        assert abs(b.s[0, 1]) <= 0.01 * (1 + 1e-9)


def test_force_at_offset_point_gives_moment():
    inertia = np.array([2.0, 3.0, 4.0])
    b = VehicleBodies(10.0, inertia, gravity=(0, 0, 0))
    b.set_state([1.0, 2.0, 3.0], quat_about_axis([0, 0, 1], 0.5), [0, 0, 0], [0, 0, 0])
    force, point = np.array([0.0, 0.0, 5.0]), np.array([1.5, 2.0, 3.0])
    R = b.rotation
    h = 1e-6
    b.step(h, Loads(hull_forces=[(force, point)]))
    torque_world = np.cross(point - np.array([1.0, 2.0, 3.0]), force)
    alpha_body = (R.T @ torque_world) / inertia
    np.testing.assert_allclose(b.u[3:6] / h, alpha_body, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(b.u[0:3] / h, force / 10.0, rtol=1e-9)


def test_internal_suspension_forces_conserve_momentum():
    """Equal-and-opposite suspension forces move the wheels, not the system's momentum."""
    att = [[1.0, 0.8, -0.5], [1.0, -0.8, -0.5], [-1.0, 0.8, -0.5], [-1.0, -0.8, -0.5]]
    b = VehicleBodies(400.0, [200.0, 1100.0, 1100.0], 25.0, [1.0, 2.0, 1.0], attachments=att, gravity=(0, 0, 0))
    b.set_state([0, 0, 1], [1, 0, 0, 0], [1.0, 0.0, 0.0], [0.1, 0.2, 0.0], travel=np.zeros((4, 2)),
                travel_rate=np.array([[0.1, 0.3], [0.0, -0.2], [0.0, 0.1], [-0.1, 0.0]]))
    p0, l0 = b.linear_momentum(), b.angular_momentum()
    k = 2e4
    for _ in range(500):
        b.step(0.002, Loads(travel_force=-k * b.s, travel_stiffness=np.full((4, 2), k), travel_damping=np.zeros((4, 2))))
    np.testing.assert_allclose(b.linear_momentum(), p0, atol=1e-9)
    assert np.linalg.norm(b.angular_momentum() - l0) / np.linalg.norm(l0) < 1e-8


def test_cayley_and_quaternion_helpers():
    q = quat_about_axis([0, 1, 0], np.pi / 2)
    np.testing.assert_allclose(quat_to_matrix(q) @ [1, 0, 0], [0, 0, -1], atol=1e-15)  # positive pitch: nose down
    w = np.array([0.3, -0.2, 0.1])
    Wx = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    cay = np.linalg.solve(np.eye(3) - Wx / 2, np.eye(3) + Wx / 2)
    np.testing.assert_allclose(quat_to_matrix(cayley_quat(w)), cay, atol=1e-14)
    np.testing.assert_allclose(quat_mul(q, [1, 0, 0, 0]), q)


def test_added_mass_correction_keeps_a_light_body_stable():
    """A body 5x lighter than its added mass under a lagged flow reaction F = F0 - A a_prev (heave)."""
    m, A, F0 = 100.0, 500.0, 60.0
    added = np.zeros((6, 6))
    added[2, 2] = A

    def run(correct: bool) -> np.ndarray:
        b = VehicleBodies(m, [10.0, 10.0, 10.0], gravity=(0, 0, 0))
        b.set_state([0, 0, 0], [1, 0, 0, 0], [0, 0, 0], [0, 0, 0])
        acc = []
        for _ in range(60):
            flow = np.array([0.0, 0.0, F0 - A * b.hull_acceleration[2]])
            b.step(0.002, Loads(hull_forces=[(flow, b.x.copy())], hull_added_mass=added if correct else None))
            acc.append(b.hull_acceleration[2])
        return np.array(acc)

    np.testing.assert_allclose(run(True)[-10:], F0 / (m + A), rtol=1e-9)
    assert np.max(np.abs(run(False)[-10:])) > 1e3 * F0 / (m + A)  # the lagged exchange diverges


@pytest.mark.parametrize("window", [5, 10])
def test_added_mass_correction_over_a_flow_window(window):
    """A flow advanced once per window of N steps: its reaction F = F0 - A a_w to the window's mean
    acceleration a_w = (v_j - v_j-1) / (N h) is held over the window. With a_w as the reference
    acceleration the body takes F0 / (m + A); with the last step's acceleration instead it does not."""
    m, A, F0, h = 100.0, 500.0, 60.0, 0.002
    added = np.zeros((6, 6))
    added[2, 2] = A

    def run(reference: bool) -> np.ndarray:
        b = VehicleBodies(m, [10.0, 10.0, 10.0], gravity=(0, 0, 0))
        b.set_state([0, 0, 0], [1, 0, 0, 0], [0, 0, 0], [0, 0, 0])
        v_prev, acc = 0.0, []
        for k in range(60 * window):
            if k % window == 0:
                a_w = np.zeros(6)
                a_w[2] = (b.u[2] - v_prev) / (window * h)
                v_prev = b.u[2]
                flow = np.array([0.0, 0.0, F0 - A * a_w[2]])
            b.step(h, Loads(hull_forces=[(flow, b.x.copy())], hull_added_mass=added,
                            hull_reference_acceleration=a_w if reference else None))
            acc.append(b.hull_acceleration[2])
        return np.array(acc)

    np.testing.assert_allclose(run(True)[-10 * window:], F0 / (m + A), rtol=1e-6)
    wrong = run(False)[-10 * window:]
    assert not np.allclose(wrong, F0 / (m + A), rtol=0.1)


def test_wheel_added_mass_acts_normal_to_the_axle_only():
    """A free wheel on a free travel: a force normal to the axle accelerates it by F / (m + a) and passes
    nothing to the hull; a force along the axle (no travel coordinate) changes the vehicle's momentum by
    F h with no added mass in it."""
    M, m, a, F, h = 1000.0, 100.0, 300.0, 50.0, 1e-4

    def pushed(direction: str) -> VehicleBodies:
        b = VehicleBodies(M, [100.0, 100.0, 100.0], m, [1.0, 1.0, 1.0], [[0.0, 0.0, -1.0]], gravity=(0, 0, 0))
        b.set_state([0, 0, 0], quat_about_axis(np.array([0.0, 1.0, 0.0]), 0.3), [0, 0, 0], [0, 0, 0])
        axis = {"x": 0, "y": 1, "z": 2}[direction]
        b.step(h, Loads(wheel_force=F * b.rotation[:, axis][None, :], wheel_added_mass=np.array([a])))
        return b

    for direction, travel in (("x", 6), ("z", 7)):  # the pitched hull's x and z axes: the two travels
        b = pushed(direction)
        assert b.u[travel] / h == pytest.approx(F / (m + a), rel=1e-6)
        assert np.allclose(b.u[0:6], 0.0, atol=1e-12)
    b = pushed("y")
    np.testing.assert_allclose(b.linear_momentum(), F * h * b.rotation[:, 1], rtol=1e-6, atol=1e-10)
