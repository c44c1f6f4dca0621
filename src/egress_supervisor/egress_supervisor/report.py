"""The egress paper's result figures (section 5, Figs. 10-14) drawn from a recorded run, with ``report.md``.

Pure drawing (numpy and matplotlib's Agg canvas, no ROS): the input is a
:class:`~egress_supervisor.run_data.RunData`. Files written to the output directory:

* ``flow_speed.png`` (as Fig. 10): contours of the flow's velocity magnitude |v| = (u^2 + w^2)^1/2 in
  the x-z plane, with the air/water interface (the alpha = 1/2 contour) as a black line, the hull's
  side profile at its pose, the wheels and the ramp, one panel per chosen time;
* ``free_surface.png`` (as Figs. 11-14): water blue, air white (the water fraction of each telemetry
  pixel between the two), the vehicle's silhouette and its longitudinal speed at the same times;
* ``silhouette.png`` instead of both for a run without flow telemetry (the water off): the vehicle
  on the ramp at the chosen times;
* ``time_histories.png``: distance along the ramp (hull x without a ramp), speed, per-wheel normal
  force F_N, tractive force F_T and slip, thrust, propeller speed and state, pitch and (water on) draft;
* the ride paper's figures for a run of its linear ride model (:mod:`egress_supervisor.ride_figures`);
* ``report.md``: the outcome from ``summary.json`` and links to the figures.

The longitudinal speed is the hull CG velocity along the hull's x axis (the paper's "vehicle
velocity (in the longitudinal direction)", section 5). The flow panels follow the vehicle: each
shows ``WINDOW_M`` of the domain around the hull CG at equal scale in x and z.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import LinearSegmentedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon
from matplotlib.ticker import MaxNLocator

from egress_flow.hull_geometry import HullShape
from egress_msgs_py import telemetry as tm
from egress_msgs_py.frames import pitch_of, quat_to_matrix
from egress_msgs_py.ramp_profile import RampProfile
from egress_vehicle.substrate import Substrate

from . import handling_figures
from .outcome import keel_depth

if TYPE_CHECKING:  # the reader decodes ROS messages; the drawing needs only its arrays
    from .run_data import FlowFrame, RunData

WATER_RGB = (0.12, 0.40, 0.80)  # the free-surface plots' water colour (air is white)
WATER_CMAP = LinearSegmentedColormap.from_list("air_water", [(1.0, 1.0, 1.0), WATER_RGB])
HULL_FACE, WHEEL_FACE, SUBSTRATE_FACE = "0.85", "0.35", "0.55"
WINDOW_M = 20.0  # width of the domain a spatial panel shows around the hull CG (about 2.5 hull lengths)
DEFAULT_SPREAD = 4  # snapshot times spread evenly over the run, first to last, by default
DPI = 110
FLOW_FIGURES = ("flow_speed.png", "free_surface.png")
DRY_FIGURE = "silhouette.png"
HISTORIES = "time_histories.png"


class TimesError(ValueError):
    """Requested snapshot times the run does not cover; ``str()`` is one line."""


@dataclass(frozen=True)
class Snapshot:
    """One chosen time: the body-state row and the flow-telemetry message (None without water)."""

    t: float
    row: int
    frame: FlowFrame | None


# ------------------------------------------------------------------ quantities of the run
def longitudinal_speed(data: RunData) -> np.ndarray:
    """Hull CG velocity along the hull's x axis, m/s, per body state."""
    axis = np.array([quat_to_matrix(q)[:, 0] for q in data.hull_quaternion])
    return np.einsum("ij,ij->i", axis, data.hull_velocity)


def ramp_extent(data: RunData) -> np.ndarray | None:
    """Distance of the front axle past the ramp foot along the surface, m, per body state (None without a ramp)."""
    if data.params["substrate.angle_deg"] <= 0.0:
        return None
    ramp = RampProfile.from_params(data.params)
    return np.array([ramp.distance_along(x) for x in data.wheel_position[:, :, 0].max(axis=1)])


