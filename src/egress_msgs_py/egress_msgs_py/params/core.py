"""Core parameters: the run, the time step, the vehicle's bodies and layout, the
initial state, the substrate geometry and the linear ride model.

Defaults describe the egress paper's Table 1 vehicle (30 t, 8 wheels); the
``linear.*`` rows are the ride paper's Table 1 values.
"""

from __future__ import annotations

from ..road_profile import KINDS, TRACKS
from . import Param

S, F, V = "supervisor", "flow", "vehicle"
ALL = (S, F, V)
BODY = (F, V)
T1 = "egress paper Table 1"

# Axle positions are not given. Four axles symmetric about the CG keep the paper's assumption of
# m/8 per wheel exact at rest (section 3.5: p_inf and δ_eq use m/8). Table 1 puts the front axle
# 1814.4 mm ahead of the datum (= vehicle CG); that gives 1.21 m axle spacing, less than the 1.344 m
# tyre diameter, and a tip-back angle of only 48 deg with the Table 1 CG height: the vehicle turns
# over backward on a 25 deg ramp before the adhesion limit matters (docs/vehicle.md). A 1.6 m axle
# spacing (4.8 m wheelbase, usual for 30 t 8x8 vehicles) is used instead; see docs/errata.md.
_AXLES_X = [2.4, 0.8, -0.8, -2.4]
_WHEEL_X = [x for x in _AXLES_X for _ in (0, 1)]
_WHEEL_Y = [1.35, -1.35] * 4
# Table 1: datum 1104.4 mm above the axle axis at the initial stroke Δz_r = 150 mm, hull CG
# 73.6 mm below datum -> axle 1.0308 m below the hull CG at equilibrium, 1.1808 m at full rebound.
_WHEEL_Z = [-1.1808] * 8

