"""The two-phase flow solver of the flow/6DOF node: one call per advance (a coupling step, or a window
of several: ``egress_flow.coupling``); its settings are :class:`~egress_flow.flow_config.FlowConfig`.

Replaces STAR-CCM+ of the egress paper (sections 2.2, 4.1) with an
incompressible two-phase Navier-Stokes solver in the vertical x-z plane:

* one-fluid VOF formulation, properties from Table 1 (:mod:`egress_flow.fluids`);
* staggered MAC grid (:mod:`egress_flow.grid`);
* per sub-step (fractional step, Chorin 1968): geometric PLIC VOF advection
  (:mod:`egress_flow.vof`); momentum predictor with the momentum carried by the
  VOF's mass fluxes (consistent transport; minmod-limited MUSCL or first-order
  upwind face values), variable-viscosity stress with
  a Smagorinsky eddy viscosity, gravity, CSF surface tension and actuator-disc
  sources (:mod:`egress_flow.momentum`, :mod:`egress_flow.turbulence`,
  :mod:`egress_flow.surface_tension`, :mod:`egress_flow.actuator_disc`);
  variable-density projection with the immersed solids' penalisation (:mod:`egress_flow.projection`,
  :mod:`egress_flow.immersed`);
* adaptive sub-steps inside each advance under the limits of
  :func:`stable_time_step` (the one CFL helper).

Boundary conditions (section 2.2, 2-D reduction): the aft (x-min), bottom and
top boundaries are the paper's zero-velocity "flat wave" velocity inlets,
which for a zero inflow velocity are no-slip zero-velocity walls; the ramp
and the bodies are no-slip walls (penalisation); the front (x-max) is a
pressure outlet with the hydrostatic pressure of the still water level
(ambient pressure 0 at the free surface), zero-gradient velocity, and inflow
of the far-field water fraction; the side (y) symmetry planes are the 2-D
assumption itself.  ``front="wall"`` closes the domain (validation tanks).

2-D span assumption: all forces, moments, volumes and discharges are per
metre of span (y).  The caller scales hull loads to 3-D by the hull beam
(and disc loads by the span it assigns each disc), i.e. it assumes the flow
is uniform across the beam; end effects at the hull sides are neglected.

Loads on bodies are time-averaged over the advance (impulse / dt) and
refer to the body reference point; see :mod:`egress_flow.immersed` for the
conventions.  The body moves during the advance with the velocity it
was given (the caller integrates it; a body light relative to the water it
moves needs the caller's implicit added-mass correction, with the matrix the
advance measured from its first projection, ``FlowStepResult.added_mass``
(:mod:`egress_flow.added_mass`; see ``validation.floating_box``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from egress_msgs_py.errors import ModelError

from .actuator_disc import DiscInput, DiscResult, disc_sources
from .added_mass import added_mass_operator
from .flow_config import FlowConfig
from .fluids import Fluids
from .grid import Grid, bilinear, face_values
from .immersed import ImmersedBody, SurfaceLoad, SurfaceSamples, ramp_polygon, signed_distance, solid_fractions
from .momentum import ghost_pad, mass_sweeps, transport, viscous
from .projection import PressureSolveError, Projection
from .surface_tension import csf_force
from .turbulence import eddy_viscosity
from .vof import VofAdvection

VISCOUS_SAFETY = 0.9
"""Fraction of the explicit viscous limit 1 / (2 nu (1/dx^2 + 1/dz^2)) a sub-step takes. At the limit
itself the shortest (checkerboard) mode of the explicit diffusion is only neutrally stable (its
amplification factor is -1), and the limit is evaluated with the largest viscosity of the previous
sub-step while the sub-step recomputes the eddy viscosity from its own velocities; 10 % below the
limit every mode decays for a viscosity up to 11 % larger than the one the limit saw."""


class FlowBlowUp(ModelError):
    """Numerical blow-up: names the step, the place (cell x, z) and the field."""

    def __init__(self, step: int, x: float, z: float, field_name: str, detail: str):
        self.step, self.x, self.z, self.field = step, x, z, field_name
        super().__init__(f"flow blow-up at step {step}, cell x = {x:.3f} m, z = {z:.3f} m, field {field_name}: {detail}")


class BodyOutsideDomain(ModelError):
    """A moving body reaches where the flow cannot carry it: past the domain's x-ends, where its surface
    load has no flow to sample, or within the load's sampling offset of the domain's top, the air's
    stand-in, where its samples leave the flow and the body walls the air above it off from the rest
    of the domain (a sealed region whose pressure then drifts without bound as the body moves). Names
    the body, the point and the limit."""

    def __init__(self, body: str, message: str):
        self.body = body
        super().__init__(f"body {body!r} {message} (domain coordinates)")

    @classmethod
    def past_end(cls, body: str, x: float, x_min: float, x_max: float) -> BodyOutsideDomain:
        return cls(body, f"reaches x = {x:.3f} m, outside the flow domain's x range [{x_min:.3f}, {x_max:.3f}] m: "
                         "lengthen the domain or end the run sooner")

    @classmethod
    def at_top(cls, body: str, z: float, clearance: float, height: float) -> BodyOutsideDomain:
        return cls(body, f"reaches z = {z:.3f} m, within its load's sampling offset ({clearance:.3f} m) of the flow "
                         f"domain's top at {height:.3f} m, which would seal the air above it off: raise "
                         "flow.domain.height or end the run sooner")


@dataclass
class FlowStepResult:
    """Result of one coupling step."""

    time: float
    loads: dict[str, SurfaceLoad]
    discs: list[DiscResult]
    substeps: int
    max_cfl: float
    water_volume: float
    volume_drift: float
    """(V - V0 - net inflow through the outlet) / V0: the conservation error of the water volume."""
    net_inflow: float
    pressure_iterations: int
    added_mass: dict[str, np.ndarray] = field(default_factory=dict)
    """Per body (when the advance was asked to measure it), the added-mass matrix (3 x 3 per unit span,
    rows (F_x, F_z, M_y), columns (u, w, q)) of the advance's first projection: the reaction to the change
    of the body's velocity since the last advance that the loads hold (:mod:`egress_flow.added_mass`)."""


