# The ride paper's 400 kg vehicle (its Table 1, the linear ride model, the wheel layout of
# drop_test.yaml) at a constant 70 km/h over a single bump across the road (both tracks): the
# schema's default 12 ft (3.7 m) residential speed hump, 75 mm high, as a raised cosine. At 70 km/h
# the wheels cross it in 0.19 s; the body is left pitching and heaving, decaying over the following
# seconds (the ride paper's Figs. 7-8 show pitch and roll decaying after 7 s). The wheels roll freely
# (no powertrain). It starts at rest in its static equilibrium on one second of flat road. The `ride` outcome reports the
# peak heave, roll and pitch, the CG's vertical acceleration and each tyre's load swing; the bag holds
# the whole response and `egress report` draws the heave, pitch and roll time histories.
/**:
  ros__parameters:
    outcome:
      kind: ride
    run:
      duration_s: 6.0                          # 1.0 s of flat, the bump, 4.8 s of decay
    vehicle:
      model: linear
      hull_mass_kg: 400.0                      # ride paper Table 1: sprung mass
      hull_inertia_kgm2: [200.0, 1100.0, 1100.0]  # ride paper Table 1: roll, pitch, yaw
      wheel_mass_kg: 25.0                      # assumed as in drop_test.yaml
      wheel_inertia_kgm2: [0.6, 1.1, 0.6]
      wheel_spin_inertia_kgm2: 1.1
      wheel_radius_m: 0.3
      wheel_x_m: [0.7, 0.7, -0.9, -0.9]
      wheel_y_m: [0.6, -0.6, 0.6, -0.6]        # ride paper Table 1: track 1.2 m
      wheel_z_m: [-0.35, -0.35, -0.35, -0.35]
    init:
      # At rest in the static equilibrium (solved before the run), as in ride_bounce_sweep.yaml.
      static: true
      hull_position_m: [0.0, 0.0, 0.59187]     # x and y kept; z solved
      speed_mps: 19.444444                     # 70 km/h
    substrate:
      angle_deg: 0.0                           # flat ground under the road
      road:
        kind: bump
        tracks: both
        start_x_m: 20.0                        # the front wheels (x = 0.7 m) meet it after 1.0 s
        bump_length_m: 3.7
        bump_height_m: 0.075
