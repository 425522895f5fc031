"""Verify a plan in MuJoCo: the gymnast floats free and is driven only through its hinges.

Actuation (all three actuator kinds on both hinges, as in ``models/gymnast/gymnast.xml``):

* feed-forward torque (motor): the analytic inverse dynamics of the planned motion
  (:mod:`gymnast_mj.inverse_dynamics`), so the servos only correct residuals;
* position servo: the planned joint angles; velocity servo: the planned joint rates.

Controls are held over each step (MuJoCo applies ctrl as zero-order hold, also inside RK4),
so each is evaluated at the step's midpoint. A bang-bang switch cannot happen inside a
physical step: each switch gets one step of its own centred on it, during which the torque
adds the impulse that changes the rates (impulse / step). Around it the steps are sized so
that each phase holds a whole number of them (at most ``timestep`` long).

Defaults: RK4 at 0.5 ms. RK4 because the first-order integrators (Euler, implicit,
implicitfast) let the angular momentum drift by O(timestep) (see benchmarks/bench_sim.py).
"""

from __future__ import annotations

import copy
import dataclasses
import math

import mujoco
import numpy as np
from mujoco import rollout
from numpy.typing import NDArray

from gymnast_mj.dynamics import body_rate
from gymnast_mj.errors import InvalidInputError, ModelMismatchError
from gymnast_mj.inverse_dynamics import constant_rate_torque, mass_matrix, switch_impulse
from gymnast_mj.model import (
    PLANE_NORMAL,
    TORSO_QUAT0,
    ModelIndex,
    ServoGains,
    build_model,
    integrator_enum,
    params_from_model,
)
from gymnast_mj.params import GymnastParams
from gymnast_mj.planner import Plan
from gymnast_mj.result import SimResult

DEFAULT_TIMESTEP = 5e-4
"""Largest simulation step [s]."""
DEFAULT_INTEGRATOR = "RK4"
DEFAULT_BANDWIDTH = 30.0
"""Servo natural frequency [rad/s], critically damped, of the default gains (bench_sim.py)."""

SWITCH_SUBSTEPS = 8
"""Steps the switch window is split into: its impulse-sized torque needs small RK4 steps."""

_GL4_NODES, _GL4_WEIGHTS = np.polynomial.legendre.leggauss(4)


@dataclasses.dataclass(frozen=True)
class _Segment:
    """``steps`` equal steps of ``dt`` [s] from ``t_start``; ``switch`` indexes a switch or -1."""

    t_start: float
    steps: int
    dt: float
    switch: int = -1


def default_gains(
    params: GymnastParams,
    psi: tuple[float, float] = (0.0, 0.0),
    bandwidth: float = DEFAULT_BANDWIDTH,
) -> ServoGains:
    """Critically damped servo gains for natural frequency ``bandwidth`` [rad/s].

    Each joint's inertia is the one it feels with everything else free, 1 / (A^-1)_ii of the
    planar mass matrix at joint angles ``psi`` [rad] (much less than the limb's own inertia
    about the joint: the torso recoils).
    """
    if not (math.isfinite(bandwidth) and bandwidth > 0):
        raise InvalidInputError(f"servo bandwidth must be finite and > 0 rad/s, got {bandwidth!r}")
    inertia = 1.0 / np.diag(np.linalg.inv(mass_matrix(params, psi[0], psi[1])))[1:]
    return ServoGains(
        kp=tuple(i * bandwidth**2 for i in inertia), kv=tuple(2.0 * i * bandwidth for i in inertia)
    )


