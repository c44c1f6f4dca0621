"""The ride response of a recorded road run: the body's heave, pitch and roll and the wheels' hop against
the road under each wheel, their transmissibility and the natural frequencies of the modes they show.

* Transmissibility from the road under the front wheels r_f(t) to a response y(t) over a record that
  starts and ends at rest is ``H(f) = Y(f) / R_f(f)``, the ratio of their Fourier transforms: the H1
  estimator ``S_ry / S_rr`` (Bendat & Piersol, *Random Data*, 4th ed., 2010, sec. 6.1.4) with the whole
  record as its single segment, exact for a linear system whatever the input's spectrum (a swept sine
  here), where the input has energy. The transforms are evaluated at the requested frequencies as sums
  over the samples (``scipy.integrate.trapezoid`` of ``x(t) e^{-2πift}``), no window: the record's ends
  are at rest.
* Natural frequencies from the measured state: over one step h the recorded coordinates q and rates q̇
  of a linear system obey ``x_{k+1} = A_d x_k + B_0 u_k + B_1 u_{k+1} + b`` (u the measured inputs: the
  road heights, and for a vehicle on its own momentum its forward speed, whose change over a step is the
  deceleration that the road's second-order drag gives and that pitches the body; b gravity's share); a
  least-squares fit of (A_d, B_0, B_1, b) to the record (each regressor scaled to
  unit RMS) gives the continuous eigenvalues ``λ = log(μ(A_d)) / h`` (Ljung, *System Identification*,
  2nd ed., 1999, sec. 7.3, with the full state measured). A bounce sweep moves only the left-right
  symmetric coordinates (heave, pitch, each axle's mean hop), a roll sweep only the antisymmetric ones
  (roll, each axle's half-difference), so each identifies its half of the seven modes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy.integrate
import scipy.optimize

from egress_msgs_py.frames import quat_to_matrix, roll_pitch_yaw
from egress_msgs_py.ramp_profile import RampProfile

from .run_data import body_states, run_params


@dataclass(frozen=True)
class RideRecord:
    """A road run's ride coordinates at every step (about the values at the first sample).

    Attributes:
        t: s, (n,).
        q: heave z (m), pitch θ (rad, nose down), roll φ (rad), then each wheel centre's height (m), (n, 3 + wheels).
        qdot: their rates (the hull's angular velocity in the hull frame for θ̇, φ̇), (n, 3 + wheels).
        road: height of the road under each wheel centre above the flat ground, m, (n, wheels).
        wheel_x, wheel_y: the wheels' positions in the hull frame (from the parameters), m.
        speed: the hull's forward speed, m/s, (n,).
        params: the run's parameters.
    """

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    road: np.ndarray
    wheel_x: np.ndarray
    wheel_y: np.ndarray
    speed: np.ndarray
    params: dict[str, Any]

    @classmethod
    def from_run(cls, run_dir: str | Path) -> RideRecord:
        """The record of a run directory (its body states and parameters).

        Raises:
            BagError: the run cannot be read (:func:`~egress_supervisor.run_data.body_states`).
        """
        run_dir = Path(run_dir)
        params = run_params(run_dir)
        states = body_states(run_dir)
        rot = np.array([quat_to_matrix(s.hull_quaternion) for s in states])
        omega = np.einsum("nji,nj->ni", rot, np.array([s.hull_angular_velocity for s in states]))
        wheels = np.array([s.wheel_position for s in states])
        roll, pitch, _ = roll_pitch_yaw(np.array([s.hull_quaternion for s in states])).T
        q = np.column_stack([[s.hull_position[2] for s in states], pitch, roll, wheels[:, :, 2]])
        qdot = np.column_stack([[s.hull_velocity[2] for s in states], omega[:, 1], omega[:, 0],
                                np.array([s.wheel_velocity[:, 2] for s in states])])
        ground = RampProfile.from_params(params)
        road = ground.surface_z(wheels[:, :, 0], wheels[:, :, 1]) - ground.foot_z
        return cls(t=np.array([s.stamp_ns for s in states]) * 1e-9, q=q - q[0], qdot=qdot, road=road,
                   wheel_x=np.asarray(params["vehicle.wheel_x_m"], dtype=float),
                   wheel_y=np.asarray(params["vehicle.wheel_y_m"], dtype=float),
                   speed=np.array([s.hull_velocity[0] for s in states]), params=params)

    @property
    def front(self) -> np.ndarray:
        """Indices of the frontmost wheels."""
        return np.flatnonzero(self.wheel_x == self.wheel_x.max())

    def axle_coordinates(self, anti_phase: bool) -> tuple[list[str], np.ndarray, np.ndarray, np.ndarray]:
        """Names, coordinates, rates and road inputs of one half of the ride: heave, pitch and each axle's
        mean wheel height and mean road (``anti_phase`` False), or roll and each axle's left-minus-right half
        difference of them (True); axles front to back."""
        cols, inputs = ([2], []) if anti_phase else ([0, 1], [])
        names = ["roll"] if anti_phase else ["heave", "pitch"]
        for ax in sorted(set(self.wheel_x.tolist()), reverse=True):
            on = np.flatnonzero(self.wheel_x == ax)
            left, right = on[np.argmax(self.wheel_y[on])], on[np.argmin(self.wheel_y[on])]
            w = np.zeros(self.q.shape[1])
            w[3 + left], w[3 + right] = 0.5, (-0.5 if anti_phase else 0.5)
            inputs.append(w[3:])
            cols.append(w)
            names.append(f"{'front' if ax == self.wheel_x.max() else 'rear'} {'tramp' if anti_phase else 'hop'}")
        select = np.column_stack([np.eye(self.q.shape[1])[:, c] if isinstance(c, int) else c for c in cols])
        return names, self.q @ select, self.qdot @ select, self.road @ np.column_stack(inputs)


def transmissibility(t: np.ndarray, road: np.ndarray, response: np.ndarray, f_hz: np.ndarray) -> np.ndarray:
    """``Y(f) / R(f)`` of a response to a road input over a record at rest at both ends (module docstring)."""
    kernel = np.exp(-2j * np.pi * np.outer(f_hz, t))
    return (scipy.integrate.trapezoid(kernel * response, t, axis=1)
            / scipy.integrate.trapezoid(kernel * road, t, axis=1))


def identified_frequencies(t: np.ndarray, q: np.ndarray, qdot: np.ndarray, inputs: np.ndarray,
                           names: list[str], weights: np.ndarray) -> dict[str, tuple[float, float]]:
    """Natural frequency (Hz) and damping ratio of each mode the record shows, by name (module docstring).

    ``inputs`` (samples, m) are the measured inputs u: the road heights, and any other (the forward speed).
    Each identified oscillating mode takes the name of the coordinate with the largest share of its
    ``weights``-weighted squared rate amplitude (the assignment with the largest total share); ``names``
    and ``weights`` (a mass or inertia per coordinate) follow the columns of q.

    Raises:
        ValueError: the record shows fewer oscillating modes than names (an input that does not excite them).
    """
    h = float(np.mean(np.diff(t)))
    x = np.hstack([q, qdot])
    regressors = np.hstack([x[:-1], inputs[:-1], inputs[1:], np.ones((len(t) - 1, 1))])
    scale = np.sqrt(np.mean(regressors ** 2, axis=0))
    scale[scale == 0.0] = 1.0
    coef, *_ = np.linalg.lstsq(regressors / scale, x[1:], rcond=None)
    a_d = (coef / scale[:, None])[: x.shape[1]].T
    mu, vec = np.linalg.eig(a_d)
    lam = np.log(mu.astype(complex)) / h
    oscillating = np.flatnonzero(lam.imag > 0)
    if oscillating.size < len(names):
        raise ValueError(f"the record shows {oscillating.size} oscillating modes, expected {len(names)} "
                         f"({', '.join(names)}): the road does not excite them all")
    nq = q.shape[1]
    share = np.abs(vec[nq:, oscillating].T) ** 2 * weights
    share /= share.sum(axis=1, keepdims=True)
    rows, cols = scipy.optimize.linear_sum_assignment(-share)
    return {names[c]: (abs(lam[oscillating[r]]) / (2 * np.pi), -lam[oscillating[r]].real / abs(lam[oscillating[r]]))
            for r, c in zip(rows, cols)}