PARAMS: list[Param] = [
    # ------------------------------------------------------------------ run control
    Param("run.duration_s", "double", 10.0, "s", "simulated time after which the run ends", "long enough for the "
          "default scenarios; scenarios set their own", (S,), min=0.002, max=36000.0),
    Param("run.step_timeout_s", "double", 5.0, "s",
          "wall time the supervisor waits for one step (after the first) before failing the run",
          "a dead node is reported within 10 s while a slow flow step (<1 s) never trips it", (S,),
          min=0.1, max=600.0),
    Param("run.ready_timeout_s", "double", 60.0, "s",
          "wall time allowed for all nodes to report ready, and for the first step",
          "process start-up plus DDS discovery take a few seconds; generous for a loaded CI machine", (S,),
          min=1.0, max=600.0),
    Param("run.horizon_steps", "integer", 16, "-",
          "steps the flow and vehicle nodes may compute past the last step the supervisor has taken (it grants "
          "more every half horizon; 1: they wait for the supervisor after every step)",
          "the supervisor then records and evaluates off the nodes' critical path, the steps' exchange taking two "
          "hand-offs instead of four, with one grant per 8 steps; a run decided at step k computes at most 16 "
          "steps past it (about 0.3 s of wall time in a wet run) and holds at most 16 steps of messages "
          "(docs/lockstep.md); at most 32, so the steps in flight stay inside the lockstep topics' history depth of 50",
          (S,), min=1, max=32),
    Param("run.stop_on_outcome", "bool", True, "-", "end the run as soon as the outcome is decided",
          "saves time in sweeps; set false to watch the whole duration", (S,)),
    Param("run.bag_chunk_s", "double", 0.5, "s",
          "simulated time one MCAP chunk of the bag spans at most (also closed at 1 MiB); each closed chunk is "
          "flushed and fsynced, so a hard kill (SIGKILL, power cut) loses at most the open chunk",
          "a hard kill loses at most this, and a second of simulated time is what a user can afford to lose: the dry "
          "ramp's 1 MiB chunks already span 0.48 s (2.2 MB per simulated second), so 0.5 s leaves its bags as they "
          "were and bounds the loss of runs that record fewer bytes per second the same way; the recorder, fsyncs "
          "included, then costs 50-90 ms per simulated second of the dry ramp, 1-2 % of its wall time "
          "(bench/bag_chunks.py)", (S,), min=0.01, max=60.0),
    Param("run.max_bag_gb", "double", 10.0, "GB",
          "largest bag a run may write: the supervisor estimates the bag's size from the first messages of "
          "each topic times the messages the run will record, and refuses a run above this at its first step (with "
          "the water on, at the step after the first flow telemetry)",
          "the largest shipped scenario's bag is at most 0.13 GB (the wet egress over its whole 30 s, 8.4 kB per "
          "step); 10 GB is 80 times that and 75 min of the dry ramp (4.4 kB per step) at full recording, while "
          "run.duration_s allows 36,000 s (80 GB); a run meant to be longer raises this", (S,), min=0.001, max=1e4),
    Param("run.record", "string", "all", "-",
          "what the bag records: all (every message), lockstep (all but the flow telemetry) or decimated "
          "(the per-step topics every run.record_decimated_s, the flow telemetry and status topics whole)",
          "all: the bags of the shipped scenarios keep their whole content", (S,),
          choices=("all", "lockstep", "decimated")),
    Param("run.record_decimated_s", "double", 0.02, "s",
          "run.record = decimated: simulated time between two recorded messages of a per-step topic "
          "(/clock, body states, vehicle loads and telemetry, step done); rounded to whole steps",
          "50 Hz: five samples per period of the 10 Hz longitudinal wheel mode, the fastest mode of the "
          "vehicle model (docs/vehicle.md), and a tenth of the per-step bytes at the 2 ms step", (S,),
          min=1e-5, max=10.0),
    Param("view.rate_hz", "double", 20.0, "Hz",
          "simulated-time rate of the view topics the stepped nodes publish for ROS tools (the 3-D scene on "
          "/egress/scene, hull pose, twist and water wrench, wheel poses, joint states, tyre contact wrenches and "
          "slips; docs/lockstep.md), rounded to whole steps; 0: none",
          "20 Hz: a bag replays smoothly in a 3-D panel (about a screen's frame rate at real time), while the "
          "contract topics keep every step for analysis; building and serialising the messages of a view step costs about two "
          "physics steps of the drop test (7.5 % of its steps at 20 Hz, bench/lockstep.py, docs/lockstep.md), so "
          "runs nobody will look at (sweeps) set 0", ALL, min=0.0, max=1000.0),
    Param("outcome.kind", "string", "none", "-", "which outcome evaluator fills summary.json's outcome",
          "none unless the scenario asks for one", (S,), choices=("none", "drop_test", "ramp_climb", "swim", "handling", "ride")),
    Param("outcome.settle_speed_mps", "double", 1e-3, "m/s",
          "drop test: bodies count as at rest when every hull and wheel speed is below this",
          "1 mm/s: far below any ride motion, well above round-off", (S,), min=1e-9, max=1.0),
    Param("outcome.settle_time_s", "double", 0.5, "s", "drop test: how long the bodies must stay at rest",
          "longer than the slowest ride period (about 1 s at 1 Hz) over 2", (S,), min=0.0, max=60.0),
    Param("outcome.slide_back_speed_mps", "double", 0.1, "m/s",
          "ramp climb: the climb has failed once the hull slides back down the ramp faster than this",
          "above the speed noise of wheel hop, well below any climbing speed", (S,), min=1e-4, max=10.0),
    Param("outcome.significant_speed_mps", "double", 0.44704, "m/s",
          "ramp climb: the forward hull speed that counts as 'significant' in the egress paper's criterion "
          "(section 5, Fig. 12: front wheels past the inflection point with significant forward velocity)",
          "the paper gives no number: 1 mph, a fifth of its 5 mph initial speed, is clearly moving (4.5 times "
          "outcome.slide_back_speed_mps, above the speed noise of wheel hop), where its failed climbs "
          "(Figs. 13-14) stand at zero speed", (S,), min=0.0, max=10.0),
    Param("outcome.average_s", "double", 4.0, "s", "swim: the mean speed, draft, trim and thrust are over the last "
          "this many seconds", "several periods of the on/off propeller control and of the hull's heave", (S,),
          min=0.0, max=3600.0),
    # ------------------------------------------------------------------ time and gravity
    Param("sim.dt_s", "double", 0.002, "s", "coupling time step of the lockstep", T1 + " (2 ms)", ALL,
          min=1e-5, max=0.05),
    Param("sim.gravity_mps2", "double", 9.81, "m/s^2", "gravitational acceleration (acts along world -z)",
          "standard gravity rounded as in Wong (2008); the ride paper's g = 10 is set by its scenarios. The range "
          "starts at 1 (the Moon's 1.62 is inside): the tyres' grip, the water's buoyancy and the ramp climb's "
          "verdict (climbed or rolled back) all come from the weight, and without it a vehicle coasts up any ramp",
          BODY, min=1.0, max=20.0),
    # ------------------------------------------------------------------ bodies
    Param("vehicle.hull_mass_kg", "double", 30000.0 - 8 * 234.0, "kg", "sprung (hull) mass",
          T1 + ": vehicle mass 30000 kg less 8 wheel assemblies of 234 kg", BODY, min=1.0, max=1e6),
    Param("vehicle.hull_inertia_kgm2", "double_array", [6.78e4, 2.04e5, 2.07e5], "kg m^2",
          "hull moments of inertia about its CG (Ixx, Iyy, Izz), products neglected", T1, BODY,
          min=1e-6, max=1e8, length=3),
    Param("vehicle.wheel_mass_kg", "double", 234.0, "kg", "mass of one wheel assembly", T1, BODY, min=0.1, max=1e4),
    Param("vehicle.wheel_inertia_kgm2", "double_array", [33.1, 99.7, 101.0], "kg m^2",
          "wheel assembly moments of inertia about its CG (xx, yy, zz)", T1, BODY, min=1e-6, max=1e5, length=3),
    Param("vehicle.wheel_spin_inertia_kgm2", "double", 75.0, "kg m^2", "rotational inertia I_w,r about the spin axis",
          T1, BODY, min=1e-6, max=1e4),
    Param("vehicle.wheel_radius_m", "double", 0.672, "m", "undeflected tyre radius R_w", T1, BODY, min=0.05, max=3.0),
    Param("vehicle.wheel_x_m", "double_array", _WHEEL_X, "m",
          "wheel centre x in the hull frame (from the hull CG), one per wheel",
          "not in the papers: 4 axles 1.6 m apart symmetric about the CG, so each wheel carries m/8 at rest as "
          "section 3.5 assumes; Table 1's front axle 1814.4 mm ahead of the CG cannot hold (errata E1)", BODY,
          min=-50.0, max=50.0),
    Param("vehicle.wheel_y_m", "double_array", _WHEEL_Y, "m", "wheel centre y in the hull frame, one per wheel",
          "not in the papers: track 2.7 m, typical of 30 t 8x8 vehicles about 3 m wide (propellers at +-1.1875 m "
          "sit inboard)", BODY, min=-50.0, max=50.0),
    Param("vehicle.wheel_z_m", "double_array", _WHEEL_Z, "m",
          "wheel centre z in the hull frame at full rebound (Δz = 0, spring free length for the linear model)",
          T1 + ": axle 1104.4 mm below datum at the 150 mm initial stroke, hull CG 73.6 mm below datum", BODY,
          min=-50.0, max=50.0),
    # ------------------------------------------------------------------ initial state
    Param("init.hull_position_m", "double_array", [-10.0, 0.0, 1.7], "m", "initial world position of the hull CG",
          "scenarios set it; the default puts the Table 1 vehicle on flat ground near rest height", BODY,
          min=-1e4, max=1e4, length=3),
    Param("init.hull_pitch_deg", "double", 0.0, "deg", "initial hull pitch (positive nose down, about +y)",
          "level start", BODY, min=-90.0, max=90.0),
    Param("init.speed_mps", "double", 5 * 0.44704, "m/s", "initial forward speed of hull and wheels",
          T1 + ": initial vehicle speed 5 mph", BODY, min=-50.0, max=50.0),
    Param("init.suspension_travel_m", "double", 0.150, "m", "initial Δz of every wheel",
          T1 + ": initial suspension stroke 150 mm", BODY, min=-1.0, max=2.0),
    Param("init.static", "bool", False, "-",
          "start at rest in the static equilibrium of the linear model on level ground: the hull CG's height, its "
          "pitch and roll and every wheel's travel (Δx, Δz) solved before the run (egress_flow.static_start), in "
          "place of the z of init.hull_position_m, init.hull_pitch_deg and init.suspension_travel_m (its x and y "
          "and init.speed_mps kept)",
          "false: the start a scenario gives (a drop from a height, a vehicle afloat or on a ramp); one "
          "init.suspension_travel_m cannot start springs of different loads at their equilibrium (the ride "
          "vehicle's front springs carry 55 mm at rest, the rear 43 mm), and such a start settles for a second, "
          "so the road scenarios set true", (F,)),
    # ------------------------------------------------------------------ substrate (section 2.1)
    Param("substrate.angle_deg", "double", 25.0, "deg", "ramp angle θ (0 = flat ground)", T1 + " (baseline 25 deg)",
          (F, V), min=0.0, max=60.0),
    Param("substrate.foot_x_m", "double", 0.0, "m", "world x of the ramp foot",
          "world origin at the ramp foot", (F, V), min=-1e4, max=1e4),
    Param("substrate.foot_z_m", "double", 0.0, "m", "world z of the ramp foot and of the ground before it",
          "world origin at the ramp foot", (F, V), min=-1e4, max=1e4),
    Param("substrate.height_m", "double", 3.0, "m", "rise of the slope from the foot to the inflection point",
          "not in the paper: a ship's stern ramp rising about 3 m, longer (7.1 m) than the 4.8 m wheelbase at 25 deg "
          "so all wheels are on the slope together", (F, V), min=0.0, max=100.0),
    Param("substrate.transition_m", "double", 0.3, "m",
          "width of the gradual change of force direction at the ramp's corners (section 3.5 item 8)",
          "not in the paper: R_w sin 25 deg = 0.28 m is how far a wheel centre moves while its contact rolls "
          "over the corner", (V,), min=0.0, max=10.0),
    Param("substrate.ground_before_foot", "bool", True, "-",
          "hard ground before the ramp foot (dry runs); false: open water", "dry runs are the default", (F, V)),
    # ------------------------------------------------------------------ road profile per wheel track (road_profile.py)
    Param("substrate.road.kind", "string", "flat", "-",
          "road profile on the flat ground, per wheel track (left: world y >= 0): flat; bump or pothole (raised "
          "cosine); sine; bounce_sweep (a sine sweep, both tracks in phase); roll_sweep (the tracks in anti-phase); "
          "iso8608 (a random road of a chosen class, the tracks independent)",
          "the egress paper's substrate has no profile beyond its ramp", (V,), choices=KINDS),
    Param("substrate.road.tracks", "string", "both", "-", "which tracks carry a bump, pothole or sine",
          "both: a hump across the road; one track gives roll input", (V,), choices=TRACKS),
    Param("substrate.road.start_x_m", "double", 0.0, "m", "world x where the profiled stretch (or the bump) begins",
          "world origin, as the ramp foot", (V,), min=-1e4, max=1e4),
    Param("substrate.road.length_m", "double", 200.0, "m",
          "length in x of the sine, sweep or random stretch (flat beyond)",
          "10 s at 70 km/h, long enough for a sweep through the body and wheel-hop modes", (V,), min=0.01, max=1e5),
    Param("substrate.road.taper_m", "double", 5.0, "m",
          "distance over which a sine, sweep or random stretch fades in and out (raised cosine) at each end",
          "keeps the surface C1 (no jump in the contact normal); 5 m is a quarter of a second at 70 km/h, "
          "shorter than one period of any sweep above 0.5 Hz at that speed (39 m)", (V,), min=0.01, max=1e4),
    Param("substrate.road.bump_length_m", "double", 3.7, "m", "base length of the bump or pothole",
          "the common 12 ft (3.7 m) residential speed hump, 3 in high (e.g. Montgomery County MD's humps, 3 in by 12 "
          "or 22 ft; ITE's 1997 recommended practice, not read here); its parabolic or circular profile is "
          "approximated by the raised cosine", (V,), min=0.01, max=1e3),
    Param("substrate.road.bump_height_m", "double", 0.075, "m", "height of the bump, depth of the pothole",
          "3 in (76 mm, taken as 75 mm), the 12 ft hump's height", (V,), min=0.0, max=5.0),
    Param("substrate.road.amplitude_m", "double", 0.003, "m", "amplitude of the sine and the sweeps",
          "small-amplitude excitation for transmissibility: over a 0.5-20 Hz sweep at 70 km/h, 3 mm keeps every "
          "tyre of the ride paper's 400 kg vehicle on the ground through wheel hop (least wheel load 412 N of the "
          "1104-1349 N static, scenarios/ride_bounce_sweep.yaml); at 5 mm its tyres leave the ground at 12-17 Hz",
          (V,), min=0.0, max=1.0),
    Param("substrate.road.wavelength_m", "double", 5.0, "m", "wavelength of the sine",
          "excites 3.9 Hz at 70 km/h, between the body modes (1-2 Hz) and wheel hop (10-15 Hz)", (V,),
          min=0.01, max=1e4),
    Param("substrate.road.sweep_start_hz", "double", 0.5, "Hz",
          "excitation frequency at the start of a sweep, at the vehicle's speed (init.speed_mps)",
          "below the body bounce, pitch and roll modes of road vehicles (1-2 Hz)", (V,), min=0.001, max=1e3),
    Param("substrate.road.sweep_end_hz", "double", 20.0, "Hz",
          "excitation frequency at the end of a sweep, at the vehicle's speed (linear in time between)",
          "above the wheel-hop modes of road vehicles (10-15 Hz)", (V,), min=0.001, max=1e3),
    Param("substrate.road.iso_class", "string", "C", "-",
          "ISO 8608 road class of the random road: its G_d(n0) is the class's geometric mean "
          "(data/iso8608_classes.csv)", "C, an average road (A very good to H very poor)", (V,),
          choices=tuple("ABCDEFGH")),
    Param("substrate.road.iso_n_min_cpm", "double", 0.011, "cycles/m",
          "lowest spatial frequency of the random road", "ISO 8608's band for road classification, "
          "0.011-2.83 cycles/m (wavelengths 91 m to 0.35 m)", (V,), min=1e-4, max=100.0),
    Param("substrate.road.iso_n_max_cpm", "double", 2.83, "cycles/m",
          "highest spatial frequency of the random road", "ISO 8608's band for road classification "
          "(at 70 km/h: 0.2 to 55 Hz)", (V,), min=1e-4, max=100.0),
    Param("substrate.road.iso_components", "integer", 2000, "-",
          "number of sinusoids of the random road (equal bands over its spatial frequency range)",
          "the profile repeats after 1/Δn = 709 m over the default band, 3.5 times the default length (the contact "
          "interpolates it from nodes, so its cost does not grow with the count: bench/road_contact.py)", (V,),
          min=1, max=100000),
    Param("substrate.road.seed", "integer", 1, "-", "seed of the random road's phases (the same seed, the same road)",
          "any fixed seed makes runs reproducible", (V,), min=0, max=2**31 - 1),
    # ------------------------------------------------------------------ vehicle model choice
    Param("vehicle.model", "string", "wong", "-",
          "vehicle solver: 'wong' (egress paper sections 3.4-3.6) or 'linear' (ride paper: linear springs and dampers)",
          "the defaults describe the egress paper's Table 1 vehicle, whose solver is 'wong'; the linear model's "
          "defaults are the ride paper's 400 kg vehicle (scenarios/drop_test.yaml)", (V,), choices=("wong", "linear")),
    # ------------------------------------------------------------------ linear ride model (ride paper Table 1)
    Param("linear.suspension_k_Npm", "double", 20e3, "N/m", "suspension spring rate, vertical",
          "ride paper Table 1", (F, V), min=0.0, max=1e9),
    Param("linear.suspension_c_Nspm", "double", 2e3, "N s/m", "suspension damping constant, vertical",
          "ride paper Table 1", (V,), min=0.0, max=1e8),
    Param("linear.tire_k_Npm", "double", 150e3, "N/m", "tyre vertical spring rate", "ride paper Table 1", (F, V),
          min=1.0, max=1e10),
    Param("linear.tire_c_Nspm", "double", 0.0, "N s/m", "tyre vertical damping",
          "the ride paper's tyre is a pure spring", (V,), min=0.0, max=1e8),
    Param("linear.horizontal_k_Npm", "double", 1e5, "N/m", "longitudinal wheel-hull spring rate",
          "not in the ride paper: puts the longitudinal mode of a 25 kg wheel near 10 Hz, typical of rubber-"
          "bushed arms", (F, V), min=0.0, max=1e10),
    Param("linear.horizontal_c_Nspm", "double", 2e3, "N s/m", "longitudinal wheel-hull damping",
          "not in the ride paper: damping ratio about 0.6 for that 10 Hz mode", (V,), min=0.0, max=1e8),
]