def stable_time_step(
    grid: Grid, u: np.ndarray, w: np.ndarray, cfl: float, nu_max: float, fluids: Fluids, extra_speed: float = 0.0
) -> float:
    """The largest stable sub-step (s): the one CFL helper of the solver.

    Limits: advective Courant number per axis <= ``cfl`` (split VOF is bounded
    for 1/2); explicit viscous diffusion ``dt <= 1 / (2 nu (1/dx^2 + 1/dz^2))``;
    capillary waves ``dt <= sqrt((rho_w + rho_a) h^3 / (4 pi sigma))``
    (Brackbill et al. 1992, eq. 61); gravity waves of the explicitly advected
    interface ``dt <= cfl sqrt(h / g)``.

    Args:
        grid: the grid; u, w: face velocities; cfl: Courant limit; nu_max: largest kinematic viscosity;
        fluids: properties; extra_speed: a speed the velocity field does not hold yet (moving bodies).
    """
    dx, dz = grid.spacing
    h = min(dx, dz)
    umax = max(float(np.max(np.abs(u))), extra_speed)
    wmax = max(float(np.max(np.abs(w))), extra_speed)
    limits = [math.inf]
    if umax > 0:
        limits.append(cfl * dx / umax)
    if wmax > 0:
        limits.append(cfl * dz / wmax)
    if nu_max > 0:
        limits.append(VISCOUS_SAFETY / (2.0 * nu_max * (1.0 / dx**2 + 1.0 / dz**2)))
    if fluids.sigma > 0:
        limits.append(math.sqrt((fluids.rho_water + fluids.rho_air) * h**3 / (4.0 * math.pi * fluids.sigma)))
    if fluids.gravity > 0:
        limits.append(cfl * math.sqrt(h / fluids.gravity))
    return min(limits)


