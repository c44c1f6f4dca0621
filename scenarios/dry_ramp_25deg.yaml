# Egress paper section 5, baseline: the Table 1 vehicle drives up a dry 25 deg ramp (water off, rigid
# bodies only). Expected from the physics: climbed (the tyres give F_T/F_N up to 0.545 > tan 25 deg =
# 0.47, and the full tractive-effort curve stays above m g sin 25 deg up to 3 m/s; the climb runs
# torque-limited at slip 0.01-0.05, docs/vehicle.md).
# Everything not set here is the schema default (docs/parameters.md): the Table 1 vehicle with the
# core wheel layout (axles at x = +-2.4, +-0.8 m), 5 mph initial speed (Table 1), 150 mm initial stroke,
# the 25 deg ramp foot at the world origin rising 3 m (slope 7.10 m long), hard ground before the foot,
# flow.enabled false (no water).
/**:
  ros__parameters:
    run:
      duration_s: 8.0               # decided at about 3.3 s; 8 s leaves room for a stall and roll-back
    outcome:
      kind: ramp_climb
    vehicle:
      model: wong                   # the egress paper's vehicle solver (sections 3.4-3.6)
    substrate:
      angle_deg: 25.0               # = the default, stated because it is what this scenario is about
    init:
      # Hull CG 3.4 m before the ramp foot: front wheel centres 1.0 m before it, so the front tyres meet
      # the slope after about 0.3 s of flat ground (they touch it from 0.29 m before the foot), once the
      # tyre and wheel-hop transients of the start are gone; a short approach keeps the speed at the
      # foot near the paper's 5 mph start. Height: the static equilibrium, wheel centres at
      # R_w - δ_eq = 0.672 - 0.06715 = 0.60485 m (δ_eq = m g / (8 k_N), 0.2 h by design) and the hull
      # CG 1.0308 m above them at the 150 mm initial stroke (Table 1), so the vehicle starts without a drop.
      hull_position_m: [-3.4, 0.0, 1.63565]