def simulate(
    plan: Plan,
    *,
    timestep: float = DEFAULT_TIMESTEP,
    integrator: str = DEFAULT_INTEGRATOR,
    gains: ServoGains | None = None,
    feedforward: bool = True,
    model: mujoco.MjModel | None = None,
) -> SimResult:
    """Simulate ``plan`` in MuJoCo and record what happened.

    Args:
        plan: the plan to follow.
        timestep: largest step [s]; phases and switches are aligned to steps.
        integrator: "RK4" (default), "implicitfast", "implicit" or "Euler".
        gains: servo gains; default :func:`default_gains` at 200 rad/s.
        feedforward: add the inverse-dynamics torque and switch impulses (default True).
        model: a compiled gymnast model to use (its parameters must equal the plan's);
            default: built from ``plan.params``.

    Raises:
        InvalidInputError: bad timestep, integrator or gains.
        ModelMismatchError: ``model`` does not describe the plan's gymnast.
    """
    if not isinstance(plan, Plan):
        raise InvalidInputError(f"simulate needs a Plan, got {type(plan).__name__}")
    gains = gains or default_gains(plan.params, plan.x0[:2])
    if model is None:
        model = build_model(plan.params, gains=gains, timestep=timestep, integrator=integrator)
    else:
        _check_model_fits(model, plan.params)
        model = _with_settings(model, gains, timestep, integrator)
    index = ModelIndex.of(model)
    data = mujoco.MjData(model)
    _set_initial_state(model, data, index, plan)

    segments, switches = _schedule(plan, timestep)
    controls = [_segment_controls(plan, seg, switches, feedforward) for seg in segments]
    states, sensors = _run(model, data, segments, controls)
    warnings = int(sum(warning.number for warning in data.warning))

    nq = model.nq
    qpos, qvel = states[:, 1 : 1 + nq], states[:, 1 + nq : 1 + nq + model.nv]
    t = states[:, 0]
    theta, tilt = _plane_angle(qpos[:, index.root_qpos][:, 3:7], plan.x0[2])
    psi = qpos[:, index.joint_qpos]
    psi_dot = qvel[:, index.joint_qvel]
    torque = np.concatenate(
        [sensors[:, index.shoulder_actuator_torque], sensors[:, index.hip_actuator_torque]], axis=1
    )
    mass = float(np.sum(model.body_mass))
    return SimResult(
        t=t,
        psi1=psi[:, 0],
        psi2=psi[:, 1],
        psi1_dot=psi_dot[:, 0],
        psi2_dot=psi_dot[:, 1],
        theta=theta,
        x_plan=plan.x(np.clip(t, 0.0, plan.T)),
        theta_model=_theta_along(plan.params, plan.P0, t, psi, psi_dot, theta[0]),
        torque=torque,
        angular_momentum=sensors[:, index.angmom],
        linear_momentum=mass * sensors[:, index.com_linvel],
        tilt=tilt,
        x_final=np.array(plan.x_final),
        P0=plan.P0,
        switch_times=(plan.t1, plan.t2),
        settings={
            "timestep": timestep,
            "integrator": integrator,
            "kp": list(gains.kp),
            "kv": list(gains.kv),
            "feedforward": feedforward,
            "mujoco_warnings": warnings,
        },
        plan=plan.to_dict(),
    )


def _check_model_fits(model: mujoco.MjModel, params: GymnastParams) -> None:
    found = params_from_model(model)
    wrong = [
        f"{name} (plan {a:g}, model {b:g})"
        for name, a, b in zip(params.to_dict(), params.to_dict().values(), found.to_dict().values())
        if not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    ]
    if wrong:
        raise ModelMismatchError(
            "the model does not fit the plan's parameters: "
            + ", ".join(wrong)
            + "; build it with gymnast_mj.model.build_model(plan.params)"
        )


def _with_settings(
    model: mujoco.MjModel, gains: ServoGains, timestep: float, integrator: str
) -> mujoco.MjModel:
    """A copy of a caller's model with these servo gains, timestep and integrator."""
    model = copy.deepcopy(model)
    index = ModelIndex.of(model)
    for actuator, kp in zip(range(model.nu)[index.position_actuators], gains.kp):
        model.actuator_gainprm[actuator, 0] = kp
        model.actuator_biasprm[actuator, 1:3] = (-kp, 0.0)
    for actuator, kv in zip(range(model.nu)[index.velocity_actuators], gains.kv):
        model.actuator_gainprm[actuator, 0] = kv
        model.actuator_biasprm[actuator, 1:3] = (0.0, -kv)
    model.opt.timestep = timestep
    model.opt.integrator = integrator_enum(integrator)
    return model