class FlowSolver:
    """Two-phase incompressible flow with immersed bodies and actuator discs in the x-z plane.

    Args:
        config: the settings.
        bodies: bodies present at the start (their interiors start dry; air fills the hull; the
            ramp plate, which never moves, stays filled with the still water around it).
    """

    def __init__(self, config: FlowConfig, bodies: Sequence[ImmersedBody] = ()):
        self.config = config
        self.fluids = config.fluids
        self.grid = Grid.from_extent((config.length, config.height), (config.cells_x, config.cells_z))
        g = self.grid
        self.outlet = config.front == "outlet"
        zc = g.centres(1)
        dz = g.spacing[1]
        column = np.clip((config.water_level - (zc - 0.5 * dz)) / dz, 0.0, 1.0)
        self.outlet_alpha = column if self.outlet else None
        self.p_outlet = self._hydrostatic_column(column) if self.outlet else None
        self.projection = Projection(g, outlet=self.outlet)
        self.vof = VofAdvection(g, self.outlet_alpha)
        self.u, self.w = g.zeros_faces()
        self.time = 0.0
        self.step_count = 0
        self._static: list[tuple[list[tuple[tuple[slice, slice], np.ndarray]], np.ndarray]] = []
        self.ramp_polygon: np.ndarray | None = None
        if config.ramp is not None:
            r = config.ramp
            self.ramp_polygon = ramp_polygon(r.foot_x, r.foot_z, r.angle_deg, r.height, r.thickness,
                                             config.length + 2.0 * g.spacing[0])
        self._static_phi = [np.zeros(g.face_shape(a)) for a in range(2)]
        if self.ramp_polygon is not None:
            for a, (win, phi) in enumerate(solid_fractions(g, self.ramp_polygon)):
                self._static_phi[a][win] = phi
        alpha = np.repeat(column[None, :], g.shape[0], axis=0)
        # moving bodies start dry (they displace water); the static ramp keeps the still water in
        # it, so its interior is in hydrostatic balance with the water around it
        X, Z = g.cell_coords()
        for poly in [b.world_polygon() for b in bodies]:
            d, nx, nz = signed_distance(poly, X, Z)
            h = np.abs(nx) * g.spacing[0] + np.abs(nz) * g.spacing[1]
            alpha *= 1.0 - np.clip(0.5 - d / h, 0.0, 1.0)
        self.alpha = alpha
        self._face_xz = [g.face_coords(a) for a in range(2)]
        self._damping = [self._damping_profile(self._face_xz[a][0]) for a in range(2)]
        self.p = np.repeat(self._hydrostatic_column(column)[None, :], g.shape[0], axis=0)
        self.mu_eff = self.fluids.viscosity(alpha)
        self.volume0 = self.water_volume()

    # ------------------------------------------------------------ helpers
    def _hydrostatic_column(self, column: np.ndarray) -> np.ndarray:
        """Discrete hydrostatic pressure of a cell column with water fractions ``column``, p = 0 at the water level.

        Uses the projection's face-density rule, so a still column balances gravity exactly.  The sum of
        face densities between two cell centres is the exact mass between them, so fixing the bottom
        cell at the continuous value ``rho_w g (eta - z)`` makes the whole water column exact.
        """
        g = self.grid
        dz = g.spacing[1]
        rho = self.fluids.density(column)
        rho_f = 0.5 * (rho[1:] + rho[:-1])
        p = np.zeros(g.shape[1])
        p[:-1] = np.cumsum((self.fluids.gravity * dz * rho_f)[::-1])[::-1]
        zc = g.centres(1)
        f = self.fluids
        eta = self.config.water_level
        bottom = f.rho_water * f.gravity * (eta - zc[0]) if zc[0] < eta else -f.rho_air * f.gravity * (zc[0] - eta)
        return p - p[0] + bottom

    def _damping_profile(self, x: np.ndarray) -> np.ndarray | None:
        """Wave-absorbing damping rate sigma(x) (1/s) on faces at x, or None without damping zones.

        sigma rises quadratically from 0 at the inner edge of a zone to ``damping_rate`` at the
        boundary (the relaxation-zone "numerical beach" of numerical wave tanks, e.g. Jacobsen,
        Fuhrman & Fredsoe 2012, Int. J. Numer. Meth. Fluids 70); the predictor applies it
        implicitly to the old velocity, u* = u^n / (1 + dt sigma) + dt (...), so a fluid at rest
        (hydrostatic) is not disturbed.
        """
        a, b = self.config.damping_zones
        if self.config.damping_rate == 0.0 or (a == 0.0 and b == 0.0):
            return None
        L = self.config.length
        ramp = np.zeros_like(x)
        if a > 0:
            ramp = np.maximum(ramp, np.clip((a - x) / a, 0.0, 1.0) ** 2)
        if b > 0:
            ramp = np.maximum(ramp, np.clip((x - (L - b)) / b, 0.0, 1.0) ** 2)
        return self.config.damping_rate * ramp

    def water_volume(self) -> float:
        """Water volume in the domain (m^3 per unit span)."""
        return float(np.sum(self.alpha)) * self.grid.cell_volume

    def free_surface_z(self, x: np.ndarray) -> np.ndarray:
        """Free-surface height (m) at x: top of the highest water (alpha >= 1/2) cell plus the water above it.

        Columns without water give NaN.
        """
        g = self.grid
        dz = g.spacing[1]
        wet = self.alpha >= 0.5
        nz = g.shape[1]
        top = nz - 1 - np.argmax(wet[:, ::-1], axis=1)
        has = wet.any(axis=1)
        cols = np.arange(g.shape[0])
        above = np.where(top + 1 < nz, self.alpha[cols, np.minimum(top + 1, nz - 1)], 0.0)
        eta = g.origin[1] + top * dz + (self.alpha[cols, top] + above) * dz
        eta = np.where(has, eta, np.nan)
        return np.interp(np.asarray(x, dtype=float), g.centres(0), eta)

    def velocity_at(self, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Velocity (u, w) at points (bilinear), for the wheels' local-flow models."""
        g = self.grid
        return bilinear(g, self.u, 0, x, z), bilinear(g, self.w, 1, x, z)

    def pressure_at(self, x: np.ndarray, z: np.ndarray) -> np.ndarray:
        """Pressure (Pa) at points (bilinear)."""
        return bilinear(self.grid, self.p, None, x, z)

    # ------------------------------------------------------------- solids
    def _solids(self, bodies: Sequence[ImmersedBody], poses: Sequence[tuple[float, float, float]]):
        """Face open fractions and solid fluxes of the ramp and the bodies at their poses, and each body's
        own faces (:data:`egress_flow.added_mass.BodyFaces`: where its solid fraction is the one used)."""
        g = self.grid
        phi = [p.copy() for p in self._static_phi]
        flux = [np.zeros(g.face_shape(a)) for a in range(2)]
        owned = []
        for body, pose in zip(bodies, poses):
            poly = body.world_polygon(pose)
            faces = []
            for a, (win, ph) in enumerate(solid_fractions(g, poly)):
                if ph.size == 0:
                    faces.append((win, ph))
                    continue
                X, Z = self._face_xz[a]
                ub, wb = body.point_velocity(X[win], Z[win], pose)
                vel = ub if a == 0 else wb
                cur = phi[a][win]
                take = ph > cur
                phi[a][win] = np.where(take, ph, cur)
                flux[a][win] = np.where(take, ph * vel, flux[a][win])
                faces.append((win, np.where(take, ph, 0.0)))
            owned.append(faces)
        if not bodies and self.ramp_polygon is None:
            return None, None, owned
        return [1.0 - p for p in phi], flux, owned

    # ------------------------------------------------------------ advance
    def advance(self, dt_couple: float, bodies: Sequence[ImmersedBody] = (), discs: Sequence[DiscInput] = (),
                measure_added_mass: bool = False) -> FlowStepResult:
        """Advance the flow by ``dt_couple`` (a coupling step or a flow window) with bodies moving at their given velocities.

        Returns:
            Loads per body (time-averaged over the step), disc results (of the last sub-step),
            step statistics and, with ``measure_added_mass``, each body's added-mass operator of the
            first sub-step's projection (:mod:`egress_flow.added_mass`).

        Raises:
            ValueError: bad input.
            FlowBlowUp: NaN/inf in a field, a pressure solve that does not converge, or a velocity
                needing more than ``max_substeps`` sub-steps (a CFL breach); it names the step, the
                cell (x, z) and the field.
            BodyOutsideDomain: at the start of the advance a body reaches past the domain's x range, or
                within the load's sampling offset of its top.
        """
        if not (isinstance(dt_couple, (int, float)) and math.isfinite(dt_couple) and dt_couple > 0):
            raise ValueError(f"coupling step dt = {dt_couple!r} s is not allowed: expected a finite number > 0")
        names = [b.name for b in bodies]
        if len(set(names)) != len(names):
            raise ValueError(f"body names {names!r} are not allowed: expected unique names")
        clearance = self.config.sample_offset_cells * max(self.grid.spacing)
        for b in bodies:
            xs, zs = b.world_polygon().T
            if xs.min() < 0.0 or xs.max() > self.config.length:
                raise BodyOutsideDomain.past_end(b.name, float(xs.min() if xs.min() < 0.0 else xs.max()), 0.0,
                                                 self.config.length)
            if zs.max() > self.config.height - clearance:
                raise BodyOutsideDomain.at_top(b.name, float(zs.max()), clearance, self.config.height)
        g = self.grid
        t0 = self.time
        remaining = float(dt_couple)
        acc = {b.name: np.zeros(5) for b in bodies}
        substeps = 0
        max_cfl = 0.0
        iters = 0
        disc_results: list[DiscResult] = []
        added: dict[str, np.ndarray] = {}
        extra = max([math.hypot(*b.velocity[:2]) + abs(b.velocity[2]) * float(np.max(np.hypot(*b.polygon.T))) for b in bodies],
                    default=0.0)
        while remaining > 1e-12 * dt_couple:
            nu_max = float(np.max(self.mu_eff / self.fluids.density(self.alpha)))
            dt_max = stable_time_step(g, self.u, self.w, self.config.cfl, nu_max, self.fluids, extra)
            n = max(1, math.ceil(remaining / dt_max - 1e-9))
            h = remaining / n
            substeps += 1
            if substeps > self.config.max_substeps:
                i, k = np.unravel_index(np.argmax(np.abs(self.u[:-1]) + np.abs(self.w[:, :-1])), g.shape)
                raise FlowBlowUp(self.step_count, g.centres(0)[i], g.centres(1)[k], "velocity",
                                 f"needs more than {self.config.max_substeps} sub-steps (dt {h:.2e} s) "
                                 f"in a {dt_couple} s advance")
            max_cfl = max(max_cfl, h * max(float(np.max(np.abs(self.u))) / g.spacing[0],
                                           float(np.max(np.abs(self.w))) / g.spacing[1]))
            tau = self.time + h - t0
            poses = [tuple(np.add(b.pose, np.multiply(b.velocity, tau))) for b in bodies]
            measure = measure_added_mass and substeps == 1
            disc_results, its, owned = self._substep(h, bodies, poses, discs, exact=measure)
            iters += its
            for b, pose, faces in zip(bodies, poses, owned):
                samples = SurfaceSamples.of(g, b, pose, self.config.sample_offset_cells, self.ramp_polygon)
                ld = samples.load(g, b, pose, self.p, self.u, self.w, self.mu_eff)
                acc[b.name] += h * np.array([ld.fx, ld.fz, ld.my, ld.fx_pressure, ld.fz_pressure])
                if measure:  # the projection of this sub-step is the last one, factorised exactly
                    added[b.name] = added_mass_operator(g, self.projection, h, pose, faces, self._face_xz, samples)
            remaining -= h
        loads = {name: SurfaceLoad(*(v / dt_couple)) for name, v in acc.items()}
        vol = self.water_volume()
        inflow = self.vof.boundary_inflow
        drift = (vol - self.volume0 - inflow) / self.volume0
        return FlowStepResult(self.time, loads, disc_results, substeps, max_cfl, vol, drift, inflow, iters, added)

    def _substep(self, h: float, bodies: Sequence[ImmersedBody], poses, discs: Sequence[DiscInput],
                 exact: bool = False) -> tuple[list[DiscResult], int, list]:
        """One sub-step; returns the disc results, the pressure iterations and each body's own faces
        (:data:`egress_flow.added_mass.BodyFaces`). ``exact``: the projection factorises its own matrix
        (for the added-mass solves on it that follow, :meth:`Projection.project`)."""
        g = self.grid
        fl = self.fluids
        rho_old = fl.density(self.alpha)
        advected = self.vof.advect(self.alpha, [self.u, self.w], h)
        self.alpha = advected.alpha
        rho = fl.density(self.alpha)
        U, W = ghost_pad(g, self.u, self.w, self.outlet)
        sweeps = mass_sweeps(fl, advected)
        if self.config.turbulence == "laminar":
            mu_eff = fl.viscosity(self.alpha)
        else:
            mu_eff = fl.viscosity(self.alpha) + rho * eddy_viscosity(g, U, W, self.config.turbulence, self.config.c_s)
        self.mu_eff = mu_eff
        u_conv, w_conv = transport(g, self.u, self.w, self.outlet, sweeps, rho_old, self.config.advection)
        fu, fw = viscous(g, U, W, mu_eff)
        if self.config.surface_tension and fl.sigma > 0:
            su, sw = csf_force(g, self.alpha, fl.sigma)
            fu += su
            fw += sw
        results: list[DiscResult] = []
        if discs:
            # a disc out of the flow induces nothing, so its sampled inflow is its effective wake
            in_flow = self.config.disc_in_flow
            du, dw, results = disc_sources(g, self._face_xz, self.alpha, self.u, self.w, discs,
                                           self.config.advance_ahead, self.config.advance_height, fl.rho_water,
                                           self.config.effective_wake and in_flow)
            if in_flow:
                fu += du
                fw += dw
        rho_u, rho_w = face_values(rho, 0), face_values(rho, 1)
        if self._damping[0] is not None:
            u_conv = u_conv / (1.0 + h * self._damping[0])
            w_conv = w_conv / (1.0 + h * self._damping[1])
        u_star = u_conv + h * fu / rho_u
        w_star = w_conv + h * (fw / rho_w - fl.gravity)
        open_faces, solid_flux, owned = self._solids(bodies, poses)
        try:
            (u, w), p, stats = self.projection.project([u_star, w_star], rho, h, open_faces, solid_flux, self.p_outlet,
                                                           exact=exact)
        except PressureSolveError as exc:
            i, k = np.unravel_index(exc.cell, g.shape)
            raise FlowBlowUp(self.step_count + 1, g.centres(0)[i], g.centres(1)[k], "p", str(exc)) from None
        self.time += h
        self.step_count += 1
        for name, fld in (("u", u), ("w", w), ("p", p), ("alpha", self.alpha)):
            if not np.all(np.isfinite(fld)):
                idx = np.argwhere(~np.isfinite(fld))[0]
                i, k = min(idx[0], g.shape[0] - 1), min(idx[1], g.shape[1] - 1)
                raise FlowBlowUp(self.step_count, g.centres(0)[i], g.centres(1)[k], name, "non-finite value")
        self.u, self.w, self.p = u, w, p
        return results, stats.iterations, owned
