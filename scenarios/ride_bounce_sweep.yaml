# The ride paper's 400 kg vehicle (its Table 1, the linear ride model, the wheel layout of
# drop_test.yaml) at a constant 70 km/h over a bounce sine sweep: both wheel tracks in phase, the
# excitation frequency at that speed rising linearly from 0.5 Hz to 20 Hz (through body bounce and
# pitch, 1-2 Hz, and wheel hop, about 13 Hz) over 200 m (10.3 s), 3 mm amplitude, faded in and out
# over 5 m. The wheels roll freely (no powertrain): nothing but the road's slope changes the speed.
# It starts at rest in its static equilibrium on one second of flat road. The `ride`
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
      # At rest in the static equilibrium (solved before the run): CG 0.5919 m above the ground, pitched
      # 0.511 deg nose down (the CG 0.1 m ahead of mid-wheelbase), front springs 55.3 mm and rear 42.7 mm
      # deflected, tyre loads 1352 N front and 1100 N rear; the flat road before the sweep is at rest.
      static: true
      hull_position_m: [0.0, 0.0, 0.59187]     # x and y kept; z solved
      speed_mps: 19.444444                     # 70 km/h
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
