# Egress paper section 5.1 with the water on: the baseline egress (egress_25deg.yaml, whose comments
# give the reasoning of every value repeated here) with the ramp raised to 35 deg, "all other
# characteristics remaining the same". summary.json's outcome: ramp_climb, as there.
#
# Free surface relative to the inflection point: the same as the baseline, the inflection point 1.0 m
# above the still water line and the foot 3.5 m below it (rise 4.5 m). Keeping the baseline's 10.65 m
# plate instead would put the foot 1.0 - 10.65 sin 35 deg = -5.11 m deep, below the 5 m deep bottom;
# the 35 deg slope is 7.85 m long (6.43 m in x), still longer than the 4.8 m wheelbase, so the whole
# vehicle can stand on it.
# Propellers: the section 4.5 control, as the baseline.
/**:
  ros__parameters:
    run:
      duration_s: 30.0               # as the baseline (decided at 21.1 s, docs/egress.md)
    outcome:
      kind: ramp_climb
    vehicle:
      model: wong
    flow:
      enabled: true
      domain:
        x0_m: -25.0
        length: 45.0                 # to x = +20 m, as the baseline (the 35 deg top begins at 6.43 m)
        height: 13.0                 # 8 m of air, as the baseline
      grid:
        cells_x: 180                 # 0.25 m cells
        cells_z: 52
    substrate:
      angle_deg: 35.0                # egress paper section 5.1
      foot_x_m: 0.0
      foot_z_m: -3.5
      height_m: 4.5                  # inflection point at z = +1.0 m, 6.43 m past the foot
      ground_before_foot: false
    init:
      hull_position_m: [-12.0, 0.0, -0.209]
      hull_pitch_deg: -0.78
      speed_mps: 2.2352                        # egress paper Table 1: initial speed 5 mph
      suspension_travel_m: 0.0
