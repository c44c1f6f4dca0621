# The ride paper's 400 kg vehicle (its Table 1, the linear ride model, the wheel layout of
# ride_bounce_sweep.yaml) at 70 km/h on flat ground: a step of the steering wheel to 3 deg (0.2 deg
# at the road wheels, steering ratio 15) at 1.5 s, once the start has settled, within 0.1 s, held
# (ISO 7401's step steer), the speed controller holding 70 km/h. Lateral acceleration settles at
# 0.08 g, low enough for the linear single-track model: the outcome's steady yaw-rate gain and
# understeer gradient over the last second against its closed forms (docs/ride.md, "Handling").
/**:
  ros__parameters:
    run:
      duration_s: 5.0                          # the yaw rate settles within 2.5 s of the step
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
      driver: step
      step_angle_deg: 3.0
      step_start_s: 1.5
      step_rise_s: 0.1
    outcome:
      kind: handling
      average_s: 1.0
