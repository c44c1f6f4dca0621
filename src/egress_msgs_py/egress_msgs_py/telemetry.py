"""Channel names of the telemetry and step-done payloads (``Channels``), with their units.

Per-wheel channels hold one value per wheel, in the order of ``vehicle.wheel_x_m``.
"""

from __future__ import annotations

# Vehicle telemetry (/egress/vehicle_telemetry), per wheel unless said otherwise.
NORMAL_FORCE = "wheel_normal_force_N"
TRACTIVE_FORCE = "wheel_tractive_force_N"
ROLLING_RESISTANCE = "wheel_rolling_resistance_N"
SLIP = "wheel_slip"
SPIN_RATE = "wheel_spin_rate_radps"
TIRE_DEFLECTION = "tire_deflection_m"
SUSPENSION_STROKE = "suspension_stroke_m"
IN_CONTACT = "wheel_in_contact"
POWERTRAIN_TORQUE = "powertrain_torque_Nm"  # per wheel T_P
AVAILABLE_TORQUE = "powertrain_available_torque_Nm"  # one value: T_AP, the total available powertrain torque
CRITICAL_SLIP = "wheel_critical_slip"
GROUND_PRESSURE = "tire_ground_pressure_Pa"
PATCH_MIN_DIMENSION = "tire_patch_min_dimension_m"  # b = min(l_t, b_ti)
PROP_ON = "prop_on"  # per propeller
PROP_RPM = "prop_rpm"  # per propeller
# The linear model's handling (handling.enabled): per wheel, and two single values.
STEER_ANGLE = "wheel_steer_angle_rad"  # about the hull's z, positive to the left
SLIP_ANGLE = "wheel_slip_angle_rad"  # positive when the wheel slides to its left
LATERAL_FORCE = "wheel_lateral_force_N"  # along the wheel's lateral axis in the road plane, positive to its left
STEERING_WHEEL_ANGLE = "steering_wheel_angle_rad"  # one value: the road-wheel angle times the steering ratio
DRIVE_FORCE = "drive_force_N"  # one value: the speed controller's total drive force

# Step done (/egress/step_done): statistics of the flow/6DOF step.
RIGID_ITERATIONS = "rigid_body_iterations"
FLOW_SUBSTEPS = "flow_substeps"  # flow sub-steps taken in this coupling step (0 on a flow window's held steps)
FLOW_MAX_CFL = "flow_max_cfl"  # of the last flow advance
WATER_VOLUME_DRIFT = "water_volume_drift"  # relative, against the initial water volume and the outlet's net inflow
HULL_FLOW_FORCE = "hull_flow_force_N"  # world (x, y, z): pressure and shear of the flow on the hull, 3-D
THRUST_FORCE = "thrust_force_N"  # world (x, y, z): both propellers' thrust on the hull
PROP_SHAFT_TORQUE = "prop_shaft_torque_Nm"  # per propeller: K_Q rho n^2 D^5 times the wetted fraction
HULL_ADDED_MASS = "hull_added_mass"  # (surge kg, heave kg, pitch kg m^2): the diagonal the flow advance measured

# Flow telemetry (/egress/flow_telemetry), every flow.telemetry_every_steps steps (world coordinates).
FREE_SURFACE_X = "free_surface_x_m"
FREE_SURFACE_Z = "free_surface_z_m"
# The fields are cell-centre values averaged over flow.telemetry_downsample^2 cells, row-major over
# (x, z): element i * len(FIELD_Z) + k is the pixel at (FIELD_X[i], FIELD_Z[k]).
FIELD_X = "field_x_m"  # x of the pixel centres
FIELD_Z = "field_z_m"  # z of the pixel centres
ALPHA = "alpha"  # water volume fraction, 0..1
VELOCITY_X = "velocity_x_mps"  # flow velocity u along world x
VELOCITY_Z = "velocity_z_mps"  # flow velocity w along world z