def silhouette(params: dict[str, Any], position: np.ndarray, quaternion: np.ndarray) -> np.ndarray:
    """The hull's side profile at a pose, world (x, z) vertices, m (:meth:`HullShape.polygon`)."""
    body = HullShape.from_params(params).polygon()
    r = quat_to_matrix(quaternion)[np.ix_([0, 2], [0, 2])]  # the body x-z plane (y = 0) into world x-z
    return position[[0, 2]] + body @ r.T


def snapshots(data: RunData, times: Sequence[float] | None = None) -> list[Snapshot]:
    """The snapshot times: ``times`` or, by default, ``DEFAULT_SPREAD`` spread over the run plus the time
    of the greatest extent up the ramp; each moved to the nearest flow-telemetry message (water on) or
    body state, without repeats.

    Raises:
        TimesError: a requested time outside the recorded span.
    """
    recorded = np.array([f.t for f in data.flow]) if data.flow else data.t
    if times is None:
        chosen = list(np.linspace(recorded[0], recorded[-1], DEFAULT_SPREAD))
        extent = ramp_extent(data)
        if extent is not None:
            chosen.append(float(data.t[int(np.argmax(extent))]))
    else:
        half = 0.5 * float(np.min(np.diff(recorded))) if recorded.size > 1 else 0.0
        bad = [t for t in times if not recorded[0] - half <= t <= recorded[-1] + half]
        if bad:
            what = "flow telemetry" if data.flow else "body states"
            raise TimesError(f"--times {', '.join(f'{t:g}' for t in bad)} s outside the recorded {what}, "
                             f"{recorded[0]:g} .. {recorded[-1]:g} s")
        chosen = list(times)
    picked = sorted({int(np.argmin(np.abs(recorded - t))) for t in chosen})
    out = []
    for j in picked:
        t = float(recorded[j])
        out.append(Snapshot(t, int(np.argmin(np.abs(data.t - t))), data.flow[j] if data.flow else None))
    return out


