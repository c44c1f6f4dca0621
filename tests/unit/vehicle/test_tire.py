"""Wong tyre of the egress paper (section 3.5) against hand calculations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from egress_msgs_py.params import SCHEMA
from egress_vehicle import tire
from egress_vehicle.derived_defaults import footprint_area, footprint_length

P = SCHEMA.defaults()
G = 9.81
M = 30000.0
R = 0.672
D = 2 * R
H = 0.33575
DMAX = 0.14
KT = 4.0e6


@pytest.fixture(scope="module")
def tyre() -> tire.Tire:
    return tire.Tire(tire.TireConfig.from_params(P), M, 8)


def test_run_constants_by_hand(tyre):
    # p_inf = -40 kPa + 68.3187 Pa/kg * 3750 kg; k_N = 85534.9 + 2.13837 p; δ_eq = m g / (8 k_N).
    p = -40000.0 + 68.31870310847998 * 3750.0
    k = 85534.90318332329 + 2.1383725795830824 * p
    assert tyre.p_inf == pytest.approx(p, rel=1e-12)
    assert tyre.p_inf == pytest.approx(216195.1, abs=0.1)
    assert tyre.k_n == pytest.approx(k, rel=1e-12)
    assert tyre.delta_eq == pytest.approx(M * G / (8 * k), rel=1e-12)
    assert tyre.delta_eq == pytest.approx(0.2 * H, rel=1e-9)  # the design deflection


def test_normal_rate_uses_powers_of_pressure():
    """Errata: k_N = Σ c_kN,i p_inf^i; the printed Σ c_kN,i p_inf (no power) is a different, unphysical rate."""
    c = [85534.9, 2.13837, 1e-7]
    p = 2e5
    assert tire.normal_rate(p, c) == pytest.approx(c[0] + c[1] * p + c[2] * p**2)
    assert sum(c) * p / tire.normal_rate(p, c) > 30.0


def test_inflation_pressure_must_be_positive():
    with pytest.raises(ValueError, match="inflation pressure .* not allowed"):
        tire.inflation_pressure(100.0, P["tire.c_pi"])


def test_mass_load_carries_the_wheel_load_at_equilibrium_and_follows_the_reference(tyre):
    assert tyre.state(np.array([tyre.delta_eq]), np.array([True])).normal_force[0] == pytest.approx(
        M * G / 8, rel=1e-9)
    for delta in (0.03, 0.10, DMAX):
        reference = (tyre.p_inf + 40e3) * footprint_area(delta, D, 0.43) / G
        assert tire.mass_load(delta, tyre.p_inf, P["tire.c_ml"]) == pytest.approx(reference, rel=5e-4)


def test_mass_load_coefficients_formed_once_give_the_same_numbers(tyre):
    """The tyre forms Σ_j c_mL,ij p_inf^j once per run; the mass load and its rates are unchanged by it."""
    d = np.array([-0.01, 0.0, 0.02, 0.06715, DMAX, 0.2])
    delta = tire.deflection(d, DMAX)
    a = tire.mass_load_coefficients(tyre.p_inf, P["tire.c_ml"])
    assert a == tyre.a_ml
    for f, x in ((tire.mass_load, delta), (tire.mass_load_rate, delta)):
        assert f(x, tyre.p_inf, P["tire.c_ml"], a).tobytes() == f(x, tyre.p_inf, P["tire.c_ml"]).tobytes()
    with_a = tire.normal_force_rate(d, DMAX, tyre.p_inf, P["tire.c_ml"], tyre.k_n, G, a)
    assert with_a.tobytes() == tire.normal_force_rate(d, DMAX, tyre.p_inf, P["tire.c_ml"], tyre.k_n, G).tobytes()


def test_mass_load_reads_the_three_by_four_matrix_as_a_polynomial_in_pressure():
    c = np.zeros(12)
    c[0], c[1] = 2.0, 3e-5      # i = 1: 2 + 3e-5 p
    c[4 + 2] = 1e-9            # i = 2: 1e-9 p²
    c[8 + 3] = 1e-15           # i = 3: 1e-15 p³
    p, d = 2e5, 0.1
    expected = (2.0 + 3e-5 * p) * d + 1e-9 * p**2 * d**2 + 1e-15 * p**3 * d**3
    assert tire.mass_load(d, p, c) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("delta", [0.02, 0.06715, 0.14])
def test_patch_geometry_by_hand(delta):
    assert tire.contact_length(delta, R, P["tire.c_lt"]) == pytest.approx(2 * math.sqrt(D * delta - delta**2))
    assert tire.half_angle(delta, R, P["tire.c_thetac"]) == pytest.approx(math.acos(1 - delta / R))
    assert tire.motion_resistance_parameter(delta, H, 7.0) == pytest.approx(1 - math.exp(-7 * delta / H))
    c_b = P["tire.c_b"]
    assert tire.width(delta, c_b) == pytest.approx(c_b[0] + c_b[1] * delta + c_b[2] * delta**2)
    area = P["tire.c_a0"] * delta ** P["tire.c_a1"]
    assert tire.footprint_area(delta, P["tire.c_a0"], P["tire.c_a1"]) == pytest.approx(area)
    # The fits stand for the elliptical reference footprint: b_ti within 6 %, A_fp within 5 %.
    ellipse = footprint_area(delta, D, 0.43)
    assert tire.width(delta, c_b) * footprint_length(delta, D) == pytest.approx(ellipse, rel=0.06)
    assert area == pytest.approx(ellipse, rel=0.05)


def test_contact_length_uses_delta_squared_beyond_max_deflection(tyre):
    """Errata: l_t = 2 sqrt(D δ - δ²); the printed d² would shrink the patch as the tyre bottoms out."""
    st = tyre.state(np.array([0.16]), np.array([True]))
    assert st.deflection[0] == DMAX
    assert st.contact_length[0] == pytest.approx(2 * math.sqrt(D * DMAX - DMAX**2), rel=1e-12)
    printed = 2 * math.sqrt(D * DMAX - 0.16**2)
    assert abs(st.contact_length[0] - printed) > 0.01


def test_minimum_dimension_is_the_smaller_of_length_and_width(tyre):
    st = tyre.state(np.array([0.0005, 0.06715]), np.array([True, True]))
    assert st.min_dimension[0] == pytest.approx(st.contact_length[0])  # short patch at small deflection
    assert st.min_dimension[1] == pytest.approx(st.width[1])          # 0.586 m long, 0.29 m wide


def test_normal_force_below_and_beyond_max_deflection(tyre):
    st = tyre.state(np.array([0.05, 0.16, -0.01]), np.array([True, True, False]))
    m05 = tire.mass_load(0.05, tyre.p_inf, P["tire.c_ml"])
    m14 = tire.mass_load(DMAX, tyre.p_inf, P["tire.c_ml"])
    assert st.normal_force[0] == pytest.approx(m05 * G)
    assert st.normal_force[1] == pytest.approx(m14 * G + tyre.k_n * 0.02)
    assert st.normal_force[2] == 0.0
    # The linearisation: dF/dd from m_L below δ_max (checked by a difference), k_N beyond.
    h = 1e-6
    fd = (tire.mass_load(0.05 + h, tyre.p_inf, P["tire.c_ml"]) - tire.mass_load(0.05 - h, tyre.p_inf, P["tire.c_ml"]))
    assert st.normal_rate[0] == pytest.approx(G * fd / (2 * h), rel=1e-6)
    assert st.normal_rate[1] == tyre.k_n


def test_ground_pressure_and_rolling_resistance_by_hand(tyre):
    delta = 0.06715
    st = tyre.state(np.array([delta]), np.array([True]))
    f_n = M * G / 8
    area = P["tire.c_a0"] * delta ** P["tire.c_a1"]
    p_g = f_n / area
    assert st.ground_pressure[0] == pytest.approx(p_g, rel=1e-9)
    assert p_g == pytest.approx(tyre.p_inf + 40e3, rel=0.05)  # Wong: p_g = p_inf + p_c
    c_b = P["tire.c_b"]
    b = c_b[0] + c_b[1] * delta + c_b[2] * delta**2
    th = math.acos(1 - delta / R)
    th_deg = math.degrees(th)
    eps = 1 - math.exp(-7 * delta / H)
    f_r = 3.581 * b * D**2 * p_g * eps * (0.0349 * th_deg - math.sin(2 * th)) / (2 * th_deg * (R - delta))
    assert st.rolling_resistance[0] == pytest.approx(f_r, rel=1e-9)
    assert 0.015 < f_r / f_n < 0.05  # an off-road tyre on a hard surface


@pytest.mark.parametrize("omega_r, u, expected", [
    (2.5, 2.0, 0.2),          # driving: 1 - u/(R ω)
    (1.5, 2.0, -0.25),        # braking: -(1 - R ω / u), Wong's skid
    (0.0, 2.0, -1.0),         # locked wheel sliding forward
    (0.1, 0.0, 0.2),          # standstill: the speed floor 0.5 m/s
    (-2.5, -2.0, -0.2),       # driving backwards
    (3.0, -1.0, 1.0),         # spinning forward while rolling back: clipped
])
def test_slip_by_hand(omega_r, u, expected):
    assert tire.slip(omega_r / R, u, R, 0.5) == pytest.approx(expected)


def test_target_peripheral_speed_inverts_the_slip():
    u = np.array([-3.0, -0.2, 0.0, 0.2, 0.375, 1.0, 5.0])
    target = tire.target_peripheral_speed(u, 0.25, 0.5)
    np.testing.assert_allclose(tire.slip(target / R, u, R, 0.5), 0.25, atol=1e-12)
    assert target[-1] == pytest.approx(5.0 / 0.75)


@pytest.fixture(scope="module")
def patch(tyre):
    st = tyre.state(np.array([0.06715]), np.array([True]))
    return st.normal_force[0], st.contact_length[0]


def test_critical_slip_and_continuity_at_it(patch):
    f_n, l_c = patch
    i_c = 0.6 * f_n / (KT * l_c**2)
    assert tire.critical_slip(f_n, l_c, KT, 0.6) == pytest.approx(i_c)
    below = tire.tractive_force(i_c * (1 - 1e-9), f_n, l_c, KT, 0.6, 0.4, 0.8)
    above = tire.tractive_force(i_c * (1 + 1e-9), f_n, l_c, KT, 0.6, 0.4, 0.8)
    assert below == pytest.approx(above, rel=1e-6)
    assert below == pytest.approx(0.3 * f_n, rel=1e-6)  # μ_p F_N / 2
    # The printed i_c = F_N / (k_t l_t²) (no μ_p) leaves a jump: 0.5 F_N below, μ_p (1 - μ_p/2) F_N above.
    i_printed = f_n / (KT * l_c**2)
    jump_below = 0.5 * KT * l_c**2 * i_printed
    jump_above = f_n * 0.6 * (1 - 0.6 * f_n / (2 * KT * l_c**2 * i_printed))
    assert jump_below / f_n == pytest.approx(0.5) and jump_above / f_n == pytest.approx(0.42)


def test_tractive_force_by_hand_at_two_slips(patch):
    f_n, l_c = patch
    kl2 = KT * l_c**2
    i_c = 0.6 * f_n / kl2
    for i in (0.1, 0.25):
        expected = f_n * (0.6 * (1 - 0.6 * f_n / (2 * kl2 * i)) * (1 - i) / (1 - i_c) + 0.4 * (i - i_c) / (1 - i_c))
        assert tire.tractive_force(i, f_n, l_c, KT, 0.6, 0.4, 0.8) == pytest.approx(expected, rel=1e-12)
        assert tire.tractive_force(-i, f_n, l_c, KT, 0.6, 0.4, 0.8) == pytest.approx(-expected, rel=1e-12)
    assert tire.tractive_force(0.25, f_n, l_c, KT, 0.6, 0.4, 0.8) / f_n == pytest.approx(0.538, abs=1e-3)
    small = 0.5 * i_c
    assert tire.tractive_force(small, f_n, l_c, KT, 0.6, 0.4, 0.8) == pytest.approx(0.5 * kl2 * small)


def test_tractive_force_tends_to_sliding_adhesion(patch):
    f_n, l_c = patch
    for i in (0.999, 0.99999):
        assert tire.tractive_force(i, f_n, l_c, KT, 0.6, 0.4, 0.8) == pytest.approx(0.4 * f_n, rel=3e-3 * (1 - i) / 1e-3)
    assert tire.tractive_force(1.0, f_n, l_c, KT, 0.6, 0.4, 0.8) == pytest.approx(0.4 * f_n, rel=1e-12)


def test_ceiling_limits_force_and_torque_once(patch):
    """Errata: T_T = (R_w - δ) F_T with F_T at the μ_L ceiling; the printed double ratio would give less."""
    f_n, l_c = patch
    mu_p = 1.2  # above μ_L = 0.8 so that F_T* exceeds the ceiling
    f_star = tire.tractive_force_unlimited(0.3, f_n, l_c, KT, mu_p, 0.4)
    assert f_star > 0.8 * f_n
    f_t = tire.tractive_force(0.3, f_n, l_c, KT, mu_p, 0.4, 0.8)
    assert f_t == pytest.approx(0.8 * f_n)
    t_t = tire.tractive_torque(f_t, R, 0.06715)
    assert t_t == pytest.approx((R - 0.06715) * 0.8 * f_n)
    printed = (R - 0.06715) * f_t * (f_n * 0.8 / f_star)
    assert printed < 0.95 * t_t


def test_equivalent_speed():
    assert tire.equivalent_speed(4.0, R, 0.06715) == pytest.approx(4.0 * (R - 0.06715))


def _spin_run(tyre, st, u, torque, dt, t_end):
    omega = np.array([u / R])
    for _ in range(int(round(t_end / dt))):
        omega = tire.implicit_spin(omega, dt, np.array([75.0]), np.array([torque]),
                                   lambda w: tyre.tractive_torque(w, np.array([u]), st), tyre.torque_bound(st))
    return omega[0]


def test_implicit_spin_is_stable_and_step_size_robust(tyre):
    st = tyre.state(np.array([0.06715]), np.array([True]))
    u, torque = 2.0, 8000.0
    # The tread is stiff: explicit Euler at 2 ms would be unstable (dt dT_T/dω / I > 2).
    h = 1e-6
    w0 = u / (R * 0.99)
    slope = (tyre.tractive_torque(np.array([w0 + h]), np.array([u]), st)
             - tyre.tractive_torque(np.array([w0 - h]), np.array([u]), st))[0] / (2 * h)
    assert 0.002 * slope / 75.0 > 2.0
    fine = _spin_run(tyre, st, u, torque, 0.0005, 0.2)
    coarse = _spin_run(tyre, st, u, torque, 0.01, 0.2)
    one_big = _spin_run(tyre, st, u, torque, 1e4, 1e4)
    # All reach the balance T_T(ω) = T: the tractive force does not depend on the step size.
    for w in (fine, coarse, one_big):
        assert tyre.tractive_torque(np.array([w]), np.array([u]), st)[0] == pytest.approx(torque, rel=1e-6)


def test_wheel_traction_in_one_call_gives_the_slip_and_the_curve_of_each_wheel(tyre):
    """WheelTraction.at (one compiled loop over the wheels, its factors in one table) gives, bit for bit, the
    slip, F_T and T_T of the formulas applied wheel by wheel: one rate for all wheels, or one rate each."""
    d = np.array([0.0, 0.01, 0.03, 0.06715, 0.1, DMAX, 0.16, -0.02])
    st = tyre.state(d, d > 0.0)
    u = np.array([-1.5, -0.1, 0.0, 0.2, 1.0, 2.5, 4.0, 3.0])
    traction = tyre.traction(u, st)
    for omega in (np.linspace(-2.0, 9.0, 8), 3.1):
        i = tire.slip(omega, u, R, tyre.speed_floor)
        f_t = st.traction.force(i)
        slip, force, torque = traction.at(omega)
        assert slip.tobytes() == i.tobytes()
        assert force.tobytes() == f_t.tobytes()
        assert torque.tobytes() == ((R - st.deflection) * f_t).tobytes()
        assert force[0] == force[7] == 0.0 and set(np.sign(force[1:7])) == {-1.0, 1.0}  # two wheels off, both signs
