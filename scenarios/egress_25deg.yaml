# Egress paper section 5, baseline, with the water on: the Table 1 vehicle swims at 5 mph (Table 1's
# initial speed) towards a ship's 25 deg ramp that lies partly under water (a plate with water under
# it, section 2.1), its wheels come to bear on the ramp, and it climbs out of the water. summary.json's
# outcome (ramp_climb) gives the phase times (first wheel contact, propellers off, all wheels on the
# ramp, front wheels past the inflection point, the paper's criterion, all wheels past it, out of the
# water), the greatest extent and the speed there, and whether it climbed.
#
# Free surface relative to the inflection point (section 2.2 specifies it that way, Table 1 leaves the
# value blank): the inflection point 1.0 m above the still water line, the ramp foot 3.5 m below it.
# * 1.0 m up: on the top the tyres stand 1 m above the water, so a climbed vehicle is out of the water
#   with its wheels and hull (the egress is "out of the water"), and the last stretch of the slope, where
#   the rear axle climbs with the front axle already on the top, is dry.
# * 3.5 m down: deeper than the swimming vehicle reaches (tyre bottoms 2.03-2.09 m deep at the free-floating
#   equilibrium, wheels at full rebound), so the tyres meet the slope, not the plate's lower edge, and
#   the vehicle is still afloat when they first bear; 1.5 m of water stays under the foot.
# Propellers: the section 4.5 control (egress paper, errata V13): afloat they hold the 5 mph water
# objective; once a tyre bears they run below the 8 mph substrate objective while their discs are
# under water, so they push until the stern lifts them out (propellers_off_at_s).
/**:
  ros__parameters:
    run:
      duration_s: 30.0               # contact at about 7 s; the rear axle then has 11.5 m to the inflection
                                     # point: 30 s leaves room for a climb at 1 m/s or a stall and slide back
                                     # (decided at 15.0 s, docs/egress.md)
    outcome:
      kind: ramp_climb
    vehicle:
      model: wong
    flow:
      enabled: true
      domain:
        x0_m: -25.0                  # 25 m of open water before the ramp foot (13 m behind the vehicle's CG)
        length: 45.0                 # to x = +20 m: the bow face (3.8 m ahead of the CG) stays inside when
                                     # the rear axle reaches the inflection point (CG at 12.05 m, bow 15.85 m)
        height: 13.0                 # 5 m of water and 8 m of air: pitched 26-29 deg on the slope, the deck's
                                     # bow corner reaches 5.2 m, and a hull within two cells of a lower lid
                                     # walls off the air aft of it (the flow refuses that, docs/flow.md)
      grid:
        cells_x: 180                 # 0.25 m cells, as the default grid
        cells_z: 52
    substrate:
      angle_deg: 25.0                # egress paper baseline
      foot_x_m: 0.0
      foot_z_m: -3.5                 # 3.5 m below the still water line, 1.5 m above the 5 m deep bottom
      height_m: 4.5                  # inflection point at z = +1.0 m (9.65 m past the foot), slope 10.65 m long
      ground_before_foot: false      # open water before the ramp
    init:
      hull_position_m: [-12.0, 0.0, -0.209]   # afloat at its free-floating equilibrium (docs/hydrostatics.md)
      hull_pitch_deg: -0.78
      speed_mps: 2.2352                        # egress paper Table 1: initial speed 5 mph
      suspension_travel_m: 0.0                 # afloat the wheels hang at full rebound