def _set_initial_state(
    model: mujoco.MjModel, data: mujoco.MjData, index: ModelIndex, plan: Plan
) -> None:
    """x0, hinge rates u(0), and free-joint velocities giving zero linear momentum and L = P0."""
    mujoco.mj_resetData(model, data)
    half = 0.5 * plan.x0[2]
    quat = np.empty(4)
    mujoco.mju_mulQuat(
        quat, np.array(TORSO_QUAT0), np.array([math.cos(half), 0, 0, math.sin(half)])
    )
    data.qpos[index.root_qpos] = [0, 0, 0, *quat]
    data.qpos[index.joint_qpos] = plan.x0[:2]
    mujoco.mj_forward(model, data)
    data.qpos[index.root_qpos.start : index.root_qpos.start + 3] -= data.subtree_com[
        index.torso_body
    ]

    data.qvel[:] = 0.0
    data.qvel[index.joint_qvel] = plan.u(0.0)
    mujoco.mj_forward(model, data)
    H = np.zeros((3, model.nv))
    J = np.zeros((3, model.nv))
    mujoco.mj_angmomMat(model, data, H, index.torso_body)
    mujoco.mj_jacSubtreeCom(model, data, J, index.torso_body)
    system = np.vstack([J, H])
    free = np.arange(index.root_qvel.start, index.root_qvel.stop)
    momentum = plan.P0 * np.array(PLANE_NORMAL)
    rhs = (
        np.concatenate([np.zeros(3), momentum])
        - system[:, index.joint_qvel] @ data.qvel[index.joint_qvel]
    )
    data.qvel[free] = np.linalg.solve(system[:, free], rhs)
    mujoco.mj_forward(model, data)
    mujoco.mj_subtreeVel(model, data)
    L = data.subtree_angmom[index.torso_body]
    if np.linalg.norm(L - momentum) > 1e-10 * abs(plan.P0):
        raise ModelMismatchError(f"could not set the initial momentum: L = {L}, want {momentum}")


def _schedule(
    plan: Plan, timestep: float
) -> tuple[list[_Segment], list[tuple[float, float, int, int]]]:
    """Steps covering [0, T]: one centred step per switch, whole numbers of steps between.

    Returns the segments and the switches as (time, width, phase before, phase after).
    """
    if not (math.isfinite(timestep) and timestep > 0):
        raise InvalidInputError(f"timestep must be finite and > 0 s, got {timestep!r}")
    phases = [i for i, ph in enumerate(plan.phases) if ph.duration > 0.0]
    switches = []
    for before, after in zip(phases[:-1], phases[1:]):
        width = min(timestep, plan.phases[before].duration, plan.phases[after].duration)
        switches.append((plan.phases[before].t_end, width, before, after))
    segments: list[_Segment] = []
    cursor = 0.0
    for number, (time, width, _, _) in enumerate([*switches, (plan.T, 0.0, -1, -1)]):
        gap = (time - 0.5 * width) - cursor
        if gap > 1e-12 * max(plan.T, 1.0):
            steps = max(1, math.ceil(gap / timestep - 1e-9))
            segments.append(_Segment(cursor, steps, gap / steps))
        if width > 0:
            segments.append(
                _Segment(time - 0.5 * width, SWITCH_SUBSTEPS, width / SWITCH_SUBSTEPS, number)
            )
        cursor = time + 0.5 * width
    return segments, switches


def _segment_controls(
    plan: Plan, seg: _Segment, switches: list, feedforward: bool
) -> NDArray[np.float64]:
    """ctrl rows (position x2, velocity x2, torque x2) for each step of a segment."""
    ctrl = np.zeros((seg.steps, 6))
    if seg.switch >= 0:
        time, width, before, after = switches[seg.switch]
        u_before = np.array([plan.phases[before].u1, plan.phases[before].u2])
        u_after = np.array([plan.phases[after].u1, plan.phases[after].u2])
        psi = plan.x(time)[:2]
        # Targets follow the realized ramp (rates change linearly across the window): its
        # mean rate, and its mean position, which lies (u_after - u_before) width / 6 past the
        # plan's corner.
        ctrl[:, 0:2] = psi + (u_after - u_before) * width / 6.0
        ctrl[:, 2:4] = 0.5 * (u_before + u_after)
        if feedforward:
            impulse = switch_impulse(plan.params, psi[0], psi[1], u_before, u_after)
            hold = 0.5 * (
                constant_rate_torque(plan.params, psi[0], psi[1], u_before, plan.P0)
                + constant_rate_torque(plan.params, psi[0], psi[1], u_after, plan.P0)
            )
            ctrl[:, 4:6] = impulse / width + hold
        return ctrl
    t_mid = np.clip(seg.t_start + seg.dt * (np.arange(seg.steps) + 0.5), 0.0, plan.T)
    x = plan.x(t_mid)
    u = plan.u(t_mid)
    ctrl[:, 0:2] = x[:, :2]
    ctrl[:, 2:4] = u
    if feedforward:
        ctrl[:, 4:6] = constant_rate_torque(plan.params, x[:, 0], x[:, 1], u, plan.P0)
    return ctrl


