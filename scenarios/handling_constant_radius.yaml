# The ride paper's 400 kg vehicle (its Table 1, the linear ride model, the wheel layout of
# ride_bounce_sweep.yaml) on a constant-radius turn: the path-following driver on a 300 m left-hand
# circle from the start at 70 km/h (0.13 g), the speed controller holding the speed. The outcome's
# steady state over the last 2 s gives the yaw-rate gain and the understeer gradient
# (δ - L/R) / a_y (SAE J266's constant-radius method at one speed). The vehicle is nearly neutral
# (0.056 deg/g), so the understeer term is 2 % of the steer angle: a radius this large keeps the
# Ackermann and track terms, of order (track / 2R)^2, far below it (docs/ride.md, "Handling").
/**:
  ros__parameters:
    run:
      duration_s: 12.0                         # the pursuit settles on the circle within 8 s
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
      hull_position_m: [0.0, 0.0, 0.5928]      # near the static equilibrium (ride_bounce_sweep.yaml)
      hull_pitch_deg: 0.0
      speed_mps: 19.444444                     # 70 km/h
      suspension_travel_m: 0.049
    substrate:
      angle_deg: 0.0                           # flat ground
    handling:
      enabled: true
      driver: circle
      circle_radius_m: 300.0
    outcome:
      kind: handling
      average_s: 2.0
