# Egress paper section 5.2 with the water on: the baseline egress (egress_25deg.yaml, whose comments
# give the reasoning of every value repeated here) with the available powertrain torque cut in half.
# summary.json's outcome: ramp_climb, as there.
#
# Free surface relative to the inflection point: as the baseline, the inflection point 1.0 m above the
# still water line, the foot 3.5 m below it. Propellers: the section 4.5 control, as the baseline.
/**:
  ros__parameters:
    run:
      duration_s: 30.0               # as the baseline; a half-torque climb is slower to stall and roll back
                                     # (decided at 14.7 s, docs/egress.md)
    outcome:
      kind: ramp_climb
    vehicle:
      model: wong
    powertrain:
      torque_scale: 0.5              # egress paper section 5.2: half the available torque T_AP
    flow:
      enabled: true
      domain:
        x0_m: -25.0
        length: 45.0
        height: 13.0
      grid:
        cells_x: 180                 # 0.25 m cells
        cells_z: 52
    substrate:
      angle_deg: 25.0
      foot_x_m: 0.0
      foot_z_m: -3.5
      height_m: 4.5                  # inflection point at z = +1.0 m, 9.65 m past the foot
      ground_before_foot: false
    init:
      hull_position_m: [-12.0, 0.0, -0.209]
      hull_pitch_deg: -0.78
      speed_mps: 2.2352                        # egress paper Table 1: initial speed 5 mph
      suspension_travel_m: 0.0
