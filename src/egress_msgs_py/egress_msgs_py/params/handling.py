"""Handling parameters of the linear ride model: steering, the tyres' lateral force, the speed controller,
the driver and the manoeuvres (docs/ride.md, "Handling").

The ride paper (its Table 1) gives no tyre, steering or driver data; every default here carries its reasoning.
"""

from __future__ import annotations

from ..handling_course import OFFSET_M, SECTION_LENGTHS_M
from . import Param

V, S = "vehicle", "supervisor"
VS = (S, V)
_MF = "Bakker, Nyborg & Pacejka 1987 (SAE 870421)"

PARAMS = [
    Param("handling.enabled", "bool", False, "-",
          "linear model: steer the front wheels and give the tyres lateral and drive forces (a driver and a speed "
          "controller); false: the wheels roll freely straight ahead, as in the ride paper's ride model",
          "off: the ride and drop scenarios need no handling", VS),
    Param("handling.tire_mf_coefficients", "double_array", [1.30, -22.1, 1011.0, 1078.0, 1.82, 0.208, 0.0, -0.354, 0.707],
          "-", "lateral Magic Formula a0..a8 (F_z in kN, slip angle in degrees, force in N): C = a0, D = a1 F_z^2 + "
          "a2 F_z, BCD = a3 sin(a4 atan(a5 F_z)), E = a6 F_z^2 + a7 F_z + a8",
          f"the passenger-car tyre of {_MF}, as reproduced in public vehicle-dynamics codes (not checked against the "
          "paper). The ride paper gives no tyre (its Table 1 has only the 150 kN/m vertical rate: no size, load "
          "rating or lateral data) and no published set for a tyre of this vehicle's size is at hand; its 0.3 m "
          "wheel radius is a small car's (155/80 R13 is 0.29 m), so a car tyre's set is the nearest published one. "
          "The vehicle loads it lightly: 1.10 kN per rear and 1.35 kN per front wheel at rest, against the 2.5-4 kN "
          "of a 1000-1600 kg car, so it runs at the light end of the set's load curves, and nothing measured on a tyre "
          "of this vehicle's size checks them there. At these loads D = a1 F_z^2 + a2 F_z gives a friction "
          "coefficient of 0.98-0.99 (0.96 at 2.5 kN) and BCD a cornering stiffness of 24.6 kN/rad at the rear "
          "load and 29.5 kN/rad at the front, about 22 per radian of the load and "
          "nearly proportional to it (a5 F_z is 0.23-0.28, where sin(a4 atan(a5 F_z)) is nearly linear): so the "
          "vehicle steers nearly neutral, and its understeer gradient is this set's, not a prediction for a real "
          "tyre of this size (docs/ride.md, \"Handling\"). Camber and the set's shift terms are not modelled",
          VS, length=9),
    Param("handling.min_slip_speed_mps", "double", 1.0, "m/s",
          "floor of the wheel's forward speed in the slip angle atan(v_lat / max(|v_fwd|, this))",
          "well below the manoeuvres' speeds; keeps the slip angle finite at a standstill", (V,), min=1e-3, max=10.0),
    Param("handling.steering_ratio", "double", 15.0, "-", "steering-wheel angle over the road-wheel angle",
          "not in the ride paper: 15 is typical of small passenger cars (Gillespie 1992, ch. 8: 15-20)", VS,
          min=1.0, max=100.0),
    Param("handling.max_road_wheel_angle_deg", "double", 30.0, "deg",
          "the largest front road-wheel angle the driver can steer", "a typical steering lock", (V,),
          min=0.1, max=60.0),
    Param("handling.target_speed_mps", "double", 19.444444, "m/s", "the speed controller's set speed",
          "ride paper: its tests run at a constant 70 km/h", VS, min=0.0, max=100.0),
    Param("handling.speed_time_constant_s", "double", 1.0, "s",
          "speed loop: time constant of the proportional term for the vehicle's mass (gain m / this)",
          "holds the speed within a few tenths of a m/s through a lane change while staying slow against the "
          "yaw and roll modes (0.1-0.5 s), so the drive force does not excite them", (V,), min=1e-3, max=100.0),
    Param("handling.speed_integral_time_s", "double", 4.0, "s", "speed loop: integral time",
          "four proportional time constants: removes the steady error of a turn's drag without overshoot", (V,),
          min=1e-3, max=1000.0),
    Param("handling.driver", "string", "course", "-",
          "the steering input: 'step' (a steering-wheel step, handling.step_*), 'course' (pure pursuit of the "
          "ISO 3888-1 double lane change's centre line) or 'circle' (pure pursuit of a circle, "
          "handling.circle_radius_m)", "the ride paper's handling test is the double lane change", VS,
          choices=("step", "course", "circle")),
    Param("handling.step_angle_deg", "double", 10.0, "deg", "step steer: the steering-wheel angle (positive left)",
          "a step in the linear range at 70 km/h: 10 deg at the steering wheel (0.67 deg at the road wheels) gives "
          "a lateral acceleration a_y = V r = delta V^2 / (L + K V^2) of 2.7 m/s^2 (0.27 g), where the yaw-rate gain is "
          "within 0.2 % of the linear single-track model's but the understeer gradient 7 % below it (the lateral "
          "load transfer); handling_step_steer.yaml steps 3 deg (0.08 g) for the gradient (docs/ride.md)",
          VS, min=-720.0, max=720.0),
    Param("handling.step_start_s", "double", 1.5, "s", "step steer: when the steering wheel starts to turn",
          "after the start has settled: the ride scenarios' initial state, near the static equilibrium, pitches "
          "to its static 0.5 deg within about 1.5 s", VS, min=0.0, max=3600.0),
    Param("handling.step_rise_s", "double", 0.1, "s", "step steer: time to reach the angle (constant rate)",
          "ISO 7401 asks for the step within 0.15 s (0.2-0.5 s is usual with a robot)", VS, min=0.0, max=100.0),
    Param("handling.preview_time_s", "double", 0.4, "s",
          "pure-pursuit driver: preview distance over speed (the goal point this far ahead along the path)",
          "with handling.driver_lag_s the goal lies 0.7 s ahead, within a human driver's 0.5-1.5 s (MacAdam "
          "1981); of the pairs tried (preview 0.4-0.6 s, lag 0.25-0.35 s) only this one keeps the 70 km/h "
          "double lane change inside every lane: longer previews run wide, shorter ones overshoot (docs/ride.md)",
          (V,), min=0.01, max=10.0),
    Param("handling.driver_lag_s", "double", 0.3, "s",
          "pure-pursuit driver: the pursuit starts from the rear axle's position predicted this far ahead "
          "(speed times this, along the heading)",
          "the lateral response's lag at 70 km/h: the step steer's yaw rate reaches half its final value 0.28 s "
          "after the steering wheel starts to turn (docs/ride.md); 0 is Coulter's pure pursuit, which overshoots "
          "the lane change",
          (V,), min=0.0, max=5.0),
    Param("handling.min_preview_m", "double", 3.0, "m", "pure-pursuit driver: the shortest preview distance",
          "about two wheelbases: the pursuit stays stable at low speed", (V,), min=0.1, max=1000.0),
    Param("handling.vehicle_width_m", "double", 1.5, "m",
          "the vehicle's overall width: sets the ISO 3888-1 lane widths and the footprint that strikes cones",
          "not in the ride paper (its Fig. 1 is not legible in the text): the 1.2 m track plus a tyre width and "
          "a little body", VS, min=0.1, max=10.0),
    Param("handling.vehicle_length_m", "double", 2.2, "m",
          "the vehicle's overall length, centred on the wheelbase: the footprint that strikes cones",
          "not in the ride paper: the 1.6 m wheelbase plus a wheel radius front and rear", (S,), min=0.1, max=30.0),
    Param("handling.course_start_x_m", "double", 50.0, "m",
          f"world x of the ISO 3888-1 course's entry (its {sum(SECTION_LENGTHS_M):g} m follow)",
          "2.5 s of straight at 70 km/h before it lets the start settle", VS, min=-1e6, max=1e6),
    Param("handling.course_offset_m", "double", OFFSET_M, "m",
          "ISO 3888-1 course: lateral distance between the centre lines of its sections 1 and 3 (the lane change)",
          "the standard's 3.5 m lane offset as MathWorks' Simscape Vehicle Templates reads it; Project Chrono reads "
          "it to section 3's right-hand boundary, 3.5 + (1.2 w + 0.25) / 2 = 4.525 m here (docs/ride.md)", VS,
          min=0.0, max=100.0),
    Param("handling.circle_radius_m", "double", 40.0, "m", "constant-radius turn: the circle's radius",
          "SAE J266's constant-radius method uses 30-60 m", VS, min=1.0, max=1e4),
]
