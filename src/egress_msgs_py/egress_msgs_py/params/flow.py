"""Parameters of the flow/6DOF node's water model (grid, fluids, hull shape, propellers)."""

from __future__ import annotations

from . import Param

PARAMS: list[Param] = []

# ============================================================================ flow solver
# Block owned by the VOF flow solver (egress_flow.flow_solver and its operator modules);
# numerics and reasoning in docs/flow.md.  Gravity is the core table's sim.gravity_mps2.
_T1_FLOW = "egress paper Table 1"
_FLOW = ("flow",)

PARAMS += [
    Param("flow.domain.length", "double", 40.0, "m", "length of the 2-D (x-z) flow domain along the approach",
          "egress paper Fig. 2: the 3-D domain is 40 m long; the 2-D plane keeps that length", _FLOW, min=1.0, max=500.0),
    Param("flow.domain.height", "double", 8.0, "m", "height of the flow domain above its bottom",
          "not the paper's 30 m: 5 m of water (about four hull drafts, so the bottom does not change the hull's "
          "flow) and 3 m of air (the 0.8 m freeboard plus ramp top and splash) keep the default grid at 5120 cells",
          _FLOW, min=0.5, max=200.0),
    Param("flow.grid.cells_x", "integer", 160, "-", "cells along x (uniform)",
          "0.25 m cells: the coarsest that still puts 5 cells across the 1.3 m hull draft and 2 across the 0.45 m "
          "propeller disc; chosen for speed (bench/flow_step.py), refine for accuracy", _FLOW, min=3, max=20000),
    Param("flow.grid.cells_z", "integer", 32, "-", "cells along z (uniform)",
          "0.25 m cells over the 8 m height, square cells like cells_x", _FLOW, min=3, max=20000),
    Param("flow.water_level", "double", 5.0, "m", "still-water free-surface height above the domain bottom",
          "the paper specifies it relative to the ramp's inflection point without a value; 5 m of depth, the ramp "
          "geometry then places the inflection point relative to it", _FLOW, min=0.01, max=200.0),
    Param("flow.front_boundary", "string", "outlet", "-", "x-max boundary: hydrostatic pressure outlet or wall",
          "egress paper section 2.2: the front boundary is a pressure outlet with hydrostatic ambient pressure",
          _FLOW, choices=("outlet", "wall")),
    Param("flow.cfl", "double", 0.45, "-", "advective Courant-number limit of the flow sub-steps (per axis)",
          "split geometric VOF (Weymouth & Yue 2010) is bounded up to 0.5; 0.45 leaves a margin", _FLOW,
          min=0.01, max=0.5),
    Param("flow.max_substeps", "integer", 200, "-",
          "sub-steps allowed in one flow advance (a coupling step or a flow window) before a blow-up is declared",
          "a 2 ms step at 0.25 m cells needs one sub-step up to 56 m/s; 200 means velocities far beyond physical", _FLOW,
          min=1, max=100000),
    Param("flow.water.density", "double", 999.98, "kg/m^3", "water density", _T1_FLOW, ("flow", "vehicle"),
          min=1.0, max=2000.0),
    Param("flow.water.viscosity", "double", 1.51e-3, "Pa s", "water dynamic viscosity", _T1_FLOW, _FLOW, min=1e-7, max=1.0),
    Param("flow.air.density", "double", 1.18415, "kg/m^3", "air density", _T1_FLOW, _FLOW, min=1e-3, max=100.0),
    Param("flow.air.viscosity", "double", 1.86e-5, "Pa s", "air dynamic viscosity", _T1_FLOW, _FLOW, min=1e-8, max=1.0),
    Param("flow.surface_tension", "double", 0.072, "N/m", "water-air surface tension (0 switches the CSF force off)",
          _T1_FLOW, _FLOW, min=0.0, max=1.0),
    Param("flow.momentum.advection", "string", "tvd", "-", "face values of the consistent momentum transport",
          "the paper runs first order ('upwind', kept as an option); the minmod-limited MUSCL values are second order "
          "in smooth flow and halve the dam-break front's distance from the 64-cell solution at equal cost per cell "
          "(docs/flow.md)", _FLOW,
          choices=("tvd", "upwind")),
    Param("flow.turbulence.model", "string", "smagorinsky", "-", "eddy-viscosity closure",
          "the paper's realizable k-epsilon needs two transport equations and wall functions the coarse 2-D grid "
          "cannot resolve; the algebraic Smagorinsky-Lilly closure gives the eddy dissipation of jet and wake at the "
          "cost of one strain-rate evaluation (docs/flow.md)", _FLOW, choices=("smagorinsky", "laminar")),
    Param("flow.turbulence.c_s", "double", 0.1, "-", "Smagorinsky constant C_s",
          "0.1, the value usual for shear flows (Pope 2000, section 13.4; Lilly's 0.17 is for isotropic turbulence "
          "and over-damps jets)", _FLOW, min=0.0, max=0.5),
    Param("flow.ramp.thickness", "double", 0.40, "m", "thickness of the ramp plate (water flows under it)",
          "not in the paper: a ship's ramp is a stiffened plate of roughly this depth; it must also span at least "
          "1.5 cells so the penalised plate blocks the flow (0.375 m at the default 0.25 m cells)", _FLOW,
          min=0.01, max=10.0),
    Param("flow.disc.advance_ahead", "double", 1.0, "-",
          "distance of the advance-speed sampling area ahead of a disc, in disc diameters",
          "not in the paper (it names an area without giving it): one diameter ahead is outside most of the disc's "
          "own induced inflow yet inside the hull's wake", _FLOW, min=0.01, max=20.0),
    Param("flow.disc.advance_height", "double", 1.0, "-", "diameter of the advance-speed sampling area, in disc diameters",
          "not in the paper: the disc's own height, so the sampled area is the disc projected forward", _FLOW,
          min=0.01, max=20.0),
    Param("flow.disc.wake", "string", "effective", "-",
          "advance speed a disc's K_T(J), K_Q(J) are read at: the sampled inflow less the disc's own induction "
          "there (effective) or the sampled inflow itself (total)",
          "effective: open-water curves are given against the undisturbed stream, and in 2-D the disc's own "
          "induction one diameter ahead is still about 30 % of its value at the disc, which read as inflow makes the "
          "thrust 6-8 % low (docs/flow.md, open_water); total is the uncorrected reading, kept for comparison",
          _FLOW, choices=("effective", "total")),
    Param("flow.disc.in_flow", "bool", True, "-",
          "the propellers' thrust is a momentum source of the water (true: an actuator disc, with its jet, its inflow "
          "and its pressure on the hull) or acts on the hull alone, the water not feeling the propellers (false)",
          "true: the paper's actuator disc. In the 2-D plane the disc spans the whole beam, so its inflow runs under the "
          "whole hull bottom and lowers the hull's lift by 1.5-2.3 times the thrust on the egress's swim and slope "
          "(docs/egress.md, \"Where the grids part\"); false takes that interaction out, as a self-propulsion "
          "computation with the thrust applied as an external force does (ITTC 7.5-03-03-01)", _FLOW),
    Param("flow.damping.zone_aft", "double", 0.0, "m", "width of the wave-absorbing zone at the aft (x-min) boundary",
          "off: the paper's domain has none (its aft boundary is a zero-velocity inlet); widen it to absorb waves "
          "the hull radiates aft in long swims", _FLOW, min=0.0, max=250.0),
    Param("flow.damping.zone_front", "double", 0.0, "m", "width of the wave-absorbing zone at the front (x-max) boundary",
          "off: the paper's front boundary is a pressure outlet without damping", _FLOW, min=0.0, max=250.0),
    Param("flow.damping.rate", "double", 0.0, "1/s", "velocity damping rate at the boundary side of the zones",
          "0 (off); about the wave frequency or a few times it absorbs a wave over a zone of 0.5-1 wavelength "
          "(the floating_box validation uses 10 1/s over 1.6 m for 5 rad/s waves)", _FLOW, min=0.0, max=1000.0),
    Param("flow.body.sample_offset_cells", "double", 2.0, "-", "offset of the surface-stress samples outside a body, in cells",
          "the penalisation smears the body surface over about one cell; two cells out the samples' bilinear "
          "stencils touch no penalised face", _FLOW, min=0.5, max=10.0),
]

