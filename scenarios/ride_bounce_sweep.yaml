# The ride paper's 400 kg vehicle (its Table 1, the linear ride model, the wheel layout of
# drop_test.yaml) at a constant 70 km/h over a bounce sine sweep: both wheel tracks in phase, the
# excitation frequency at that speed rising linearly from 0.5 Hz to 20 Hz (through body bounce and
# pitch, 1-2 Hz, and wheel hop, about 13 Hz) over 200 m (10.3 s), 3 mm amplitude, faded in and out
# over 5 m. The wheels roll freely (no powertrain): nothing but the road's slope changes the speed.
# One second of flat road first lets the start settle. The `ride`
# outcome reports the peak heave, roll and pitch, the CG's vertical acceleration and each tyre's load
# swing; the bag holds the whole response.
/**:
  ros__parameters:
    outcome:
      kind: ride
    run:
      duration_s: 11.8                         # 1.0 s of flat, the 10.3 s sweep, the rear wheels off it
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
      # At the static equilibrium's height and pitch (wheel loads 1349 N front, 1104 N rear: tyres 8.2 mm
      # and springs 49 mm deflected on average; one init.suspension_travel_m for all four cannot start
      # the front springs at their 55 mm and the rear at their 43 mm), so the start settles within the
      # flat second: 2.3 mrad of pitch at 0.3 s, a few tenths of a mrad at 1 s.
      hull_position_m: [0.0, 0.0, 0.59187]
      hull_pitch_deg: 0.5115                   # the static pitch, nose down (CG 0.1 m ahead of mid-wheelbase)
      speed_mps: 19.444444                     # 70 km/h
      suspension_travel_m: 0.049
    substrate:
      angle_deg: 0.0                           # flat ground under the road
      road:
        kind: bounce_sweep
        start_x_m: 20.0                        # the front wheels (x = 0.7 m) meet it after 1.0 s
        length_m: 200.0
        taper_m: 5.0
        amplitude_m: 0.003
        sweep_start_hz: 0.5
        sweep_end_hz: 20.0
