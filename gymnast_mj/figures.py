"""Static figures of a plan, after Nam & Kim's Fig. 3-6, drawn with matplotlib's Agg backend.

Each ``*_figure`` function returns a fresh :class:`matplotlib.figure.Figure` (never pyplot's
global state, so it is safe in scripts, servers and tests alike):

* :func:`states_figure` - psi1, psi2, theta against time (Fig. 5a), optionally with a
  simulated run (e.g. MuJoCo's) overlaid and its deviation from the plan below;
* :func:`controls_figure` - the bang-bang joint rates u1, u2 (Fig. 5b);
* :func:`h_curves_figure` - the reduced system's h1 and h2 (Fig. 3);
* :func:`phase_portrait_figure` - the eta-q3 plane with both trajectory families, the two
  invariant manifolds into the origin and the planned path (Fig. 4);
* :func:`filmstrip_figure` - stick-figure poses at evenly spaced times (Fig. 6).

:func:`write_figures` writes all five atomically. :func:`pose_points` is the pure planar
geometry behind the filmstrip. Angles are in rad, times in s, rates in rad/s, lengths in m.
"""

from __future__ import annotations

import contextlib
import functools
import math
import os
import tempfile
from collections.abc import Callable, Iterable
from fractions import Fraction
from pathlib import Path
from typing import Any, TypeVar

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle
from matplotlib.ticker import FuncFormatter, MultipleLocator
from numpy.typing import ArrayLike, NDArray

from gymnast_mj.dynamics import InertiaConstants
from gymnast_mj.errors import InvalidInputError, OutputPathError
from gymnast_mj.params import GymnastParams
from gymnast_mj.planner import Plan
from gymnast_mj.reduced import ReducedSystem

FIGURE_NAMES = ("states", "controls", "h_curves", "phase_portrait", "filmstrip")
"""The figures :func:`write_figures` writes, in order (file stem = name)."""

FORMATS = ("png", "svg")
"""Output formats :func:`write_figures` accepts."""

DPI = 150
"""Resolution of the figures [dots per inch]."""

# One colour per quantity, shared by every figure (Okabe-Ito based, colour-blind safe).
ARM_COLOR = "#0072B2"  # psi1, u1, the arm
LEG_COLOR = "#D55E00"  # psi2, u2, the leg
BODY_COLOR = "#222222"  # theta, the torso, the planned path
U_MINUS_COLOR = "#7B3294"  # u = -u_max: h1 = H_{-1}, trajectory family I, manifold I
U_PLUS_COLOR = "#1B9E77"  # u = +u_max: h2 = H_{+1}, trajectory family II, manifold II
SWITCH_COLOR = "#8A8A8A"  # vertical lines at t1, t2 (or eta(t1), eta(t2))
COM_COLOR = "#C00000"  # the system COM in the filmstrip

_STYLE = {
    "font.family": "DejaVu Sans",
    "mathtext.fontset": "dejavusans",
    "font.size": 9.5,
    "axes.titlesize": 11,
    "axes.titleweight": "bold",
    "axes.labelsize": 10,
    "axes.grid": True,
    "axes.axisbelow": True,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "legend.fontsize": 8.5,
    "legend.framealpha": 0.92,
    "legend.edgecolor": "#CCCCCC",
    "lines.linewidth": 1.8,
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "savefig.facecolor": "white",
    "svg.hashsalt": "gymnast_mj",  # reproducible SVG ids
}

_DENSE = 1201  # samples of the planned curves over [0, T]
_SWITCH_STYLE = {"color": SWITCH_COLOR, "linestyle": (0, (4, 3)), "linewidth": 0.9, "zorder": 1}

_F = TypeVar("_F", bound=Callable[..., Any])