# ------------------------------------------------------------------ drawing
def canvas(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")  # PNG pixels = display pixels
    FigureCanvasAgg(fig)
    return fig


def _spatial_panels(n: int) -> tuple[Figure, list[Any]]:
    """A figure of ``n`` spatial panels: one column up to two panels, else two."""
    cols = 1 if n <= 2 else 2
    rows = -(-n // cols)
    fig = canvas(8.0 * cols, 0.6 + 3.2 * rows)
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig, list(axes[:n])


def _window(data: RunData, snap: Snapshot) -> tuple[float, float]:
    """The x range of a spatial panel: ``WINDOW_M`` around the hull CG, inside the flow domain when there is one."""
    x = float(data.hull_position[snap.row, 0])
    lo, hi = x - WINDOW_M / 2, x + WINDOW_M / 2
    if snap.frame is not None:
        x0 = data.params["flow.domain.x0_m"]
        x1 = x0 + data.params["flow.domain.length"]
        shift = max(x0 - lo, 0.0) - max(hi - x1, 0.0)
        lo, hi = max(lo + shift, x0), min(hi + shift, x1)
    return lo, hi


def _z_range(data: RunData, snaps: Sequence[Snapshot]) -> tuple[float, float]:
    """The z range shared by the spatial panels: the flow domain, or the vehicle and the ground it is on."""
    p = data.params
    if snaps[0].frame is not None:
        return p["flow.domain.z0_m"], p["flow.domain.z0_m"] + p["flow.domain.height"]
    tops, bottoms = [], []
    ramp = RampProfile.from_params(p)
    for s in snaps:
        hull = silhouette(p, data.hull_position[s.row], data.hull_quaternion[s.row])
        tops.append(hull[:, 1].max())
        bottoms.append(float(np.min(ramp.surface_z(np.linspace(*_window(data, s), 50)))))
    return min(bottoms) - 1.0, max(tops) + 1.0


def _draw_substrate(ax: Any, p: dict[str, Any], xlim: tuple[float, float], zmin: float) -> None:
    """The ground (dry runs, filled below the profile) or the ramp plate with water under it."""
    ramp = Substrate.from_params(p)
    if ramp.ground_before_foot:
        xs = np.linspace(*xlim, 200)
        ax.fill_between(xs, ramp.surface_z(xs), zmin - 1.0, color=SUBSTRATE_FACE, zorder=3)
        ax.plot(xs, ramp.surface_z(xs), color="k", lw=1.0, zorder=3)
    elif ramp.angle_rad > 0.0:
        plate = ramp.polygon(p["flow.ramp.thickness"], max(xlim[1], ramp.inflection_x) + 1.0)
        ax.add_patch(Polygon(plate, closed=True, facecolor=SUBSTRATE_FACE, edgecolor="k", lw=1.0, zorder=3))


def _draw_vehicle(ax: Any, data: RunData, row: int) -> None:
    """Hull side profile and wheels (all of them: the port and starboard wheel of an axle coincide in side view)."""
    p = data.params
    hull = silhouette(p, data.hull_position[row], data.hull_quaternion[row])
    ax.add_patch(Polygon(hull, closed=True, facecolor=HULL_FACE, edgecolor="k", lw=1.2, zorder=4))
    for c in data.wheel_position[row]:
        ax.add_patch(Circle((c[0], c[2]), p["vehicle.wheel_radius_m"], facecolor=WHEEL_FACE, edgecolor="k",
                            lw=0.8, zorder=5))


def _label_panel(ax: Any, snap: Snapshot, u: float, xlim: tuple[float, float], zlim: tuple[float, float]) -> None:
    ax.set_xlim(*xlim)
    ax.set_ylim(*zlim)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(f"t = {snap.t:.2f} s")
    ax.text(0.015, 0.95, f"u = {u:+.2f} m/s", transform=ax.transAxes, va="top", ha="left", fontsize=10,
            bbox={"facecolor": "white", "edgecolor": "0.3", "boxstyle": "round,pad=0.25"}, zorder=6)


def _edges(centres: np.ndarray) -> np.ndarray:
    """Pixel edges of evenly spaced pixel centres (at least two: ``egress_flow.field_sampling``)."""
    h = centres[1] - centres[0]
    return np.concatenate([centres - h / 2, [centres[-1] + h / 2]])


def _to_edges(frame: FlowFrame, field: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pixel centres with the outer pixel edges added, and ``field`` extended to them with its edge values,
    so that contours fill the pixels' whole extent (x, z, values (len(z), len(x)) for matplotlib)."""
    ex, ez = _edges(frame.x), _edges(frame.z)
    x = np.concatenate([[ex[0]], frame.x, [ex[-1]]])
    z = np.concatenate([[ez[0]], frame.z, [ez[-1]]])
    return x, z, np.pad(field, 1, mode="edge").T


def _scene_figure(data: RunData, snaps: Sequence[Snapshot], path: Path, title: str,
                  background: Callable[[Any, Snapshot], Any] | None = None, colorbar: str = "") -> Figure:
    """One panel per snapshot: ``background`` (the flow, drawn first), the substrate, the vehicle, the labels.

    Saves the figure to ``path`` and returns it (its transforms map world coordinates to the PNG's pixels).
    With ``colorbar``, a colour bar of that label for the last panel's background.
    """
    u_long = longitudinal_speed(data)
    zlim = _z_range(data, snaps)
    fig, axes = _spatial_panels(len(snaps))
    for ax, s in zip(axes, snaps):
        xlim = _window(data, s)
        drawn = background(ax, s) if background else None
        _draw_substrate(ax, data.params, xlim, zlim[0])
        _draw_vehicle(ax, data, s.row)
        _label_panel(ax, s, float(u_long[s.row]), xlim, zlim)
    if colorbar:
        fig.colorbar(drawn, ax=axes, label=colorbar, shrink=0.9)
    fig.suptitle(title)
    fig.savefig(path, dpi=DPI)
    return fig


def flow_speed_figure(data: RunData, snaps: Sequence[Snapshot], path: Path) -> Figure:
    """Fig. 10: velocity-magnitude contours with the air/water interface (alpha = 1/2) and the vehicle."""
    speeds = {s.t: np.hypot(s.frame.u, s.frame.w) for s in snaps}
    levels = MaxNLocator(nbins=16).tick_values(0.0, max(float(np.max(v)) for v in speeds.values()) or 1.0)

    def flow(ax: Any, s: Snapshot) -> Any:
        filled = ax.contourf(*_to_edges(s.frame, speeds[s.t]), levels=levels, cmap="turbo", zorder=1)
        ax.contour(*_to_edges(s.frame, s.frame.alpha), levels=[0.5], colors="k", linewidths=1.6, zorder=2)
        return filled

    return _scene_figure(data, snaps, path, "Flow velocity magnitude; black line: air/water interface "
                         "(water fraction 1/2)", flow, colorbar="flow speed |v| (m/s)")


def free_surface_figure(data: RunData, snaps: Sequence[Snapshot], path: Path) -> Figure:
    """Figs. 11-14: water blue, air white, the vehicle and its longitudinal speed."""

    def water(ax: Any, s: Snapshot) -> Any:
        return ax.pcolormesh(_edges(s.frame.x), _edges(s.frame.z), s.frame.alpha.T, cmap=WATER_CMAP,
                             vmin=0.0, vmax=1.0, shading="flat", zorder=1)

    return _scene_figure(data, snaps, path, "Free surface: water blue, air white; u: the vehicle's "
                         "longitudinal speed", water)


def silhouette_figure(data: RunData, snaps: Sequence[Snapshot], path: Path) -> Figure:
    """The vehicle on the ramp at the chosen times (a run without flow telemetry)."""
    return _scene_figure(data, snaps, path, "The vehicle on the substrate (no water); u: its longitudinal speed")


def _wheel_lines(ax: Any, data: RunData, t: np.ndarray, values: np.ndarray, scale: float = 1.0) -> None:
    """One line per wheel: colour by axle (front dark), solid port, dashed starboard."""
    x = np.asarray(data.params["vehicle.wheel_x_m"])
    y = np.asarray(data.params["vehicle.wheel_y_m"])
    axles = np.unique(x)[::-1]
    for i in range(values.shape[1]):
        shade = np.searchsorted(-axles, -x[i]) / max(len(axles) - 1, 1)
        side = "port" if y[i] >= 0 else "starboard"
        ax.plot(t, values[:, i] * scale, color=(0.1 + 0.7 * shade, 0.2, 0.8 - 0.6 * shade),
                ls="-" if y[i] >= 0 else "--", lw=1.0, label=f"wheel {i} (x = {x[i]:+.2f} m, {side})")


def time_histories_figure(data: RunData, snaps: Sequence[Snapshot], path: Path) -> Figure:
    """Distance, speed, wheel forces and slip, thrust, propellers, pitch and draft against time."""
    p, v = data.params, data.vehicle
    extent = ramp_extent(data)

    def distance(ax: Any) -> None:
        if extent is None:
            ax.plot(data.t, data.hull_position[:, 0], color="k")
            ax.set_ylabel("hull CG x (m)")
        else:
            slope = RampProfile.from_params(p).slope_length
            ax.plot(data.t, extent, color="k", label="front axle")
            ax.axhline(slope, color="0.4", ls=":", label=f"inflection point ({slope:.2f} m)")
            ax.axhline(0.0, color="0.6", ls="-", lw=0.6)
            ax.set_ylabel("distance along ramp\npast its foot (m)")
            ax.legend(fontsize=8, loc="best")

    def speed(ax: Any) -> None:
        ax.plot(data.t, longitudinal_speed(data), color="k", label="hull, longitudinal")
        ax.axhline(p["control.water_speed_mps"], color="tab:blue", ls=":", label="objective in water")
        ax.axhline(p["control.substrate_speed_mps"], color="tab:brown", ls=":", label="objective on substrate")
        ax.set_ylabel("speed u (m/s)")
        ax.legend(fontsize=8, loc="best")

    def absent(ax: Any, why: str) -> None:
        ax.text(0.5, 0.5, why, transform=ax.transAxes, ha="center", va="center")

    model = f"not reported by vehicle.model '{p['vehicle.model']}'"

    def wheels(channel: str, label: str, scale: float = 1.0, legend: bool = False):
        def draw(ax: Any) -> None:
            ax.set_ylabel(label)
            if channel not in v:
                return absent(ax, model)
            _wheel_lines(ax, data, data.t_vehicle, v[channel], scale)
            if legend:
                ax.legend(fontsize=7, ncol=2, loc="best")
        return draw

    def thrust(ax: Any) -> None:
        ax.set_ylabel("propeller thrust,\nboth discs (kN)")
        if tm.THRUST_FORCE not in data.step:
            return absent(ax, "no water: no thrust")
        ax.plot(data.t_step, np.linalg.norm(data.step[tm.THRUST_FORCE], axis=1) * 1e-3, color="k")

    def propellers(ax: Any) -> None:
        ax.set_ylabel("propeller speed (rpm)")
        if tm.PROP_RPM not in v:
            return absent(ax, model)
        rpm, on = v[tm.PROP_RPM], v[tm.PROP_ON]
        if not rpm.shape[1]:
            return absent(ax, "no propellers")
        for j in range(rpm.shape[1]):
            ax.plot(data.t_vehicle, rpm[:, j], lw=1.0, ls="-" if j == 0 else "--", label=f"propeller {j}")
        ax.fill_between(data.t_vehicle, 0, 1, where=on.max(axis=1) > 0.5, transform=ax.get_xaxis_transform(),
                        color="tab:green", alpha=0.15, label="on")
        ax.legend(fontsize=8, loc="best")

    def pitch(ax: Any) -> None:
        ax.plot(data.t, np.degrees(pitch_of(data.hull_quaternion)), color="k")
        ax.set_ylabel("hull pitch (deg,\npositive bow down)")

    def draft(ax: Any) -> None:
        keel = HullShape.from_params(p).keel_z
        water = p["flow.domain.z0_m"] + p["flow.water_level"]
        ax.plot(data.t, keel_depth(water, keel, data.hull_position[:, 2], pitch_of(data.hull_quaternion)), color="k")
        ax.set_ylabel("draft: keel below still\nwater at the CG (m)")

    panels = [("distance", distance), ("speed", speed),
              ("normal", wheels(tm.NORMAL_FORCE, "tyre normal force F_N (kN)", 1e-3, legend=True)),
              ("tractive", wheels(tm.TRACTIVE_FORCE, "tractive force F_T (kN)", 1e-3)),
              ("slip", wheels(tm.SLIP, "wheel slip i (-)")), ("thrust", thrust), ("propellers", propellers),
              ("pitch", pitch)]
    if p["flow.enabled"]:
        panels.append(("draft", draft))
    rows = -(-len(panels) // 2)
    fig = canvas(15.0, 2.6 * rows + 0.6)
    axes = fig.subplots(rows, 2, sharex=True, squeeze=False).ravel()
    for ax, (_, draw) in zip(axes, panels):
        draw(ax)
        for s in snaps:
            ax.axvline(s.t, color="0.5", ls=":", lw=0.8)
        ax.grid(True, lw=0.3)
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    for ax in axes[len(panels) - 2:len(panels)]:  # the lowest panel of each column
        ax.set_xlabel("simulated time t (s)")
        ax.xaxis.set_tick_params(labelbottom=True)
    fig.suptitle(f"{data.run_dir.name}: time histories (dotted: the snapshot times of the spatial figures)")
    fig.savefig(path, dpi=DPI)
    return fig


# ------------------------------------------------------------------ report.md
def _outcome_sentence(data: RunData) -> str:
    s, p = data.summary, data.params
    out = s.get("outcome") or {}
    kind = p["outcome.kind"]
    if "partial" in out:  # a failed run decides nothing (docs/architecture.md, "Failure handling")
        return ("No outcome: the run failed before deciding it; the table gives the evaluator's figures up to "
                "the failure.")
    if kind == "ramp_climb" and out:
        verdict = "climbed" if out.get("climbed") else ("did not climb" if out.get("decided") else "had not climbed (undecided)")
        return (f"The vehicle {verdict} the {out['ramp_angle_deg']:g} deg ramp: the front axle reached "
                f"{out['max_extent_m']:.2f} m along it (slope length {out['slope_length_m']:.2f} m), "
                f"minimum speed {out['min_speed_mps']:.2f} m/s, peak wheel slip {out['peak_wheel_slip']:.2f}.")
    if kind == "swim" and out:
        contact = out.get("front_wheels_on_ramp_at_s")
        onto = f" The front wheels bore on the ramp at t = {contact:.2f} s." if contact is not None else ""
        return (f"Afloat: mean speed {out['mean_speed_mps']:.2f} m/s, draft {out['draft_m']:.2f} m, trim "
                f"{out['trim_deg']:.2f} deg (positive bow down), mean thrust {out['mean_thrust_N'] / 1e3:.1f} kN over "
                f"the last {out['averaged_over_s']:.2f} s.{onto}")
    if kind == "drop_test" and out:
        return f"Drop test: settled {out['settled']}, wheel loads {out.get('wheel_load_sum_N', 0) / 1e3:.2f} kN in sum."
    return f"Outcome kind '{kind}'."


def write_markdown(data: RunData, snaps: Sequence[Snapshot], figures: Sequence[str], path: Path,
                   more_captions: dict[str, str] | None = None) -> None:
    s = data.summary
    lines = [f"# Run {data.run_dir.name}", "",
             f"Status **{s['status']}** ({s.get('reason', '')}), {s.get('steps', '?')} steps, "
             f"{s.get('sim_time_s', float('nan')):.3f} s simulated in {s.get('wall_time_s', float('nan')):.1f} s of "
             f"wall time. Outcome kind `{data.params['outcome.kind']}`, water "
             f"{'on' if data.params['flow.enabled'] else 'off'}.", "", _outcome_sentence(data), ""]
    if s["status"] != "succeeded":
        lines += [f"**The run failed:** {s.get('reason', '')}. The figures show it up to its last recorded step.", ""]
    out = s.get("outcome") or {}
    out = out.get("partial", out)
    if out:
        lines += ["| outcome | value |", "|---|---|"]
        lines += [f"| `{k}` | {v:.6g} |" if isinstance(v, float) else f"| `{k}` | {v} |" for k, v in out.items()]
        lines.append("")
    when = ", ".join(f"{x.t:.2f}" for x in snaps)
    lines += ["## Figures", "", f"Snapshot times: {when} s.", ""]
    captions = {
        "flow_speed.png": "flow velocity magnitude contours with the air/water interface (black), the hull "
                          "and wheels at their pose and the ramp (as the egress paper's Fig. 10)",
        "free_surface.png": "the free surface, water blue and air white, with the vehicle's silhouette and "
                            "longitudinal speed u (as Figs. 11-14)",
        DRY_FIGURE: "the vehicle's silhouette on the substrate with its longitudinal speed u",
        HISTORIES: "distance along the ramp, speed, per-wheel F_N, F_T and slip, thrust, propellers, pitch"
                   + (" and draft" if data.params["flow.enabled"] else ""),
        **(more_captions or {}),
    } | handling_figures.CAPTIONS
    lines += [f"- [{f}]({f}): {captions[f]}." for f in figures]
    if not data.flow:
        why = ("the water was off, `flow.enabled` false" if not data.params["flow.enabled"]
               else "the bag holds no flow-telemetry messages")
        lines += ["", f"No flow telemetry in this run ({why}): there are no flow-velocity or free-surface figures, "
                      "only the time histories and the vehicle's silhouette on the ramp."]
    path.write_text("\n".join(lines) + "\n")


def write_report(data: RunData, out: Path, times: Sequence[float] | None = None) -> list[Path]:
    """Draw every figure and ``report.md`` into ``out`` (created); returns the files written.

    Raises:
        TimesError: ``times`` outside the recorded span.
    """
    snaps = snapshots(data, times)
    out.mkdir(parents=True, exist_ok=True)
    figures = [*FLOW_FIGURES] if data.flow else [DRY_FIGURE]
    if data.flow:
        flow_speed_figure(data, snaps, out / "flow_speed.png")
        free_surface_figure(data, snaps, out / "free_surface.png")
    else:
        silhouette_figure(data, snaps, out / DRY_FIGURE)
    time_histories_figure(data, snaps, out / HISTORIES)
    figures.append(HISTORIES)
    if data.params["handling.enabled"]:
        figures += handling_figures.draw(data, out)
    from .ride_figures import draw_ride_figures  # here: it draws with this module's canvas
    ride = draw_ride_figures(data, out)
    figures += ride
    write_markdown(data, snaps, figures, out / "report.md", ride)
    return [out / f for f in figures] + [out / "report.md"]
