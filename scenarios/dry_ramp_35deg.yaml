# Egress paper section 5: the baseline vehicle on a dry 35 deg ramp (water off, rigid bodies only).
# Outcome: not climbed. A steady 35 deg climb would need F_T/F_N = tan 35 deg = 0.70, more than the tyres'
# peak 0.545 (Table 1 μ_p = 0.6, μ_s = 0.4), but this run ends earlier: when the rear axles meet the slope
# the vehicle hops off the ramp (pitch 50 deg bow up, all wheels off for 0.25 s), lands, stops 9 cm short
# of the inflection point and slides back; with μ_p = 1.0 it fails the same way (docs/vehicle.md, "Why
# each dry outcome happens").
# Everything not set here is the schema default (docs/parameters.md): the Table 1 vehicle with the
# core wheel layout (axles at x = +-2.4, +-0.8 m), 5 mph initial speed (Table 1), 150 mm initial stroke,
# the ramp foot at the world origin, hard ground before the foot, flow.enabled false (no water).
/**:
  ros__parameters:
    run:
      duration_s: 8.0               # decided (sliding back) at about 2.6 s
    outcome:
      kind: ramp_climb
    vehicle:
      model: wong                   # the egress paper's vehicle solver (sections 3.4-3.6)
    substrate:
      angle_deg: 35.0
      # The same 7.0986 m ramp plate as the 25 deg baseline, raised to 35 deg ("all other characteristics
      # remaining the same", section 5): H = 7.0986 sin 35 deg. With the default 3 m rise the 35 deg slope
      # would be 4.28 m long in x, shorter than the 4.8 m wheelbase, so the whole vehicle would never be on
      # the slope together; here it is 5.81 m.
      height_m: 4.0716
    init:
      # As dry_ramp_25deg.yaml: front wheel centres 1.0 m before the ramp foot, hull at the static
      # equilibrium height R_w - δ_eq + 1.0308 m = 1.63565 m (no drop at the start).
      hull_position_m: [-3.4, 0.0, 1.63565]
