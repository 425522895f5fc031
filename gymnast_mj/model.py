"""The MuJoCo model of the gymnast: build it from :class:`GymnastParams`, read parameters back.

The structure lives in ``models/gymnast/gymnast.xml`` (scene: ``scene.xml``); this module only
rewrites the numbers the parameters own (masses, inertias, CG offsets, joint offsets, servo
gains) and rescales the massless visual geoms to match. This is the only place besides the
simulation and rendering modules that imports :mod:`mujoco`.

Conventions (fixed by the XML, see ``models/gymnast/README.md``): the motion plane is the world
x-z plane with normal world +y; the torso's x axis is its body axis (shoulder at +r, hip at -r)
and its z axis is the plane normal; theta is the torso's rotation about its own z axis from the
qpos0 orientation; the hinges turn about (0, 0, -1), so a limb's absolute angle is
theta - psi. In-plane coordinates of a world point p are (p_x, -p_z).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from gymnast_mj.errors import InvalidInputError, InvalidParametersError, ModelMismatchError
from gymnast_mj.params import GymnastParams

MODELS_DIR: Path = Path(__file__).resolve().parent.parent / "models" / "gymnast"
"""Folder holding the MJCF files (repository root ``models/gymnast``)."""
GYMNAST_XML: Path = MODELS_DIR / "gymnast.xml"
"""The gymnast alone (bodies, joints, actuators, sensors)."""
SCENE_XML: Path = MODELS_DIR / "scene.xml"
"""The gymnast with backdrop, lights and the ``side`` camera."""

TORSO_QUAT0: tuple[float, float, float, float] = (math.sqrt(0.5), -math.sqrt(0.5), 0.0, 0.0)
"""Torso orientation at theta = 0 (w, x, y, z): -90 deg about world x."""
PLANE_NORMAL: tuple[float, float, float] = (0.0, 1.0, 0.0)
"""World direction of the plane normal (the torso z axis)."""
PLANE_AXES: tuple[tuple[float, float, float], tuple[float, float, float]] = (
    (1.0, 0.0, 0.0),
    (0.0, 0.0, -1.0),
)
"""World directions of the in-plane axes (torso x and y at theta = 0)."""

HINGE_AXIS: tuple[float, float, float] = (0.0, 0.0, -1.0)
"""Local axis of both hinges."""

INTEGRATORS: dict[str, mujoco.mjtIntegrator] = {
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
}
"""Integrator names accepted by :func:`build_model` (matched case-insensitively)."""

JOINTS: tuple[str, str] = ("shoulder", "hip")
POSITION_ACTUATORS: tuple[str, str] = ("shoulder_position", "hip_position")
VELOCITY_ACTUATORS: tuple[str, str] = ("shoulder_velocity", "hip_velocity")
TORQUE_ACTUATORS: tuple[str, str] = ("shoulder_torque", "hip_torque")
SENSORS: tuple[str, ...] = (
    "angmom",
    "com_linvel",
    "com",
    "shoulder_actuator_torque",
    "hip_actuator_torque",
)


@dataclasses.dataclass(frozen=True)
class ServoGains:
    """Joint servo gains, (shoulder, hip).

    Attributes:
        kp: position-servo stiffness [N m/rad].
        kv: velocity-servo damping [N m s/rad].
    """

    kp: tuple[float, float]
    kv: tuple[float, float]

    def __post_init__(self) -> None:
        for name in ("kp", "kv"):
            object.__setattr__(
                self, name, _positive_pair(f"ServoGains.{name}", getattr(self, name))
            )


def _positive_pair(name: str, value: object) -> tuple[float, float]:
    try:
        pair = tuple(float(v) for v in value)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"{name} must be two numbers (shoulder, hip), got {value!r}"
        ) from None
    if len(pair) != 2:
        raise InvalidInputError(f"{name} must be two numbers (shoulder, hip), got {value!r}")
    for joint, v in zip(JOINTS, pair, strict=True):
        if not (math.isfinite(v) and v > 0.0):
            raise InvalidInputError(f"{name} for the {joint} must be finite and > 0, got {v!r}")
    return pair  # type: ignore[return-value]


def build_spec(params: GymnastParams, *, scene: bool = False) -> mujoco.MjSpec:
    """The MJCF spec of ``gymnast.xml`` (or ``scene.xml``) with ``params`` written in.

    Sets the three bodies' masses [kg], isotropic inertias [kg m^2] and CG offsets [m], the
    joint offsets +-r [m], and moves the visual geoms and sites so the picture matches: limb
    geoms scale along the limb with l1 or l2; torso geoms between the joints scale with r and
    those beyond them (neck, head) keep their distance from the nearest joint. With
    ``scene``, COM-tracking cameras and lights (and the viewer's ``statistic``) are moved to stay
    centred on the straight-layout COM and scaled with the body's reach.
    """
    if not isinstance(params, GymnastParams):
        raise InvalidParametersError(f"params must be GymnastParams, got {type(params).__name__}")
    for name in ("J", "J1", "J2"):
        if getattr(params, name) <= mujoco.mjMINVAL:
            raise InvalidParametersError(
                f"GymnastParams.{name} = {getattr(params, name)}: MuJoCo needs every moving body's "
                f"inertia > {mujoco.mjMINVAL} kg m^2; use a small positive value such as 1e-6"
            )
    spec = mujoco.MjSpec.from_file(str(SCENE_XML if scene else GYMNAST_XML))
    torso, arm, leg = (_spec_body(spec, name) for name in ("torso", "arm", "leg"))
    r_xml, l1_xml, l2_xml = float(arm.pos[0]), float(arm.ipos[0]), -float(leg.ipos[0])
    if min(r_xml, l1_xml, l2_xml) <= 0.0:
        raise ModelMismatchError(
            f"{GYMNAST_XML}: expected the shoulder and arm CG at +x and the leg CG at -x, "
            f"got r={r_xml}, l1={l1_xml}, l2={l2_xml}"
        )

    def torso_x(x: float) -> float:
        if abs(x) <= r_xml:
            return x * params.r / r_xml
        return x + math.copysign(params.r - r_xml, x)

    _remap_x(torso, torso_x)
    _remap_x(arm, lambda x: x * params.l1 / l1_xml)
    _remap_x(leg, lambda x: x * params.l2 / l2_xml)
    if scene:
        xml = GymnastParams(
            M=torso.mass,
            J=1.0,
            m1=arm.mass,
            l1=l1_xml,
            J1=1.0,
            m2=leg.mass,
            l2=l2_xml,
            J2=1.0,
            r=r_xml,
        )
        _refit_views(spec, np.asarray(torso.pos, dtype=float), xml, params)

    for body, mass, inertia, cg, joint in (
        (torso, params.M, params.J, 0.0, None),
        (arm, params.m1, params.J1, params.l1, params.r),
        (leg, params.m2, params.J2, -params.l2, -params.r),
    ):
        body.mass = mass
        body.inertia = [inertia, inertia, inertia]
        body.ipos = [cg, 0.0, 0.0]
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        if joint is not None:
            body.pos = [joint, 0.0, 0.0]
    return spec


def _straight_com(p: GymnastParams) -> float:
    """Torso-x coordinate [m] of the system COM in the straight layout (psi = 0)."""
    return (p.m1 * (p.r + p.l1) - p.m2 * (p.r + p.l2)) / p.total_mass


def _reach(p: GymnastParams) -> float:
    """Distance [m] from the straight-layout COM to the farther of fingertips and toes."""
    com = _straight_com(p)
    return max(p.r + 2.0 * p.l1 - com, p.r + 2.0 * p.l2 + com)


def _refit_views(
    spec: mujoco.MjSpec, origin: NDArray[np.float64], xml: GymnastParams, params: GymnastParams
) -> None:
    """Keep COM-tracking cameras and lights centred on the COM and framing the whole body."""
    axis = np.asarray(PLANE_AXES[0])
    com_xml = origin + _straight_com(xml) * axis
    com_new = origin + _straight_com(params) * axis
    scale = _reach(params) / _reach(xml)
    for element in [*spec.worldbody.cameras, *spec.worldbody.lights]:
        if element.mode == mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM:
            element.pos = com_new + scale * (np.asarray(element.pos, dtype=float) - com_xml)
    spec.stat.center = com_new + (np.asarray(spec.stat.center, dtype=float) - com_xml)
    spec.stat.extent = scale * spec.stat.extent


def _spec_body(spec: mujoco.MjSpec, name: str) -> mujoco.MjsBody:
    body = spec.body(name)
    if body is None:
        raise ModelMismatchError(f"the gymnast MJCF has no body named {name!r}")
    return body


def _remap_x(body: mujoco.MjsBody, fn: Callable[[float], float]) -> None:
    """Apply ``fn`` to the body-x coordinate of the body's own geoms and sites."""
    for element in [*body.geoms, *body.sites]:
        element.pos[0] = fn(float(element.pos[0]))
        fromto = element.fromto
        if not math.isnan(fromto[0]):
            fromto[0] = fn(float(fromto[0]))
            fromto[3] = fn(float(fromto[3]))


def integrator_enum(name: str) -> mujoco.mjtIntegrator:
    """The MuJoCo integrator called ``name`` (one of ``INTEGRATORS``, any case)."""
    for key, value in INTEGRATORS.items():
        if key.lower() == str(name).lower():
            return value
    raise InvalidInputError(f"unknown integrator {name!r} (use one of {', '.join(INTEGRATORS)})")


def build_model(
    params: GymnastParams,
    *,
    scene: bool = False,
    gains: ServoGains | None = None,
    timestep: float | None = None,
    integrator: str | None = None,
) -> mujoco.MjModel:
    """Compile the gymnast for ``params``.

    Args:
        params: body parameters.
        scene: compile ``scene.xml`` (backdrop, lights, ``side`` camera) instead of the bare model.
        gains: servo gains; None keeps the XML's placeholders. Position servos get kp and no
            damping of their own, velocity servos kv.
        timestep: simulation step [s]; None keeps the XML's 0.5 ms.
        integrator: one of ``INTEGRATORS`` ("RK4", "implicitfast", "Euler", "implicit");
            None keeps the XML's RK4.
    """
    if gains is not None and not isinstance(gains, ServoGains):
        raise InvalidInputError(f"gains must be ServoGains or None, got {type(gains).__name__}")
    if timestep is not None:
        try:
            timestep = float(timestep)
        except (TypeError, ValueError):
            raise InvalidInputError(
                f"timestep must be a number of seconds, got {timestep!r}"
            ) from None
        if not (math.isfinite(timestep) and timestep > 0.0):
            raise InvalidInputError(f"timestep must be finite and > 0 s, got {timestep!r}")
    mj_integrator = None if integrator is None else integrator_enum(integrator)

    spec = build_spec(params, scene=scene)
    if gains is not None:
        for name, kp in zip(POSITION_ACTUATORS, gains.kp, strict=True):
            _spec_actuator(spec, name).set_to_position(kp=kp, kv=0.0)
        for name, kv in zip(VELOCITY_ACTUATORS, gains.kv, strict=True):
            _spec_actuator(spec, name).set_to_velocity(kv=kv)
    model = spec.compile()
    if timestep is not None:
        model.opt.timestep = timestep
    if mj_integrator is not None:
        model.opt.integrator = mj_integrator
    return model


def _spec_actuator(spec: mujoco.MjSpec, name: str) -> mujoco.MjsActuator:
    actuator = spec.actuator(name)
    if actuator is None:
        raise ModelMismatchError(f"the gymnast MJCF has no actuator named {name!r}")
    return actuator


def params_from_model(model: mujoco.MjModel) -> GymnastParams:
    """The body parameters of a compiled gymnast model.

    Reads masses [kg], inertias about the plane normal [kg m^2], the CG offsets l1, l2 and the
    joint offset r [m]. Raises :class:`ModelMismatchError` if the model is not a planar
    torso-arm-leg gymnast in this package's conventions (names, hinge axes, on-axis CGs,
    shoulder and hip at +-r).
    """
    index = ModelIndex.of(model)
    torso, arm, leg = index.torso_body, index.arm_body, index.leg_body
    for body, name in ((arm, "arm"), (leg, "leg")):
        if model.body_parentid[body] != torso:
            raise ModelMismatchError(f"body {name!r} must be a child of 'torso'")
    for joint in JOINTS:
        jid = _id(model, mujoco.mjtObj.mjOBJ_JOINT, joint)
        if model.jnt_type[jid] != mujoco.mjtJoint.mjJNT_HINGE:
            raise ModelMismatchError(f"joint {joint!r} must be a hinge")
        if not np.allclose(model.jnt_axis[jid], HINGE_AXIS, atol=1e-12):
            raise ModelMismatchError(
                f"joint {joint!r} axis is {model.jnt_axis[jid].tolist()}, "
                f"expected {list(HINGE_AXIS)}"
            )
        if not np.allclose(model.jnt_pos[jid], 0.0, atol=1e-12):
            raise ModelMismatchError(f"joint {joint!r} must sit at its body origin")
    quat = model.body_quat[torso]
    if abs(abs(float(np.dot(quat, TORSO_QUAT0))) - 1.0) > 1e-9:
        raise ModelMismatchError(
            f"torso quat is {quat.tolist()}, expected {list(TORSO_QUAT0)} (plane normal world +y)"
        )

    def on_axis(vector: NDArray[np.float64], what: str) -> float:
        if abs(vector[1]) > 1e-12 or abs(vector[2]) > 1e-12:
            raise ModelMismatchError(f"{what} must lie on the body x axis, got {vector.tolist()}")
        return float(vector[0])

    for body, name in ((arm, "arm"), (leg, "leg")):
        if not np.allclose(model.body_quat[body], (1.0, 0.0, 0.0, 0.0), atol=1e-12):
            raise ModelMismatchError(f"body {name!r} must not be rotated relative to the torso")
    if on_axis(model.body_ipos[torso], "torso CG") != 0.0:
        raise ModelMismatchError("the torso CG must be the torso body origin")
    r = on_axis(model.body_pos[arm], "shoulder")
    r_hip = -on_axis(model.body_pos[leg], "hip")
    if not math.isclose(r, r_hip, rel_tol=1e-12, abs_tol=1e-15):
        raise ModelMismatchError(
            f"shoulder (+{r}) and hip (-{r_hip}) must be equally far from the CG"
        )
    return GymnastParams(
        M=float(model.body_mass[torso]),
        J=_planar_inertia(model, torso, "torso"),
        m1=float(model.body_mass[arm]),
        l1=on_axis(model.body_ipos[arm], "arm CG"),
        J1=_planar_inertia(model, arm, "arm"),
        m2=float(model.body_mass[leg]),
        l2=-on_axis(model.body_ipos[leg], "leg CG"),
        J2=_planar_inertia(model, leg, "leg"),
        r=r,
    )


def _planar_inertia(model: mujoco.MjModel, body: int, name: str) -> float:
    """Inertia about the body z axis [kg m^2], checking z is a principal axis."""
    inertia = model.body_inertia[body]
    if np.array_equal(model.body_iquat[body], (1.0, 0.0, 0.0, 0.0)):
        return float(inertia[2])
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, model.body_iquat[body])
    rot = rot.reshape(3, 3)
    tensor = rot @ np.diag(inertia) @ rot.T
    if max(abs(tensor[0, 2]), abs(tensor[1, 2])) > 1e-9 * float(np.trace(tensor)):
        raise ModelMismatchError(
            f"body {name!r}: the plane normal (body z) must be a principal axis"
        )
    return float(tensor[2, 2])


