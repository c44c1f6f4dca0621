# The ride paper's 400 kg vehicle (its Table 1, the linear ride model, the wheel layout of
# ride_bounce_sweep.yaml) through the ISO 3888-1 double lane change at 70 km/h, as in the paper's
# handling test: the course for a 1.5 m wide vehicle from x = 50 m, the path-following driver
# (pure pursuit from a predicted position, preview 0.4 s, prediction 0.3 s) on the course's centre line,
# the speed controller holding 70 km/h. The outcome reports the peak yaw, yaw rate, lateral
# acceleration, roll, pitch and tyre forces, the path deviation, the cones struck and whether the
# vehicle stayed in its lanes (docs/ride.md, "Handling").
/**:
  ros__parameters:
    run:
      duration_s: 10.0                         # the outcome is decided once the vehicle has left the course (8.3 s);
      stop_on_outcome: false                   # the run goes on to show it settle after the exit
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
      driver: course
      vehicle_width_m: 1.5                     # the lanes: 1.9, 2.05 and 2.2 m wide
      course_start_x_m: 50.0
    outcome:
      kind: handling