# ============================================================================ propellers and hull
# Block owned by the propeller / hull / hydrostatics work (egress_flow.propeller,
# egress_flow.hull_geometry, egress_flow.hydrostatics); reasoning and numbers in
# docs/propeller.md and docs/hydrostatics.md. Positions are in the hull body frame
# (x forward, y to port, z up, origin at the hull CG, which Table 1 puts 73.6 mm below the datum).
_T1 = "egress paper Table 1"
_PROP_X = -3.7334  # Table 1: -3733.4 mm from the datum, which is at the CG's x
_PROP_Z = -0.450 + 0.0736  # Table 1: -450 mm from the datum, datum 73.6 mm above the hull CG

PARAMS += [
    # ---------------------------------------------------------------- propellers (section 3.2)
    Param("propeller.blade_count", "integer", 4, "-", "Wageningen B-series blade count Z",
          "not in the paper: Z = 4, the most used and most completely charted member of the series; at "
          "2000 rpm and D = 0.45 m its blade frequency (133 Hz) is far from any hull mode", ("flow",), min=2, max=7),
    Param("propeller.pitch_ratio", "double", 0.8, "-", "pitch-diameter ratio P/D",
          "not in the paper: P/D 0.8 absorbs 185 kW per propeller at bollard and 2000 rpm (370 kW for two, within a "
          "30 t 8x8's 400-450 kW engine), gives 32 kN bollard thrust and 29 kN at 5 mph, 2.5x the ~11 kN hull "
          "resistance estimated there; P/D 1.0 would need 580 kW", ("flow",), min=0.5, max=1.4),
    Param("propeller.blade_area_ratio", "double", 0.70, "-", "expanded blade-area ratio AE/A0",
          "not in the paper: 0.70, the series' heavily loaded middle (B4-70); Keller's criterion would ask for more "
          "than the series' 1.05 at this loading, so cavitation at bollard is expected and, as in the paper, not "
          "modelled", ("flow",), min=0.30, max=1.05),
    Param("propeller.speed_rpm", "double", 2000.0, "rpm", "rotational speed when the propellers are on",
          _T1, ("flow", "vehicle"), min=0.0, max=10000.0),
    Param("propeller.hub_radius_m", "double", 0.050, "m", "hub (inner) radius of the actuator disc", _T1, ("flow",),
          min=0.0, max=5.0),
    Param("propeller.tip_radius_m", "double", 0.225, "m", "outer radius R of the actuator disc (D = 2R)", _T1,
          ("flow",), min=0.01, max=5.0),
    Param("propeller.axial_length_m", "double", 0.100, "m", "axial length over which the disc force is spread", _T1,
          ("flow",), min=0.001, max=5.0),
    Param("propeller.x_m", "double_array", [_PROP_X, _PROP_X], "m", "disc centre x in the hull frame (port, starboard)",
          _T1 + ": -3733.4 mm from the datum", ("flow", "vehicle"), min=-50.0, max=50.0, length=2),
    Param("propeller.z_m", "double_array", [_PROP_Z, _PROP_Z], "m", "disc centre z in the hull frame (port, starboard)",
          _T1 + ": -450 mm from the datum, which is 73.6 mm above the hull CG", ("flow", "vehicle"),
          min=-50.0, max=50.0, length=2),
    Param("propeller.rotation", "string_array", ["left", "right"], "-",
          "hand of each propeller (port, starboard): right turns clockwise seen from astern, about the hull's +x axis",
          "not in the paper: outward-turning twin screws, the usual twin-screw arrangement, whose shaft-torque "
          "reactions on the hull cancel; two of one hand roll the hull by their summed torque", ("flow",),
          choices=("left", "right"), length=2),
    Param("propeller.reynolds_correction", "bool", True, "-",
          "add the B-series Reynolds-number correction for the blade Reynolds number at 0.75 R",
          "the full-scale Rn at 0.75 R is 3.8e6 at 2000 rpm (chord 0.163 m), above the polynomials' 2e6; "
          "the correction is evaluated once at the rated rpm and zero advance speed (V_A changes Rn by < 0.5 %)",
          ("flow",)),
    # ---------------------------------------------------------------- hull (prismatic side profile)
    Param("hull.length_m", "double", 7.8, "m", "overall hull length, transom to bow face",
          "not in the paper: the transom 4.0 m aft of the CG puts the propellers (x = -3.73 m) under a raked stern "
          "overhang, the bow 3.8 m ahead is 0.73 m ahead of the front wheels' front (x = 2.4 m, R_w 0.672 m); "
          "trims 0.8 deg bow up",
          ("flow",), min=0.5, max=50.0),
    Param("hull.beam_m", "double", 3.0, "m", "hull beam B: the 2-D solver's span (forces per unit span x B)",
          "not in the paper: about the width of a 30 t 8x8 (track 2.7 m, wheels in flooded wells); with the Table 1 "
          "CG 1.70 m above the ground it is what keeps the transverse GM positive (0.15 m; 2.8 m gives 0.07 m)",
          ("flow",), min=0.1, max=20.0),
    Param("hull.depth_m", "double", 2.1, "m", "hull depth, keel to deck",
          "not in the paper: typical 8x8 hull height; leaves 0.79 m freeboard at the 1.31 m Archimedes draft",
          ("flow",), min=0.1, max=20.0),
    Param("hull.keel_z_m", "double", -1.10, "m", "z of the flat bottom in the hull frame",
          "not in the paper: 0.07 m below the axle axis (0.60 m ground clearance at rest on land); a lower keel "
          "lowers the centre of buoyancy and the transverse GM (-1.2 m gives 0.06 m)", ("flow",),
          min=-20.0, max=0.0),
    Param("hull.stern_x_m", "double", -4.0, "m", "x of the transom in the hull frame",
          "not in the paper: 0.27 m aft of the propeller discs so that they sit under the stern overhang with the "
          "raked stern plate 0.13 m above the blade tips", ("flow",), min=-50.0, max=0.0),
    Param("hull.bow_rake_deg", "double", 38.0, "deg", "bow plate angle above the horizontal",
          "not in the paper: a long, shallow bow plate of amphibious hulls (planing-like lift, climbs onto a ramp); "
          "it rises 1.02 m, to a knuckle 0.24 m under the waterline with the vertical bow face above", ("flow",),
          min=1.0, max=89.0),
    Param("hull.bow_rake_length_m", "double", 1.3, "m", "horizontal length of the bow plate",
          "not in the paper: from just ahead of the front wheels (x = 2.50 m) to the bow face", ("flow",),
          min=0.01, max=50.0),
    Param("hull.stern_rake_deg", "double", 40.0, "deg", "stern plate angle above the horizontal",
          "not in the paper: steep enough to clear the propeller discs (blade tips 0.13 m below the plate)",
          ("flow",), min=1.0, max=89.0),
    Param("hull.stern_rake_length_m", "double", 1.6, "m", "horizontal length of the stern plate",
          "not in the paper: from behind the rear wheels (x = -2.40 m) to the transom, rising 1.34 m to the "
          "waterline", ("flow",), min=0.01, max=50.0),
    Param("hull.wheel_width_m", "double", 0.40, "m", "tyre section width b: a wheel displaces pi R_w^2 b",
          "not in the paper: a 1.34 m tyre of section height 0.336 m (Table 1) is about 16 in (0.40 m) wide; 8 wheels "
          "displace 4.54 m^3, 15 % of the 30 m^3 the vehicle needs", ("flow", "vehicle"), min=0.01, max=5.0),

    # ======================================================================== coupling (flow node)
    # Block owned by the flow node's coupling of the water to the bodies (egress_flow.coupling).
    Param("flow.enabled", "bool", False, "-", "water on: the flow solver runs around the vehicle",
          "off unless a scenario turns it on, so dry runs (and the drop test) need no flow solver", ("flow", "vehicle")),
    Param("flow.domain.x0_m", "double", -30.0, "m", "world x of the flow domain's aft boundary",
          "the default 40 m domain then spans 30 m of open water before the ramp foot at x = 0 and 10 m after it",
          ("flow",), min=-1e4, max=1e4),
    Param("flow.domain.z0_m", "double", -5.0, "m", "world z of the flow domain's bottom",
          "with the 5 m default water depth the still water line is world z = 0", ("flow",), min=-1e4, max=1e4),
    Param("flow.wheel.drag_coefficient", "double", 1.0, "-", "drag coefficient of a wheel on its frontal area 2 R_w b",
          "a tyre broadside to the flow is a short cylinder: Hoerner's Fluid-Dynamic Drag gives 0.6-1.2 for "
          "length/diameter 0.3-1; 1.0 is the middle", ("flow",), min=0.0, max=5.0),
    Param("flow.window_steps", "integer", 1, "-",
          "coupling steps per flow advance (the flow window; its hull load and thrust are held over it)",
          "1: the flow advances within every coupling step (the egress paper's coupling, section 4.5); 10 swims "
          "2.4x faster on the default grid with the 5 mph swim's speed 3 % lower and thrust 7 % higher "
          "(docs/flow.md, 'Flow window')",
          ("flow",), min=1, max=1000),
    Param("flow.added_mass_every_steps", "integer", 4, "-",
          "most coupling steps between two measurements of the hull's added-mass operator from the flow's "
          "projection (at the next flow-window start); it is also measured at every flow advance whose projection "
          "factorises its own matrix anyway (its lagged preconditioner went stale)",
          "4: the operator changes fastest where a hull closes on a wall or leaves the water, by large factors "
          "over a cell of travel; 4 steps (8 ms) are at most 3 cm of travel at the egress's 4 m/s, an eighth of a "
          "default cell, and the projection refactorises every 2-3 steps on the wet egress anyway, so the "
          "operator is measured every 2.7 steps on average. A measurement on a step that factorises costs only "
          "its three solves; a due one forces a factorisation. On the 25 deg egress 4 and 10 give the phases of "
          "measuring every step (1) to the millisecond and the extent within 1 mm, and the run takes 92 s in one "
          "process (docs/flow.md, 'How often')", ("flow",),
          min=1, max=100000),
    Param("flow.telemetry_every_steps", "integer", 50, "-",
          "coupling steps between two flow-telemetry messages (free surface; water fraction and velocity at cell "
          "centres)",
          "10 Hz at the 2 ms step: a vehicle at 5 mph moves 0.22 m (under one 0.25 m cell) between messages, so "
          "the figures of 'egress report' find a message within 0.05 s of any time asked for", ("flow",),
          min=1, max=100000),
    Param("flow.telemetry_downsample", "integer", 1, "-", "cells per side averaged into one telemetry pixel",
          "1: the flow figures of 'egress report' show the solver's own 0.25 m cells; averaging 2 x 2 cells merges "
          "the 0.45 m propeller disc's jet into one pixel and lowered the peak flow speed drawn for the swim onto "
          "the 25 deg ramp from 4.8 to 4.0 m/s. The three fields of the default grid then add 1.2 MB per simulated "
          "second to the bag, half as much as the lockstep topics", ("flow",), min=1, max=64),
]