def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
    index = mujoco.mj_name2id(model, kind, name)
    if index < 0:
        what = kind.name.removeprefix("mjOBJ_").lower()
        raise ModelMismatchError(f"the model has no {what} named {name!r}")
    return int(index)


@dataclasses.dataclass(frozen=True)
class ModelIndex:
    """Addresses of the named elements of a compiled gymnast model.

    ``root_qpos`` covers the free joint's position [m] and quaternion; ``root_qvel`` its world
    linear velocity of the torso origin [m/s] and its angular velocity in the torso frame
    [rad/s] (angular z = theta_dot). ``joint_qpos``/``joint_qvel`` and the actuator fields are
    slices over (shoulder, hip), usable directly as numpy indices (``data.ctrl[ix.torque]``);
    sensor fields are slices into ``data.sensordata``. ``angmom`` is the angular momentum about
    the COM in world axes, so the planner's P0 is its y component (plane normal).
    """

    torso_body: int
    arm_body: int
    leg_body: int
    root_qpos: slice
    root_qvel: slice
    shoulder_qpos: int
    hip_qpos: int
    shoulder_qvel: int
    hip_qvel: int
    joint_qpos: slice
    joint_qvel: slice
    position_actuators: slice
    velocity_actuators: slice
    torque_actuators: slice
    angmom: slice
    com_linvel: slice
    com: slice
    shoulder_actuator_torque: slice
    hip_actuator_torque: slice

    @classmethod
    def of(cls, model: mujoco.MjModel) -> ModelIndex:
        """Look every named element up; :class:`ModelMismatchError` if one is missing."""
        body = {n: _id(model, mujoco.mjtObj.mjOBJ_BODY, n) for n in ("torso", "arm", "leg")}
        root = _id(model, mujoco.mjtObj.mjOBJ_JOINT, "root")
        if (
            model.jnt_type[root] != mujoco.mjtJoint.mjJNT_FREE
            or model.jnt_bodyid[root] != body["torso"]
        ):
            raise ModelMismatchError("joint 'root' must be the torso's free joint")
        joints = {n: _id(model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in JOINTS}

        def pair(first: int, second: int, what: str) -> slice:
            if second != first + 1:
                raise ModelMismatchError(f"the {what} must be adjacent, shoulder before hip")
            return slice(first, first + 2)

        def actuators(names: tuple[str, str]) -> slice:
            ids = [_id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in names]
            return pair(*ids, " and ".join(names) + " actuators")

        qpos = [int(model.jnt_qposadr[joints[n]]) for n in JOINTS]
        qvel = [int(model.jnt_dofadr[joints[n]]) for n in JOINTS]

        sensors = {}
        for name in SENSORS:
            sid = _id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
            adr = int(model.sensor_adr[sid])
            sensors[name] = slice(adr, adr + int(model.sensor_dim[sid]))
        qadr, vadr = int(model.jnt_qposadr[root]), int(model.jnt_dofadr[root])
        return cls(
            torso_body=body["torso"],
            arm_body=body["arm"],
            leg_body=body["leg"],
            root_qpos=slice(qadr, qadr + 7),
            root_qvel=slice(vadr, vadr + 6),
            shoulder_qpos=qpos[0],
            hip_qpos=qpos[1],
            shoulder_qvel=qvel[0],
            hip_qvel=qvel[1],
            joint_qpos=pair(*qpos, "shoulder and hip qpos"),
            joint_qvel=pair(*qvel, "shoulder and hip dofs"),
            position_actuators=actuators(POSITION_ACTUATORS),
            velocity_actuators=actuators(VELOCITY_ACTUATORS),
            torque_actuators=actuators(TORQUE_ACTUATORS),
            **sensors,
        )


def torso_quat(theta: float) -> NDArray[np.float64]:
    """Free-joint quaternion (w, x, y, z) of the torso at body angle ``theta`` [rad]."""
    q = np.empty(4)
    half = 0.5 * float(theta)
    mujoco.mju_mulQuat(
        q, np.asarray(TORSO_QUAT0), np.array([math.cos(half), 0.0, 0.0, math.sin(half)])
    )
    return q


def torso_angle(quat: ArrayLike) -> float:
    """Body angle theta [rad] in (-pi, pi] of a planar torso quaternion (w, x, y, z)."""
    q0_inv = np.empty(4)
    mujoco.mju_negQuat(q0_inv, np.asarray(TORSO_QUAT0))
    rel = np.empty(4)
    mujoco.mju_mulQuat(rel, q0_inv, np.asarray(quat, dtype=float))
    return math.atan2(2.0 * rel[0] * rel[3], rel[0] ** 2 - rel[3] ** 2)


def to_plane(points: ArrayLike) -> NDArray[np.float64]:
    """In-plane coordinates (along torso x, y at theta = 0) [m] of world points (..., 3)."""
    p = np.asarray(points, dtype=float)
    return np.stack((p[..., 0], -p[..., 2]), axis=-1)
