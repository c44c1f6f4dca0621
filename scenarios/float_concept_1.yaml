# The ride paper's water model (its Eqs. 11-12, Table 4): the 400 kg vehicle afloat on a box hull of
# its concept 1 (2 m x 0.45 m, draft L = m / (rho A) = 0.444 m, depth 0.90 m: "half submerged"),
# released from rest 3 cm above its equilibrium with the water on: the 1-DOF buoyancy time history
# (heave decaying about the Archimedes draft). The paper's g = 10 m/s^2 and fresh water of 1000 kg/m^3.
# Values the paper does not give are stated next to each below (docs/ride.md, "Float").
/**:
  ros__parameters:
    run:
      duration_s: 8.0
    outcome:
      kind: swim                               # draft and trim over the last outcome.average_s
      average_s: 4.0
    sim:
      gravity_mps2: 10.0                       # ride paper Eq. 12: g = 10 m/s^2
    vehicle:
      model: linear
      hull_mass_kg: 300.0                      # ride paper Eq. 12: m_vehicle 400 kg, less the four wheels
      hull_inertia_kgm2: [200.0, 1100.0, 1100.0]  # ride paper Table 1: roll, pitch, yaw
      wheel_mass_kg: 25.0                      # assumed as in drop_test.yaml
      wheel_inertia_kgm2: [0.6, 1.1, 0.6]
      wheel_spin_inertia_kgm2: 1.1
      wheel_radius_m: 0.3
      wheel_x_m: [0.7, 0.7, -0.9, -0.9]
      wheel_y_m: [0.6, -0.6, 0.6, -0.6]        # ride paper Table 1: track 1.2 m
      wheel_z_m: [0.65, 0.65, 0.65, 0.65]        # assumed: afloat the wheels are retracted above the waterline
                                               # (they hang 12.5 mm lower on the springs), so the hull alone
                                               # displaces the water, as Eq. 12 sizes it
    hull:
      length_m: 2.0                            # ride paper Table 4: 2 m for every concept
      stern_x_m: -1.0                          # CG amidships
      beam_m: 0.45                             # ride paper Table 4, concept 1
      depth_m: 0.9                             # twice the draft: "half submerged" (docs/hydrostatics.md)
      keel_z_m: -0.45                          # CG at mid-depth, KG = D/2: the load spread through the box
      bow_rake_deg: 80.0                       # a box: 1 cm rakes, rising 5.7 cm (the hull needs some)
      bow_rake_length_m: 0.01
      stern_rake_deg: 80.0
      stern_rake_length_m: 0.01
    flow:
      enabled: true
      water:
        density: 1000.0                        # ride paper: fresh water, 1000 kg/m^3
      water_level: 2.0                         # 2 m deep: ten drafts, the bottom far from the hull's flow
      domain:
        length: 12.0                           # 6 m of water each side of the hull
        height: 3.0                            # and 1 m of air
        x0_m: -6.0
        z0_m: -2.0                             # still water line at world z = 0
      grid:
        cells_x: 120                           # 0.1 m cells: 2 across the draft (a coarse grid: docs/ride.md)
        cells_z: 30
      damping:
        zone_aft: 2.5                          # absorb the radiated waves (0.4 of a 2 s wave) before the walls
        zone_front: 2.5
        rate: 6.0                              # twice the heave frequency, as the heave_decay case
    substrate:
      angle_deg: 0.0                           # no ground anywhere in the domain
      foot_x_m: 1000.0
      ground_before_foot: false
    init:
      hull_position_m: [0.0, 0.0, 0.03]        # 3 cm above the equilibrium (CG on the water line)
      hull_pitch_deg: 0.0
      speed_mps: 0.0
      suspension_travel_m: -0.0125             # the wheels' weight on the springs
