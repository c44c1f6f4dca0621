# The critical ramp angle of the egress out of the water at full and half powertrain torque: at each scale,
# the ramp angle where `climbed` flips, by bisection to 0.5 deg between 20 and 35 deg (2 + 5 runs a scale,
# 14 in all). Each point is a whole wet egress on the default grid, 5-12 min of wall time on two cores.
# Not below 20 deg: the slope to the inflection point 4.5 m up grows as the angle falls, and at 15 deg
# (16.8 m) the hull leaves the scenario's 45 m flow domain before its rear wheels reach the top.
# `egress report` on the sweep directory draws the map.
scenario: ../scenarios/egress_25deg.yaml
set:
  run.duration_s: 30.0          # as the scenario: contact at about 7 s, room for a slow climb or a stall
processes: one                  # each point as `egress run --in-process`: the same bag, less start-up
grid:
  powertrain.torque_scale: [0.5, 1.0]
bisect:
  parameter: substrate.angle_deg
  low: 20.0
  high: 35.0
  tolerance: 0.5
  field: climbed
