"""Front-wheel steering with Ackermann geometry.

The steering input is the road-wheel angle δ of the single-track (bicycle) model's front wheel, the
steering-wheel angle over the steering ratio. Each steered wheel i (ahead of the rear axle line
x = x_r, at hull-frame (x_i, y_i)) turns about the common centre on the rear axle line at
y = L / tan δ, L the wheelbase from the rear axle to the front axle at x_f (Gillespie, *Fundamentals
of Vehicle Dynamics*, 1992, ch. 6, Fig. 6.2; Rajamani, *Vehicle Dynamics and Control*, 2012, sec. 2.2)::

    tan δ_i = (x_i - x_r) tan δ / (L - y_i tan δ)

so that cot δ_outer - cot δ_inner = t / L at the front axle of track t and δ_i = δ at y_i = 0.
Wheels on the rear axle line do not steer.
"""

from __future__ import annotations

import numpy as np


def ackermann_angles(delta_rad: float, wheel_x_m: np.ndarray, wheel_y_m: np.ndarray) -> np.ndarray:
    """Each wheel's steer angle (rad, positive to the left) for the reference road-wheel angle ``delta_rad``.

    The rear axle is the wheels' smallest x, the front axle their largest; wheels at the rear axle's x get 0.
    """
    x, y = np.asarray(wheel_x_m, dtype=float), np.asarray(wheel_y_m, dtype=float)
    x_r = float(np.min(x))
    length = float(np.max(x)) - x_r
    tan_d = np.tan(delta_rad)
    return np.where(x > x_r, np.arctan2((x - x_r) * tan_d, length - y * tan_d), 0.0)