def _run(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    segments: list[_Segment],
    controls: list[NDArray[np.float64]],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Roll the segments out; returns states and sensor values at every step boundary."""
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    states, sensors = [state[None]], []
    for seg, ctrl in zip(segments, controls):
        model.opt.timestep = seg.dt
        out_state, out_sensor = rollout.rollout(model, data, states[-1][-1][None], ctrl[None])
        states.append(out_state[0])
        sensors.append(out_sensor[0])
    # Sensors are computed at the start of each step; add the final state's.
    mujoco.mj_setState(model, data, states[-1][-1], spec)
    data.ctrl[:] = controls[-1][-1]
    mujoco.mj_forward(model, data)
    sensors.append(data.sensordata[None].copy())
    return np.concatenate(states), np.concatenate(sensors)


def _plane_angle(
    quats: NDArray[np.float64], theta0: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unwrapped body angle theta [rad] (continuing from theta0) and out-of-plane tilt [rad]."""
    w0, x0, y0, z0 = TORSO_QUAT0
    w, x, y, z = quats.T
    # rel = conj(q0) * q
    rw = w0 * w + x0 * x + y0 * y + z0 * z
    rx = w0 * x - x0 * w - y0 * z + z0 * y
    ry = w0 * y + x0 * z - y0 * w - z0 * x
    rz = w0 * z - x0 * y + y0 * x - z0 * w
    theta = np.unwrap(2.0 * np.arctan2(rz, rw))  # also removes the q / -q double cover
    theta += 2.0 * np.pi * np.round((theta0 - theta[0]) / (2.0 * np.pi))
    tilt = 2.0 * np.arctan2(np.hypot(rx, ry), np.hypot(rw, rz))
    return theta, tilt


def _theta_along(
    params: GymnastParams,
    P0: float,
    t: NDArray[np.float64],
    psi: NDArray[np.float64],
    psi_dot: NDArray[np.float64],
    theta0: float,
) -> NDArray[np.float64]:
    """theta(t) [rad] from eq. (3) along the sampled joint motion.

    Within each step psi(t) is the cubic Hermite interpolant of the sampled angles and rates
    (exact for the near-quadratic motion of a constant-torque step), and eq. (3) is
    integrated over it with 4-point Gauss-Legendre.
    """
    h = np.diff(t)[:, None, None]
    s = 0.5 * (_GL4_NODES + 1.0)[None, :, None]
    p0, p1 = psi[:-1, None, :], psi[1:, None, :]
    v0, v1 = psi_dot[:-1, None, :] * h, psi_dot[1:, None, :] * h
    pos = (
        (2 * s**3 - 3 * s**2 + 1) * p0
        + (s**3 - 2 * s**2 + s) * v0
        + (3 * s**2 - 2 * s**3) * p1
        + (s**3 - s**2) * v1
    )
    vel = (
        (6 * s**2 - 6 * s) * (p0 - p1) + (3 * s**2 - 4 * s + 1) * v0 + (3 * s**2 - 2 * s) * v1
    ) / h
    rate = body_rate(params, pos[..., 0], pos[..., 1], vel[..., 0], vel[..., 1], P0)
    increments = 0.5 * h[:, 0, 0] * (rate @ _GL4_WEIGHTS)
    return theta0 + np.concatenate([[0.0], np.cumsum(increments)])