def _styled(func: _F) -> _F:
    """Build the figure under the package style (rc settings are read as artists are made)."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with matplotlib.rc_context(_STYLE):
            return func(*args, **kwargs)

    return wrapper  # type: ignore[return-value]


# --------------------------------------------------------------------------- geometry


def pose_points(
    params: GymnastParams, x: ArrayLike, *, com: ArrayLike = (0.0, 0.0)
) -> dict[str, NDArray[np.float64]]:
    """Planar positions [m] of the gymnast's joints, limb ends and centres of mass.

    The body axis is e(theta) = (cos theta, sin theta). With the torso CG at p0, the shoulder
    is p0 + r e(theta), the hip p0 - r e(theta); the arm runs from the shoulder along
    e(theta - psi1) to the hand at 2 l1, the leg from the hip along -e(theta - psi2) to the foot
    at 2 l2 (each limb's CG at its middle, l1 or l2 from the joint). p0 is chosen so that the
    mass-weighted system COM (torso M, arm m1, leg m2) lies at ``com``. This is the geometry
    whose angular momentum is eq. (1) of the paper.

    Args:
        params: body parameters.
        x: state(s) (psi1, psi2, theta) [rad], shape (..., 3).
        com: where to put the system COM [m], shape (2,) or broadcastable to (..., 2).

    Returns:
        A dict of points, each of shape (..., 2): ``torso_cg``, ``shoulder``, ``hip``,
        ``hand``, ``foot``, ``arm_cg``, ``leg_cg`` and ``com``.
    """
    if not isinstance(params, GymnastParams):
        raise InvalidInputError(f"params must be a GymnastParams, got {type(params).__name__}")
    x = np.asarray(x, dtype=float)
    if x.shape[-1:] != (3,):
        raise InvalidInputError(
            f"x must hold states (psi1, psi2, theta) [rad] along its last axis, got shape {x.shape}"
        )
    com = np.asarray(com, dtype=float)
    psi1, psi2, theta = x[..., 0], x[..., 1], x[..., 2]
    axis = _unit(theta)
    arm_dir = _unit(theta - psi1)
    leg_dir = -_unit(theta - psi2)
    # Positions relative to the torso CG, then shifted so the system COM lands on `com`.
    shoulder = params.r * axis
    hip = -params.r * axis
    arm_cg = shoulder + params.l1 * arm_dir
    leg_cg = hip + params.l2 * leg_dir
    shift = com - (params.m1 * arm_cg + params.m2 * leg_cg) / params.total_mass
    points = {
        "torso_cg": np.zeros_like(axis),
        "shoulder": shoulder,
        "hip": hip,
        "hand": shoulder + 2.0 * params.l1 * arm_dir,
        "foot": hip + 2.0 * params.l2 * leg_dir,
        "arm_cg": arm_cg,
        "leg_cg": leg_cg,
    }
    points = {name: point + shift for name, point in points.items()}
    points["com"] = np.broadcast_to(com, axis.shape).copy()
    return points


def _unit(angle: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.stack([np.cos(angle), np.sin(angle)], axis=-1)


# --------------------------------------------------------------------------- figures


@_styled
def states_figure(plan: Plan, result: Any = None) -> Figure:
    """psi1, psi2 and theta [rad] against time [s] (the paper's Fig. 5a).

    Args:
        plan: the plan; its predicted states are drawn as solid lines.
        result: optional simulated run with 1-D numpy arrays ``t`` [s] and ``psi1``, ``psi2``,
            ``theta`` [rad] of equal length (e.g. a MuJoCo rollout). It is drawn dashed with
            markers and labelled "MuJoCo", and a lower panel shows simulation minus plan.
    """
    _check_plan(plan)
    sim = _result_arrays(result)
    t = _time_grid(plan)
    x = plan.x(t)

    fig = _new_figure((8.0, 6.2 if sim else 4.8))
    if sim:
        ax, ax_err = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3.0, 1.2]})
    else:
        ax, ax_err = fig.subplots(), None

    names = (r"$\psi_1$ (arm)", r"$\psi_2$ (leg)", r"$\theta$ (body)")
    colors = (ARM_COLOR, LEG_COLOR, BODY_COLOR)
    # After t1 both joint errors are equal (q1 = q2), so with psi1r = psi2r the curves coincide:
    # then the arm is drawn wide and pale under the leg so that both stay visible.
    same = plan.xr[0] == plan.xr[1] and plan.t1 < plan.T
    widths = (3.2 if same else 1.8, 1.6 if same else 1.8, 1.8)
    suffix = r", $= \psi_1$ for $t \geq t_1$" if same else ""
    plan_names = (names[0], names[1] + suffix, names[2])
    for i in range(3):
        ax.plot(t, x[:, i], color=colors[i], lw=widths[i],
                label=f"{names[i]} plan" if sim else plan_names[i],
                solid_capstyle="butt", alpha=0.55 if same and i == 0 else 1.0, zorder=2 + i)
    ax.plot([plan.T] * 3, plan.x_final, ls="none", marker="D", ms=6, mfc="white", mec="#555555",
            mew=1.2, zorder=6, label=r"target at $T$")

    t_end = plan.T
    if sim:
        stride = max(1, sim["t"].size // 36)
        markers = ("o", "s", "^")
        for i, key in enumerate(("psi1", "psi2", "theta")):
            ax.plot(sim["t"], sim[key], color=colors[i], ls=(0, (3, 2)), lw=1.0, marker=markers[i],
                    markevery=(i * stride // 3, stride), ms=4.2, mfc="white", mew=1.0, zorder=7,
                    label=f"{names[i]} MuJoCo")
        t_end = max(t_end, float(np.nanmax(sim["t"])))

    _angle_ticks(ax.yaxis, np.concatenate([x.ravel(), *(sim[k] for k in ("psi1", "psi2", "theta"))])
                 if sim else x.ravel())
    ax.set_ylabel("angle [rad]")
    ax.set_xlim(0.0, 1.02 * t_end)
    ax.legend(loc="best", ncols=2 if sim else 1)
    title = "Joint and body angles: plan vs MuJoCo" if sim else "Planned joint and body angles"
    ax.set_title(f"{title}  (Nam & Kim Fig. 5a)", loc="left")
    _mark_switches(ax, plan, labels=True)
    if t_end > plan.T * (1.0 + 1e-9):
        ax.axvline(plan.T, **_SWITCH_STYLE)
        _switch_label(ax, plan.T, r"$T$")

    bottom = ax
    if ax_err is not None:
        inside = (sim["t"] >= 0.0) & (sim["t"] <= plan.T)
        ts = sim["t"][inside]
        planned = plan.x(ts) if ts.size else np.empty((0, 3))
        for i, key in enumerate(("psi1", "psi2", "theta")):
            ax_err.plot(ts, 1e3 * (sim[key][inside] - planned[:, i]), color=colors[i],
                        lw=1.3, label=names[i].split(" ")[0])
        ax_err.axhline(0.0, color="#999999", lw=0.8, zorder=1)
        ax_err.set_ylabel("MuJoCo − plan\n[mrad]")
        ax_err.legend(loc="best", ncols=3)
        _mark_switches(ax_err, plan, labels=False)
        bottom = ax_err
    bottom.set_xlabel("time $t$ [s]")
    return fig


@_styled
def controls_figure(plan: Plan) -> Figure:
    """The planned joint rates u1 = d(psi1)/dt and u2 = d(psi2)/dt [rad/s] (Fig. 5b)."""
    _check_plan(plan)
    edges = np.array([0.0, plan.t1, plan.t2, plan.T])
    fig = _new_figure((8.0, 4.6))
    axes = fig.subplots(2, 1, sharex=True)
    rows = (
        (r"$u_1 = \dot\psi_1$ (arm)", ARM_COLOR, [p.u1 for p in plan.phases]),
        (r"$u_2 = \dot\psi_2$ (leg)", LEG_COLOR, [p.u2 for p in plan.phases]),
    )
    for ax, (name, color, values) in zip(axes, rows, strict=True):
        ax.stairs(values, edges, baseline=None, color=color, lw=2.2, zorder=3)
        for bound in (-plan.u_max, plan.u_max):
            ax.axhline(bound, color="#AAAAAA", lw=0.8, ls=":", zorder=1)
        ax.set_ylim(-1.35 * plan.u_max, 1.35 * plan.u_max)
        ax.set_yticks([-plan.u_max, 0.0, plan.u_max])
        ax.set_yticklabels([f"−{plan.u_max:.3g}", "0", f"{plan.u_max:.3g}"])
        ax.set_ylabel(f"{name}\n[rad/s]")
        _mark_switches(ax, plan, labels=ax is axes[0])
    _phase_names(axes[0], plan)
    axes[0].set_xlim(0.0, plan.T)
    axes[1].set_xlabel("time $t$ [s]")
    axes[0].set_title(
        rf"Bang-bang joint rates, $|u_i| = u_{{\max}} = {plan.u_max:.4g}$ rad/s"
        "  (Nam & Kim Fig. 5b)",
        loc="left",
    )
    return fig


@_styled
def h_curves_figure(plan: Plan) -> Figure:
    """h1(eta) = H_{-1}(eta) and h2(eta) = H_{+1}(eta) [rad] of the reduced system (Fig. 3).

    The eta range is [-2 pi, 2 pi], widened to cover the plan's swing if needed; the swing
    itself (eta from eta(t1) via eta(t2) to 0) is shaded.
    """
    _check_plan(plan)
    red = _reduced(plan)
    eta1, eta2 = _eta_t1(plan), plan.eta_switch
    reach = max(2.0 * math.pi, 1.1 * max(abs(eta1), abs(eta2)))
    eta = np.linspace(-reach, reach, 1601)
    fig = _new_figure((8.0, 5.0))
    ax = fig.subplots()
    lo, hi = min(eta1, eta2, 0.0), max(eta1, eta2, 0.0)
    if hi > lo:
        ax.axvspan(lo, hi, color="#E8E8E8", zorder=0,
                   label=r"$\eta$ swept by the plan ($t_1 \to t_2 \to T$)")
    ax.plot(eta, red.H(eta, -1), color=U_MINUS_COLOR,
            label=r"$h_1(\eta) = H_{-1}(\eta)$,  $u = -u_{\max}$")
    ax.plot(eta, red.H(eta, +1), color=U_PLUS_COLOR,
            label=r"$h_2(\eta) = H_{+1}(\eta)$,  $u = +u_{\max}$")
    ax.axhline(0.0, color="#999999", lw=0.8, zorder=1)
    ax.axvline(0.0, color="#999999", lw=0.8, zorder=1)
    for value, label in ((eta1, r"$\eta(t_1)$"), (eta2, r"$\eta(t_2)$")):
        ax.axvline(value, **_SWITCH_STYLE)
        _switch_label(ax, value, label)
    _angle_ticks(ax.xaxis, eta)
    _angle_ticks(ax.yaxis, np.concatenate([red.H(eta, -1), red.H(eta, 1)]))
    ax.set_xlim(-reach, reach)
    ax.set_xlabel(r"$\eta = q_1 = q_2$  [rad]")
    ax.set_ylabel(r"$h(\eta)$  [rad]")
    ax.legend(loc="lower right")
    ax.set_title(r"Body-angle curves of the reduced system  (Nam & Kim Fig. 3)", loc="left")
    return fig


@_styled
def phase_portrait_figure(plan: Plan) -> Figure:
    """The eta-q3 plane [rad] (Fig. 4): trajectory families, invariant manifolds, planned path.

    Faint curves are q3 = H_{-1}(eta) + C (family I, u = -u_max, eta decreasing) and
    q3 = H_{+1}(eta) + C (family II, u = +u_max, eta increasing). The two curves that end at
    the origin are the invariant manifolds: q3 = H_{+1}(eta) for eta <= 0 (reached from the
    left with u = +u_max) and q3 = H_{-1}(eta) for eta >= 0 (from the right with u = -u_max).
    The planned path is (eta, q3) = ((q1 + q2) / 2, theta - theta_final) for 0 <= t <= T.
    """
    _check_plan(plan)
    red = _reduced(plan)
    t = _time_grid(plan)
    q = plan.x(t) - np.array(plan.x_final)
    eta_path = 0.5 * (q[:, 0] + q[:, 1])
    q3_path = q[:, 2]

    reach = max(1.15 * float(np.max(np.abs(eta_path))), 1.0)
    eta = np.linspace(-reach, reach, 801)
    left, right = eta[eta <= 0.0], eta[eta >= 0.0]
    manifold_ii = red.H(left, +1)  # into the origin from eta < 0 with u = +u_max
    manifold_i = red.H(right, -1)  # into the origin from eta > 0 with u = -u_max
    ys = np.concatenate([q3_path, manifold_i, manifold_ii, [0.0]])
    pad = 0.07 * (float(np.ptp(ys)) or 1.0)
    ylo, yhi = float(np.min(ys)) - pad, float(np.max(ys)) + pad

    fig = _new_figure((8.0, 7.6))
    ax = fig.subplots()
    spacing = (yhi - ylo) / 14.0
    for s, color in ((-1, U_MINUS_COLOR), (+1, U_PLUS_COLOR)):
        h = red.H(eta, s)
        offsets = np.arange(math.floor((ylo - h.max()) / spacing),
                            math.ceil((yhi - h.min()) / spacing) + 1) * spacing
        for c in offsets:
            ax.plot(eta, h + c, color=color, lw=0.6, alpha=0.28, zorder=1)
    ax.plot(right, manifold_i, color=U_MINUS_COLOR, lw=4.0, alpha=0.85, zorder=3,
            solid_capstyle="round")
    ax.plot(left, manifold_ii, color=U_PLUS_COLOR, lw=4.0, alpha=0.85, zorder=3,
            solid_capstyle="round")
    ax.axhline(0.0, color="#999999", lw=0.8, zorder=2)
    ax.axvline(0.0, color="#999999", lw=0.8, zorder=2)

    first = t <= plan.t1
    later = t >= plan.t1
    ax.plot(eta_path[first], q3_path[first], color=BODY_COLOR, lw=1.8, ls=(0, (1.5, 1.5)), zorder=4)
    ax.plot(eta_path[later], q3_path[later], color=BODY_COLOR, lw=1.8, zorder=4)
    _path_arrows(ax, t, eta_path, q3_path, plan)

    marks = (
        (0.0, "s", r"start $t = 0$"),
        (plan.t1, "o", r"$t_1$: $q_1 = q_2$"),
        (plan.t2, "^", r"$t_2$: switch $u$"),
        (plan.T, "*", r"$T$: target (origin)"),
    )
    mark_handles = []
    for time, marker, label in marks:
        point = plan.x(time) - np.array(plan.x_final)
        handle = ax.plot(0.5 * (point[0] + point[1]), point[2], ls="none", marker=marker,
                         ms=11 if marker == "*" else 7.5, mfc="white", mec=BODY_COLOR, mew=1.5,
                         zorder=6, label=label)[0]
        mark_handles.append(handle)

    s = plan.direction
    handles = [
        Line2D([], [], color=U_MINUS_COLOR, lw=0.8, alpha=0.6,
               label=r"family I: $q_3 = h_1(\eta) + C$, $u = -u_{\max}$ ($\eta$ falls)"),
        Line2D([], [], color=U_PLUS_COLOR, lw=0.8, alpha=0.6,
               label=r"family II: $q_3 = h_2(\eta) + C$, $u = +u_{\max}$ ($\eta$ rises)"),
        Line2D([], [], color=U_MINUS_COLOR, lw=4.0, alpha=0.85,
               label=r"manifold I: $q_3 = h_1(\eta)$, $\eta \geq 0$"),
        Line2D([], [], color=U_PLUS_COLOR, lw=4.0, alpha=0.85,
               label=r"manifold II: $q_3 = h_2(\eta)$, $\eta \leq 0$"),
        Line2D([], [], color=BODY_COLOR, lw=1.8, ls=(0, (1.5, 1.5)),
               label=r"plan, phase 1: $(q_1 + q_2)/2$"),
        Line2D([], [], color=BODY_COLOR, lw=1.8,
               label=rf"plan, phases 2-3: $u = {'+' if s > 0 else '-'}u_{{\max}}$, "
                     rf"then ${'-' if s > 0 else '+'}u_{{\max}}$"),
        *mark_handles,
    ]
    fig.legend(handles=handles, loc="outside lower center", ncols=2, fontsize=8.5)
    _angle_ticks(ax.xaxis, eta)
    _angle_ticks(ax.yaxis, np.array([ylo, yhi]))
    ax.set_xlim(-reach, reach)
    ax.set_ylim(ylo, yhi)
    ax.set_xlabel(r"$\eta = q_1 = q_2$  [rad]")
    ax.set_ylabel(r"$q_3 = \theta - \theta_r$  [rad]")
    ax.set_title(r"Reduced system in the $\eta$–$q_3$ plane  (Nam & Kim Fig. 4)", loc="left")
    return fig


@_styled
def filmstrip_figure(plan: Plan, n: int = 9) -> Figure:
    """``n`` stick-figure poses at evenly spaced times from 0 to T (the paper's Fig. 6).

    Every pose has its system COM (+) on the dashed line, the poses spaced along it just far
    enough apart not to overlap. Torso and head are dark, the arm and leg coloured as in the
    other figures, and the dots on the limbs are their CGs (the paper's point masses).
    """
    _check_plan(plan)
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or not 1 <= n <= 60:
        raise InvalidInputError(f"n must be an integer number of poses in 1..60, got {n!r}")
    n = int(n)
    params = plan.params
    times = np.linspace(0.0, plan.T, n)
    states = plan.x(times)
    poses = pose_points(params, states)
    head_r = _head_radius(params)
    head = poses["shoulder"] + head_r * _unit(states[:, 2])
    # Drawn as the video's side camera sees them: plane y is world -z (the model's torso
    # frame), so the paper's diver takes off head up and enters the water head first.
    side_view = np.array([1.0, -1.0])
    poses = {name: points * side_view for name, points in poses.items()}
    head = head * side_view
    ends = ("shoulder", "hip", "hand", "foot")
    xs = np.stack([poses[k][:, 0] for k in ends] + [head[:, 0] - head_r, head[:, 0] + head_r], 1)
    ys = np.stack([poses[k][:, 1] for k in ends] + [head[:, 1] - head_r, head[:, 1] + head_r], 1)
    left, right = -xs.min(axis=1), xs.max(axis=1)  # extents about each pose's COM (at x = 0)
    size = params.l1 + params.l2 + params.r
    gap = 0.1 * size
    step = float(np.max(right[:-1] + left[1:])) + gap if n > 1 else 0.0
    offsets = np.arange(n) * step

    x_lo, x_hi = -left[0], offsets[-1] + right[-1]
    margin = max(0.5 * gap, 0.035 * (x_hi - x_lo))  # room for the time labels at both ends
    y_lo, y_hi = float(ys.min()), float(ys.max())
    label_y = y_lo - 0.3 * gap
    bottom = label_y - 0.16 * size  # two lines of label text below the lowest pose
    top = y_hi + 0.2 * gap + 0.1 * size  # a strip above every pose for the scale bar
    # Size the figure so that the equal-aspect axes fill its width: 0.8 in for title + legend.
    width_in = 14.0
    axes_h = (width_in - 0.1) * (top - bottom) / (x_hi - x_lo + 2.0 * margin)
    fig = _new_figure((width_in, float(np.clip(axes_h + 0.8, 2.5, 8.0))))
    ax = fig.subplots()
    ax.axhline(0.0, color="#BBBBBB", lw=0.8, ls=(0, (4, 3)), zorder=0)
    tol = 1e-6 * plan.T
    for k in range(n):
        shift = np.array([offsets[k], 0.0])
        p = {name: point[k] + shift for name, point in poses.items()}
        _stick(ax, p, head[k] + shift, head_r)
        phase = min(3, 1 + int(np.searchsorted([plan.t1, plan.t2], times[k], side="right")))
        label = f"t = {times[k]:.3f} s"
        for switch, name in ((plan.t1, "t₁"), (plan.t2, "t₂")):
            if 0.0 < switch < plan.T and abs(times[k] - switch) < tol:
                label += f" = {name}"
        ax.text(offsets[k], label_y, f"{label}\nphase {phase}", ha="center", va="top",
                fontsize=8.5, color="#333333", linespacing=1.3)
    ax.set_aspect("equal")
    ax.set_xlim(x_lo - margin, x_hi + margin)
    ax.set_ylim(bottom, top)
    ax.axis("off")
    _scale_bar(ax, x_hi + margin - 1.0, top - 0.08 * size)
    sense = "clockwise" if plan.P0 > 0 else "counter-clockwise"  # as seen by the side camera
    ax.set_title(
        f"Planned motion: {n} poses, t = 0 to T = {plan.T:.3f} s  (Nam & Kim Fig. 6)",
        loc="left",
    )
    legend = [
        Line2D([], [], color=BODY_COLOR, lw=5, label="torso + head"),
        Line2D([], [], color=ARM_COLOR, lw=3, label=r"arm ($\psi_1$)"),
        Line2D([], [], color=LEG_COLOR, lw=3, label=r"leg ($\psi_2$)"),
        Line2D([], [], color=BODY_COLOR, ls="none", marker="o", ms=3.5, label="limb CG"),
        Line2D([], [], color=COM_COLOR, ls="none", marker="+", ms=8, mew=1.4,
               label="system COM (poses spaced along the line)"),
        Line2D([], [], ls="none", label=f"P0 = {plan.P0:.4g} kg m²/s: body turns {sense}"),
    ]
    fig.legend(handles=legend, loc="outside lower center", ncols=6, fontsize=8.5, frameon=False,
               handlelength=1.8, columnspacing=1.6)
    return fig


def make_figures(plan: Plan, *, result: Any = None) -> dict[str, Figure]:
    """All five figures, keyed by the names in :data:`FIGURE_NAMES`."""
    builders = _builders(plan, result)
    return {name: builders[name]() for name in FIGURE_NAMES}


def write_figures(
    plan: Plan,
    out_dir: str | os.PathLike[str],
    *,
    result: Any = None,
    formats: Iterable[str] | str = ("png",),
) -> list[Path]:
    """Write the five figures to ``out_dir/<name>.<format>`` and return their paths.

    The folder is created if missing. Each file is written to a temporary file in the same
    folder and moved into place with :func:`os.replace`, so a reader never sees a partial
    figure and a failed write leaves any earlier file untouched.

    Args:
        plan: the plan to draw.
        out_dir: output folder.
        result: optional simulated run for the states figure (see :func:`states_figure`).
        formats: any of "png", "svg" (case-insensitive, a leading dot allowed).

    Raises:
        InvalidInputError: an unsupported format, no format, or a malformed ``result``.
        OutputPathError: the folder cannot be created or a file cannot be written.
    """
    _check_plan(plan)
    fmts = _check_formats(formats)
    _result_arrays(result)  # fail before anything is written
    folder = Path(out_dir)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputPathError(
            f"cannot create the figure folder {folder}: {exc.strerror or exc}; "
            f"choose a writable folder"
        ) from None
    if not folder.is_dir():
        raise OutputPathError(f"the figure folder {folder} is not a directory")

    builders = _builders(plan, result)
    paths = []
    for name in FIGURE_NAMES:
        fig = builders[name]()
        for fmt in fmts:
            path = folder / f"{name}.{fmt}"
            _save_atomic(fig, path, fmt)
            paths.append(path)
    return paths


# --------------------------------------------------------------------------- helpers


def _builders(plan: Plan, result: Any) -> dict[str, Callable[[], Figure]]:
    return {
        "states": lambda: states_figure(plan, result),
        "controls": lambda: controls_figure(plan),
        "h_curves": lambda: h_curves_figure(plan),
        "phase_portrait": lambda: phase_portrait_figure(plan),
        "filmstrip": lambda: filmstrip_figure(plan),
    }


def _save_atomic(fig: Figure, path: Path, fmt: str) -> None:
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise OutputPathError(f"cannot write {path}: {exc.strerror or exc}") from None
    try:
        with os.fdopen(fd, "wb") as handle, matplotlib.rc_context(_STYLE):
            metadata = {"Date": None} if fmt == "svg" else None
            fig.savefig(handle, format=fmt, dpi=DPI, metadata=metadata)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as exc:
        _discard(tmp)
        raise OutputPathError(f"cannot write {path}: {exc.strerror or exc}") from exc
    except BaseException:
        _discard(tmp)
        raise


def _discard(path: str) -> None:
    with contextlib.suppress(FileNotFoundError):
        os.unlink(path)


def _check_formats(formats: Iterable[str] | str) -> tuple[str, ...]:
    if isinstance(formats, str):
        formats = (formats,)
    try:
        items = list(formats)
    except TypeError:
        raise InvalidInputError(
            f"formats must be a sequence of format names ({', '.join(FORMATS)}), got {formats!r}"
        ) from None
    out: list[str] = []
    for item in items:
        fmt = str(item).strip().lower().lstrip(".") if isinstance(item, str) else None
        if fmt not in FORMATS:
            raise InvalidInputError(
                f"unsupported figure format {item!r}; use one of {', '.join(FORMATS)}"
            )
        if fmt not in out:
            out.append(fmt)
    if not out:
        raise InvalidInputError(f"formats is empty; give at least one of {', '.join(FORMATS)}")
    return tuple(out)


def _check_plan(plan: Any) -> None:
    if not isinstance(plan, Plan):
        raise InvalidInputError(
            f"expected a Plan from gymnast_mj.plan(...), got {type(plan).__name__}"
        )


def _result_arrays(result: Any) -> dict[str, NDArray[np.float64]] | None:
    """The simulated run's t, psi1, psi2, theta as equal-length 1-D float arrays (or None)."""
    if result is None:
        return None
    arrays = {}
    for key in ("t", "psi1", "psi2", "theta"):
        if not hasattr(result, key):
            raise InvalidInputError(
                f"result must have arrays t [s], psi1, psi2, theta [rad]; it has no {key!r}"
            )
        try:
            arrays[key] = np.asarray(getattr(result, key), dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise InvalidInputError(f"result.{key} must be an array of numbers") from None
    sizes = {key: value.size for key, value in arrays.items()}
    if len(set(sizes.values())) != 1 or sizes["t"] == 0:
        raise InvalidInputError(f"result arrays must be non-empty and of equal length, got {sizes}")
    if not np.all(np.isfinite(arrays["t"])):
        raise InvalidInputError("result.t must hold finite times [s]")
    return arrays


def _reduced(plan: Plan) -> ReducedSystem:
    return ReducedSystem.at_target(
        InertiaConstants.of(plan.params), plan.xr[0], plan.xr[1], plan.P0, plan.u_max
    )


def _eta_t1(plan: Plan) -> float:
    return 0.5 * ((plan.x0[0] - plan.xr[0]) + (plan.x0[1] - plan.xr[1]))


def _time_grid(plan: Plan) -> NDArray[np.float64]:
    """A dense grid on [0, T] that contains t1 and t2 exactly."""
    return np.union1d(np.linspace(0.0, plan.T, _DENSE), [plan.t1, plan.t2])


def _new_figure(size: tuple[float, float]) -> Figure:
    fig = Figure(figsize=size, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _mark_switches(ax: Any, plan: Plan, *, labels: bool) -> None:
    """Dashed vertical lines at t1 and t2 (one line when they coincide), optionally labelled."""
    tol = 1e-9 * max(plan.T, 1.0)
    marks = []
    if plan.t1 > tol:
        marks.append((plan.t1, rf"$t_1$ = {plan.t1:.4g} s"))
    if plan.t2 - plan.t1 > tol:
        marks.append((plan.t2, rf"$t_2$ = {plan.t2:.4g} s"))
    elif marks:
        marks[-1] = (plan.t1, rf"$t_1 = t_2$ = {plan.t1:.4g} s")
    for time, label in marks:
        ax.axvline(time, **_SWITCH_STYLE)
        if labels:
            _switch_label(ax, time, label)


def _switch_label(ax: Any, where: float, label: str) -> None:
    ax.text(where, 1.0, f" {label}", transform=ax.get_xaxis_transform(), ha="left", va="top",
            fontsize=8.5, color="#555555", zorder=8,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8})


def _phase_names(ax: Any, plan: Plan) -> None:
    edges = (0.0, plan.t1, plan.t2, plan.T)
    for k in range(3):
        width = edges[k + 1] - edges[k]
        if width <= 0.0:
            continue
        text = f"phase {k + 1}" if width > 0.12 * plan.T else f"{k + 1}"
        ax.text(0.5 * (edges[k] + edges[k + 1]), 0.5, text, transform=ax.get_xaxis_transform(),
                ha="center", va="center", fontsize=9, color="#666666")


def _angle_ticks(axis: Any, values: NDArray[np.float64]) -> None:
    """Ticks at multiples of pi/4, pi/2, pi, ... (at most about nine), labelled like 5π/2."""
    finite = np.asarray(values, dtype=float)
    finite = finite[np.isfinite(finite)]
    span = float(np.ptp(finite)) if finite.size else 0.0
    step = math.pi / 4.0
    while span / step > 9.0:
        step *= 2.0
    axis.set_major_locator(MultipleLocator(step))
    axis.set_major_formatter(FuncFormatter(_pi_label))


def _pi_label(value: float, _pos: Any = None) -> str:
    frac = Fraction(round(4.0 * value / math.pi), 4)
    if frac == 0:
        return "0"
    sign = "−" if frac < 0 else ""
    num, den = abs(frac.numerator), frac.denominator
    head = "π" if num == 1 else f"{num}π"
    return f"{sign}{head}" if den == 1 else f"{sign}{head}/{den}"


def _path_arrows(ax: Any, t: NDArray[np.float64], eta: NDArray[np.float64],
                 q3: NDArray[np.float64], plan: Plan) -> None:
    """Arrowheads along the planned path, at the middle of phases 2 and 3, pointing forward."""
    for a, b in ((plan.t1, plan.t2), (plan.t2, plan.T)):
        if b - a <= 1e-9 * plan.T:
            continue
        i = int(np.searchsorted(t, 0.5 * (a + b)))
        i = min(max(i, 1), t.size - 2)
        ax.annotate("", xy=(eta[i + 1], q3[i + 1]), xytext=(eta[i - 1], q3[i - 1]),
                    arrowprops={"arrowstyle": "-|>,head_length=0.8,head_width=0.4",
                                "color": BODY_COLOR, "lw": 1.5}, zorder=5)


def _head_radius(params: GymnastParams) -> float:
    return 0.07 * (params.l1 + params.l2 + params.r)


def _stick(ax: Any, p: dict[str, NDArray[np.float64]], head: NDArray[np.float64],
           head_r: float) -> None:
    """One stick figure: head, torso, leg, arm, joints, limb CGs and the COM mark."""
    ax.add_patch(Circle(tuple(head), head_r, fc="#D0D0D0", ec=BODY_COLOR, lw=1.4, zorder=3))
    segments = (
        (("shoulder", "hip"), BODY_COLOR, 6.0, 4),
        (("hip", "foot"), LEG_COLOR, 3.2, 5),
        (("shoulder", "hand"), ARM_COLOR, 2.8, 6),
    )
    for (a, b), color, width, z in segments:
        ax.plot([p[a][0], p[b][0]], [p[a][1], p[b][1]], color=color, lw=width,
                solid_capstyle="round", zorder=z)
    for joint in ("shoulder", "hip"):
        ax.plot(*p[joint], marker="o", ms=3.4, mfc="white", mec=BODY_COLOR, mew=0.9, zorder=7)
    for cg in ("arm_cg", "leg_cg"):
        ax.plot(*p[cg], marker="o", ms=3.5, mfc=BODY_COLOR, mec="white", mew=0.6, zorder=7)
    ax.plot(*p["com"], marker="+", ms=9, mew=1.5, color=COM_COLOR, zorder=9)


def _scale_bar(ax: Any, x: float, y: float) -> None:
    """A 1 m bar whose left end is at (x, y) [m]."""
    ax.plot([x, x + 1.0], [y, y], color="#333333", lw=2.0, solid_capstyle="butt", zorder=9)
    ax.text(x + 0.5, y, "1 m", ha="center", va="bottom", fontsize=8.5, color="#333333")