# ============================================================================ divergence (flow node)
# The checks that fail a run which has blown up (egress_flow.divergence; docs/architecture.md), and the
# vehicle node's check for a body inside the substrate (egress_vehicle.penetration). Measured
# on the shipped scenarios with the detector's own quantities: the dry ramps, drop_test, swim_5mph and
# swim_to_ramp_25deg (to 9 s, and with the ramp-climb outcome to 14 s); W: the vehicle's weight.
PARAMS += [
    Param("divergence.flip_steps", "integer", 5, "-",
          "consecutive steps at which one load component flips its sign and grows before the run fails",
          "above the floor the shipped scenarios never flip with growth more than 2 steps in a row (dry ramps 1, "
          "drop test 0, swims 2, also as the hull's flow force rings at 7.7 W on reaching the ramp plate); the "
          "floating Table 1 hull without its added-mass correction grows 2.4x (m_a/m) per flip and fails at its "
          "5th, 10 steps in", ("flow",), min=2, max=1000),
    Param("divergence.flip_growth", "double", 1.1, "-",
          "least growth of a load component's magnitude at each of those sign flips",
          "a load alternating in sign at every step without decaying is no physical load (the vehicles' fastest "
          "modes are below 30 Hz against the 250 Hz a 2 ms step resolves); a late-coupled added mass grows by "
          "m_a/m per step (2.4 for the floating Table 1 hull), 1.1 also catches much milder instabilities",
          ("flow",), min=1.0, max=100.0),
    Param("divergence.flip_floor", "double", 1e-3, "-",
          "least magnitude of a flipping load component, as a fraction of the vehicle's weight (times the lever "
          "arm for a torque)", "0.3 kN for the 30 t vehicle: round-off about zero alternates and grows by chance "
          "(the powertrain torque's x component made runs of 4 such flips in swim_5mph)", ("flow",),
          min=0.0, max=100.0),
    Param("divergence.speed_factor", "double", 2.0, "-",
          "a body faster than this times the scenario's speed scale (initial speed + fall over its height + "
          "propulsion's top speed) fails the run",
          "the scale bounds the hull's speed term by term; 2 covers a wheel swinging about the hull (travel rate, "
          "rotation); the shipped scenarios reach at most 0.14 of the scale (a wheel on the 35 deg ramp)",
          ("flow",), min=1.0, max=1000.0),
    Param("divergence.load_factor", "double", 100.0, "-",
          "a load above this times the vehicle's weight (a torque: times its lever arm) fails the run, from the "
          "run's second step on",
          "13 times the largest load of the shipped scenarios (7.7 W: the flow on the hull of swim_to_ramp_25deg "
          "as it reaches the ramp plate; 1.3 W: a drop-test tyre at touchdown); an impact on the stiffest spring "
          "of the models, v sqrt(k m) (two 5 MN/m bump stops under the 30 t vehicle: 1.9 W per m/s), reaches it "
          "at 54 m/s. Step 0 is exempt: still water meets a hull's initial speed as an impulse m_a v_0 / dt "
          "(14 W in swim_to_ramp_25deg), the larger the shorter the step", ("flow",), min=1.0, max=1e6),
    Param("divergence.energy_growth", "double", 0.5, "-",
          "in a run without an energy source (no water, no drive torque, no propeller), the bodies' kinetic and "
          "gravitational energy may grow above its value after step 0 by at most this times the vehicle's weight "
          "times its wheel radius before the run fails",
          "only the springs and tyres can give energy back there, at most what they held at the start: ½ W δ for a "
          "vehicle at rest on deflections δ of a few cm, a tenth of W R_w, none for the drop test, which starts "
          "unloaded (measured: its energy never rises above the value after step 0 by more than round-off, 5e-12 J of "
          "a 736 J bound); a blow-up grows without bound. Every other shipped scenario has a source",
          ("flow",), min=1e-3, max=1e3),
    Param("divergence.tire_deflection_ratio", "double", 1.0, "-",
          "a tyre deflected by more than this times the wheel radius, or the hull's CG below the substrate's "
          "surface, fails the run (a body inside the substrate; at the start, egress run refuses the scenario)",
          "at one radius the wheel centre reaches the surface and no tyre is left; the shipped scenarios reach 0.68 "
          "(a wheel pressed into the dry 35 deg ramp's foot, 1.36 times the Wong tyre's section height, so that is "
          "no bound), 0.48 (dry 25 deg), 0.31 (dry 25 deg, half torque), 0.19 (the wet 25 deg egress) and 0.15 "
          "(drop test)", ("vehicle",), min=0.01, max=100.0),
]
