# The critical ramp angle of the dry climb at three powertrain torque scales: at each scale, the ramp angle
# where `climbed` flips, by bisection to 0.5 deg between 10 and 40 deg (2 + 6 runs a scale, 24 in all,
# a few minutes on two cores). `egress report` on the sweep directory draws the map.
#
# The wet variant (the egress out of the water) is sweeps/critical_angle_wet.yaml.
scenario: ../scenarios/dry_ramp_25deg.yaml
set:
  run.duration_s: 10.0          # every climb or stall is decided well before (the slowest climbs in about 7 s)
processes: one                  # each point as `egress run --in-process`: the same bag, less start-up
grid:
  powertrain.torque_scale: [0.5, 0.75, 1.0]
bisect:
  parameter: substrate.angle_deg
  low: 10.0
  high: 40.0
  tolerance: 0.5
  field: climbed
