"""Parameters of the egress paper's vehicle solver (tire, suspension, powertrain, propeller control, substrate).

Defaults are the egress paper's Table 1 values where it gives them. The
coefficient matrices it leaves out are derived for the Table 1 vehicle by
``egress_vehicle.derived_defaults`` (run ``python -m egress_vehicle.derived_defaults``
to reprint them; a unit test checks these numbers against it); the reasoning
is in each row's ``source`` and in docs/vehicle.md.
"""

from __future__ import annotations

from . import Param

V = ("vehicle",)
T1 = "egress paper Table 1"
MPH = 0.44704
DERIVED = "derived by egress_vehicle.derived_defaults: "
REF_TYRE = ("reference tyre D = 1.344 m, h = 0.336 m, assumed section width 0.43 m, elliptical hard-surface "
            "footprint of the tread chord 2 sqrt(D δ - δ²) and crown chord 2 sqrt(B δ - δ²) (Wong 2008), ground "
            "pressure = p_inf + carcass pressure 40 kPa")

PARAMS: list[Param] = [
    # ------------------------------------------------------------------ tyre (section 3.5)
    Param("tire.k_t", "double", 4.0e6, "N/m^2", "tyre tangential (tread) spring rate per unit contact length", T1,
          V, min=1.0, max=1e12),
    Param("tire.section_height_m", "double", 0.33575, "m", "tyre section height h", T1, V, min=1e-3, max=2.0),
    Param("tire.k_e", "double", 7.0, "-", "tyre construction parameter k_e (7 radial, 15 bias ply)", T1, V,
          min=0.0, max=100.0),
    Param("tire.max_deflection_m", "double", 0.140, "m", "tyre maximum deflection δ_max", T1, V, min=1e-4, max=1.0),
    Param("tire.c_pi", "double_array", [-40000.0, 68.31870310847998, 0.0, 0.0], "Pa, Pa/kg^i",
          "c_pi: inflation pressure p_inf = Σ c_i (m/8)^i from the equilibrium wheel load in kg",
          DERIVED + REF_TYRE + "; the pressure is the one at which the equilibrium load deflects the tyre 0.2 h "
          "(67 mm: a cross-country setting of a central-tyre-inflation 8x8): p = W g / A_e(0.2 h) - 40 kPa, "
          "216 kPa at 3750 kg", V, length=4),
    Param("tire.c_kn", "double_array", [85534.90318332329, 2.1383725795830824, 0.0], "N/m, N/(m Pa^i)",
          "c_kN: tyre normal spring rate k_N = Σ c_i p_inf^i",
          DERIVED + "secant rate of the reference tyre at the design deflection, (p + p_c) A_e(0.2 h) / (0.2 h): "
          "linear in pressure, as Wong's measured vertical stiffnesses are, and gives δ_eq = 0.2 h exactly", V,
          length=3),
    Param("tire.c_ml", "double_array",
          [9733.711058696827, 0.2433427764674207, 0.0, 0.0, -14788.480662896496, -0.3697120165724124, 0.0, 0.0,
           -4770.403358696103, -0.11926008396740259, 0.0, 0.0], "kg/(m^i Pa^j)",
          "c_mL: effective mass load m_L = Σ_{i=1..3} Σ_{j=0..3} c_ij p_inf^j δ^i, row-major (i, j)",
          DERIVED + "m_L g = (p + p_c) A_e(δ) of the " + REF_TYRE + "; A_e fitted by a cubic in δ over (0, δ_max], "
          "exact at 0.2 h (fit error < 0.04 %)", V, length=12),
    Param("tire.c_lt", "double_array", [1.0, 0.0, 0.0], "-, 1/m^i",
          "c_lt: contact length l_t = 2 sqrt(D δ - δ²) Σ c_i δ^i",
          "on a hard surface the footprint length is the chord of the undeflected tread circle (Wong 2008): no "
          "correction", V, length=3),
    Param("tire.c_b", "double_array", [0.09010995379391372, 2.9600153794811694, -9.827002461903472], "m/m^i",
          "c_b: tyre (footprint) width b_ti = Σ c_i δ^i",
          DERIVED + "equivalent rectangular width π/4 · 2 sqrt(B δ - δ²) of the elliptical footprint (so l_t b_ti = "
          "A_e) with section width B = 0.43 m (aspect ratio 0.78, a full-profile off-road radial), quadratic "
          "fit over [δ_max/10, δ_max] (error < 6 %)", V, length=3),
    Param("tire.c_thetac", "double_array", [1.0, 0.0, 0.0], "-, 1/m^i",
          "c_θc: compression half-angle θ_c = acos(1 - δ/R_w) Σ c_i δ^i",
          "the geometric half-angle of the chord (Wong 2008): no correction", V, length=3),
    Param("tire.c_a0", "double", 1.5687041621521896, "m^(2-c_A1)", "c_A0 of the footprint area A_fp = c_A0 δ^c_A1",
          DERIVED + "log-log fit of the elliptical footprint l_t b_ti over [δ_max/10, δ_max] (error < 5 %)", V,
          min=1e-9, max=1e3),
    Param("tire.c_a1", "double", 0.8934511475287893, "-", "c_A1 of the footprint area A_fp = c_A0 δ^c_A1",
          DERIVED + "same fit as tire.c_a0", V, min=0.0, max=5.0),
    Param("tire.damping_ratio", "double", 0.05, "-",
          "damping ratio of the tyre's normal force, c_N = 2 ζ sqrt(m_w dF_N/dd) (the paper's substrate damping)",
          "not in the paper (section 4.5 passes substrate damping forces without values): radial tyres have "
          "little hysteresis, 0.03-0.1 of critical; wheel hop is damped mainly by the suspension damper", V,
          min=0.0, max=5.0),
    Param("tire.slip_speed_floor_mps", "double", 0.5, "m/s",
          "speed floor v_0 of the slip denominator max(|R_w ω|, |u|, v_0)",
          "not in the paper: keeps the slip finite at standstill, where the tyre force becomes a damper "
          "k_t l_t²/(2 v_0); that force is held over the step, and 8 such dampers on 30 t stay well inside "
          "explicit stability at dt = 2 ms (8 k_t l_t² dt / (2 v_0 m) = 0.73 < 2)", V, min=1e-4, max=10.0),
    Param("tire.slip_speed_source", "string", "hull", "-",
          "speed u of the slip: 'hull' (hull CG velocity along each wheel's substrate tangent) or 'wheel' (each "
          "wheel centre's velocity along its tangent)",
          "section 3.5 ('u is the horizontal velocity of the hull'); 'wheel' is Wong's definition: its tyre "
          "damping acts on the wheel's own mass, explicitly stable only for sim.dt_s <= 0.173 ms (refused above), "
          "and there it damps the braked pitch mode as 'hull' does (docs/vehicle.md)", V,
          choices=("hull", "wheel")),
    # ------------------------------------------------------------------ substrate adhesion (section 3.5)
    Param("substrate.mu_p", "double", 0.6, "-", "peak coefficient of adhesion μ_p", T1, V, min=0.0, max=5.0),
    Param("substrate.mu_s", "double", 0.4, "-", "sliding coefficient of adhesion μ_s", T1, V, min=0.0, max=5.0),
    Param("substrate.mu_l", "double", 0.8, "-", "limiting (ceiling) coefficient of adhesion μ_L", T1, V,
          min=0.0, max=5.0),
    # ------------------------------------------------------------------ suspension (section 3.4)
    Param("suspension.rebound_stroke_m", "double", 0.150, "m", "rebound stroke Δz_r (equilibrium travel)", T1, V,
          min=1e-4, max=2.0),
    Param("suspension.jounce_stroke_m", "double", 0.150, "m", "jounce stroke Δz_j", T1, V, min=1e-4, max=2.0),
    Param("suspension.c_fcyl", "double_array",
          [17901.214919868948, 5065.1266796951, 2306162.334035461, -30590052.823235944, 223023765.92128325,
           -762184478.977406, 1067224512.745994], "N/m^i",
          "c_Fcyl: cylinder spring force Σ c_i Δz^i on the wheel (downward), Δz in [0, Δz_r + Δz_j]",
          DERIVED + "hydropneumatic cylinder, polytropic gas column (n = 1.4) carrying the sprung weight per "
          "wheel (34.49 kN) at Δz = Δz_r with rate (2π 1.2 Hz)² · 3516 kg = 199.9 kN/m (1.2 Hz: a soft "
          "off-road ride for a heavy 8x8); degree-6 fit over the stroke, exact in force and rate at Δz_r", V,
          length=7),
    Param("suspension.c_betacyl", "double_array", [15906.009268831265, 0.0, 0.0, 0.0], "N s/m^(i+1)",
          "c_βcyl: cylinder damping rate β = Σ c_i Δw^i",
          DERIVED + "linear damper at 0.3 of critical for the sprung mass per wheel on the cylinder rate, "
          "2 · 0.3 sqrt(199.9 kN/m · 3516 kg): the usual compromise of off-road ride damping (0.2-0.4)", V,
          length=4),
    Param("suspension.k_rl", "double", 5.0e6, "N/m", "rebound-limiter spring rate k_rl",
          "not in the paper: stiff stop; the cylinder's 17.9 kN preload at full rebound stretches it 3.6 mm", V,
          min=0.0, max=1e10),
    Param("suspension.zeta_rl", "double", 0.5, "-", "rebound-limiter damping ratio ζ_rl (β = 2 ζ sqrt(m_w k))",
          "not in the paper: a well-damped stop (half critical on the wheel mass) that does not bounce", V,
          min=0.0, max=10.0),
    Param("suspension.k_jl", "double", 5.0e6, "N/m", "jounce-limiter (bump stop) spring rate k_jl",
          "not in the paper: 2.6 times the cylinder's rate at full jounce (1.9 MN/m); one more g of corner load "
          "(34.5 kN) compresses it 7 mm", V, min=0.0, max=1e10),
    Param("suspension.zeta_jl", "double", 0.5, "-", "jounce-limiter damping ratio ζ_jl (β = 2 ζ sqrt(m_w k))",
          "not in the paper: half critical on the wheel mass, as the rebound stop, so a wheel hitting the bump "
          "stop is not thrown back", V, min=0.0, max=10.0),
    Param("suspension.k_hor", "double", 923794.9719419639, "N/m", "horizontal wheel-hull spring rate k_hor",
          DERIVED + "longitudinal wheel mode at 10 Hz on the 234 kg wheel, (2π 10 Hz)² m_w: stiff enough that "
          "a 22 kN tractive force moves the wheel 24 mm", V, min=0.0, max=1e10),
    Param("suspension.zeta_hor", "double", 0.5, "-", "horizontal damping ratio ζ_hor (β = 2 ζ sqrt(m_w k_hor))",
          "not in the paper: half critical, the longitudinal mode settles within a cycle", V, min=0.0, max=10.0),
    # ------------------------------------------------------------------ powertrain (section 3.6)
    Param("powertrain.c_apf", "double_array",
          [176579.99999999997, 22811.83489932919, -18233.347332398524, 1907.8065429392543], "N/(m/s)^j",
          "C_APF: maximum available vehicle tractive force Σ C_j v_eq^j",
          DERIVED + "cubic fitted to min(F_max, η P / v) over [0, 6] m/s, exact at v = 0: F_max = 0.6 m g "
          "(176.6 kN, the 60 % gradeability of 30 t 8x8 vehicles), P = 450 kW engine, η = 0.85 driveline "
          "(382 kW at the wheels; fit error < 9 %)", V, length=4),
    Param("powertrain.apf_max_speed_mps", "double", 6.0, "m/s",
          "upper end of the speed range of C_APF; v_eq is clipped to [0, this] when evaluating it",
          DERIVED + "the fit range, above the 8 mph (3.6 m/s) land target of the egress runs", V,
          min=0.01, max=100.0),
    Param("powertrain.torque_scale", "double", 1.0, "-", "factor on the available powertrain torque",
          "1: the full powertrain; the half-torque case of the paper sets 0.5", V, min=0.0, max=10.0),
    Param("powertrain.torque_ratio_limit", "double", 0.375, "-",
          "torque distribution ratio limit: largest share of the available torque T_AP one wheel may take",
          T1 + " (0.375; read as a share of the total, three times the equal share 1/8)", V, min=0.0, max=1.0),
    # The flow node bounds the vehicle's speed with ω_lim (egress_flow.divergence).
    Param("powertrain.omega_lim_rpm", "double", 500.0, "rev/min", "wheel rotational speed upper limit ω_lim", T1,
          ("flow", "vehicle"), min=0.0, max=1e5),
    Param("powertrain.target_slip", "double", 0.25, "-", "target slip i_tar", T1, V, min=1e-3, max=0.999),
    Param("powertrain.slip_rule", "string", "limit", "-",
          "target-slip rule: 'printed' (no torque while slip < i_tar, as printed) or 'limit' (no torque beyond "
          "i_tar on a loaded wheel)", "the printed rule powers only wheels already slipping past the target and runs "
          "them away to ω_lim; the limit rule is traction control and is the default", V, choices=("printed", "limit")),
    # ------------------------------------------------------------------ propeller control (section 4.5)
    Param("control.water_speed_mps", "double", 5 * MPH, "m/s", "objective speed in water (propellers off above)",
          T1 + " (5 mph)", V, min=0.0, max=50.0),
    Param("control.substrate_speed_mps", "double", 8 * MPH, "m/s",
          "objective speed on the substrate (propellers off above)", T1 + " (8 mph)", V, min=0.0, max=50.0),
    Param("control.prop_submergence_min", "double", 0.5, "-",
          "water fraction over a disc from which the propeller counts as below the free surface",
          "not in the paper: a disc at least half in water", V, min=0.0, max=1.0),
    # ------------------------------------------------------------------ virtual buoyancy (section 3.4 item 3)
    Param("vehicle.missing_volume_m3", "double", 6.25e-4, "m^3",
          "removed suspension volume per wheel, its buoyancy added virtually at the wheel centre", T1, V,
          min=0.0, max=10.0),
]
