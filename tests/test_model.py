"""The MJCF model: parameters in and out, conventions, and clean stepping."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose

from gymnast_mj import angular_momentum
from gymnast_mj.case import DIVE_PARAMS
from gymnast_mj.errors import InvalidInputError, InvalidParametersError, ModelMismatchError
from gymnast_mj.model import (
    GYMNAST_XML,
    SCENE_XML,
    TORSO_QUAT0,
    ModelIndex,
    ServoGains,
    build_model,
    build_spec,
    params_from_model,
    to_plane,
    torso_angle,
    torso_quat,
)
from gymnast_mj.params import GymnastParams

OTHER_PARAMS = [
    GymnastParams(M=30.0, J=0.8, m1=6.0, l1=0.3, J1=0.01, m2=12.0, l2=0.45, J2=0.02, r=0.25),
    GymnastParams(M=52.5, J=2.25, m1=7.5, l1=0.42, J1=0.11, m2=21.0, l2=0.55, J2=0.37, r=0.31),
]
ALL_PARAMS = [DIVE_PARAMS, *OTHER_PARAMS]


def e(angle: float) -> np.ndarray:
    return np.array([math.cos(angle), math.sin(angle)])


@pytest.mark.parametrize("params", ALL_PARAMS)
def test_compiled_model_holds_the_parameters(params: GymnastParams) -> None:
    model = build_model(params)
    ix = ModelIndex.of(model)
    t, a, g = ix.torso_body, ix.arm_body, ix.leg_body
    assert_allclose(model.body_mass[[t, a, g]], [params.M, params.m1, params.m2])
    assert_allclose(model.body_inertia[[t, a, g], 2], [params.J, params.J1, params.J2])
    assert_allclose(model.body_ipos[t], [0.0, 0.0, 0.0])
    assert_allclose(model.body_ipos[a], [params.l1, 0.0, 0.0])
    assert_allclose(model.body_ipos[g], [-params.l2, 0.0, 0.0])
    assert_allclose(model.body_pos[a], [params.r, 0.0, 0.0])
    assert_allclose(model.body_pos[g], [-params.r, 0.0, 0.0])
    assert params_from_model(model) == params


@pytest.mark.parametrize("params", ALL_PARAMS)
def test_scene_model_holds_the_parameters(params: GymnastParams) -> None:
    assert params_from_model(build_model(params, scene=True)) == params


@pytest.mark.parametrize("params", ALL_PARAMS)
def test_side_camera_is_centred_on_the_com(params: GymnastParams) -> None:
    model = build_model(params, scene=True)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    camera = data.camera("side")
    assert_allclose(camera.xpos[[0, 2]], data.subtree_com[1, [0, 2]], atol=1e-9)
    assert_allclose(camera.xmat.reshape(3, 3)[:, 2], [0.0, -1.0, 0.0], atol=1e-9)


def test_checked_in_xml_is_the_dive_preset() -> None:
    assert params_from_model(mujoco.MjModel.from_xml_path(str(GYMNAST_XML))) == DIVE_PARAMS
    assert params_from_model(mujoco.MjModel.from_xml_path(str(SCENE_XML))) == DIVE_PARAMS


@pytest.mark.parametrize("path", [GYMNAST_XML, SCENE_XML])
def test_xml_loads_and_steps_without_warnings(path) -> None:
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    data.qvel[:] = np.linspace(-1.0, 1.0, model.nv)
    data.ctrl[:] = 1.0
    for _ in range(100):
        mujoco.mj_step(model, data)
    assert all(data.warning[i].number == 0 for i in range(len(data.warning)))
    assert np.all(np.isfinite(data.qpos))


def test_options_and_conventions() -> None:
    model = mujoco.MjModel.from_xml_path(str(GYMNAST_XML))
    assert_allclose(model.opt.gravity, [0.0, 0.0, 0.0])
    assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert model.opt.timestep == pytest.approx(0.0005)
    assert np.all(model.geom_contype == 0) and np.all(model.geom_conaffinity == 0)
    ix = ModelIndex.of(model)
    for name in ("shoulder", "hip"):
        joint = model.joint(name)
        assert joint.type[0] == mujoco.mjtJoint.mjJNT_HINGE
        assert_allclose(joint.axis, [0.0, 0.0, -1.0])
        assert joint.damping[0] == 0.0 and joint.armature[0] == 0.0
        assert joint.frictionloss[0] == 0.0 and not joint.limited[0]
    assert_allclose(model.body_quat[ix.torso_body], TORSO_QUAT0, atol=1e-8)
    assert_allclose(model.qpos0[ix.root_qpos], [0, 0, 0, *TORSO_QUAT0], atol=1e-8)
    assert not model.actuator_ctrllimited.any() and not model.actuator_forcelimited.any()
    assert [model.actuator(i).name for i in range(model.nu)] == [
        "shoulder_position",
        "hip_position",
        "shoulder_velocity",
        "hip_velocity",
        "shoulder_torque",
        "hip_torque",
    ]


def test_visual_geoms_are_massless_and_match_the_limbs() -> None:
    params = OTHER_PARAMS[0]
    model = build_model(params)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert np.all(model.geom_group == 2)
    ix = ModelIndex.of(model)
    for body, length in ((ix.arm_body, 2 * params.l1), (ix.leg_body, -2 * params.l2)):
        geoms = np.flatnonzero(model.geom_bodyid == body)
        ends = [
            model.geom_pos[i, 0]
            for i in geoms
            if model.geom_type[i] == mujoco.mjtGeom.mjGEOM_SPHERE
        ]
        assert_allclose(ends, length)
    head = model.geom("head")
    assert head.pos[0] > params.r


@pytest.mark.parametrize("params", [DIVE_PARAMS, OTHER_PARAMS[1]])
def test_limb_cgs_follow_the_sign_convention(params: GymnastParams) -> None:
    model = build_model(params)
    data = mujoco.MjData(model)
    ix = ModelIndex.of(model)
    rng = np.random.default_rng(7)
    for _ in range(5):
        theta, psi1, psi2 = rng.uniform(-4.0, 4.0, size=3)
        origin = rng.normal(size=3)
        data.qpos[ix.root_qpos] = [*origin, *torso_quat(theta)]
        data.qpos[ix.shoulder_qpos] = psi1
        data.qpos[ix.hip_qpos] = psi2
        mujoco.mj_kinematics(model, data)
        base = to_plane(origin)
        assert_allclose(to_plane(data.xipos[ix.torso_body]), base, atol=1e-12)
        arm = base + params.r * e(theta) + params.l1 * e(theta - psi1)
        leg = base - params.r * e(theta) - params.l2 * e(theta - psi2)
        assert_allclose(to_plane(data.xipos[ix.arm_body]), arm, atol=1e-12)
        assert_allclose(to_plane(data.xipos[ix.leg_body]), leg, atol=1e-12)
        assert_allclose(data.xipos[1:, 1], origin[1], atol=1e-12)
        assert torso_angle(data.xquat[ix.torso_body]) == pytest.approx(
            math.remainder(theta, 2 * math.pi), abs=1e-12
        )


def test_angmom_sensor_is_the_planner_momentum() -> None:
    model = build_model(DIVE_PARAMS)
    data = mujoco.MjData(model)
    ix = ModelIndex.of(model)
    rng = np.random.default_rng(3)
    for _ in range(5):
        theta, psi1, psi2, dtheta, dpsi1, dpsi2 = rng.uniform(-3.0, 3.0, size=6)
        data.qpos[ix.root_qpos] = [0.0, 0.0, 0.0, *torso_quat(theta)]
        data.qpos[ix.joint_qpos] = [psi1, psi2]
        data.qvel[ix.root_qvel] = [*rng.normal(size=3), 0.0, 0.0, dtheta]
        data.qvel[ix.joint_qvel] = [dpsi1, dpsi2]
        mujoco.mj_forward(model, data)
        expected = angular_momentum(DIVE_PARAMS, psi1, psi2, dpsi1, dpsi2, dtheta)
        assert_allclose(data.sensordata[ix.angmom], [0.0, expected, 0.0], atol=1e-10)


def test_sensors_work_in_rollout() -> None:
    from mujoco import rollout

    model = build_model(DIVE_PARAMS)
    data = mujoco.MjData(model)
    ix = ModelIndex.of(model)
    data.qvel[ix.shoulder_qvel] = 1.0
    mujoco.mj_forward(model, data)
    kind = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(model, kind))
    mujoco.mj_getState(model, data, state, kind)
    control = np.zeros((1, 50, model.nu))
    control[..., ix.torque_actuators] = [5.0, -3.0]
    _, sensors = rollout.rollout(model, data, state[None], control)
    start = np.broadcast_to(sensors[0, :1, ix.angmom], (50, 3))
    assert sensors.shape == (1, 50, model.nsensordata)
    assert np.all(np.isfinite(sensors))
    # Internal torques leave the angular momentum unchanged.
    assert_allclose(sensors[0, :, ix.angmom], start, atol=1e-9)


def test_gains_timestep_and_integrator_are_applied() -> None:
    gains = ServoGains(kp=(300.0, 400.0), kv=(20.0, 30.0))
    model = build_model(DIVE_PARAMS, gains=gains, timestep=1e-4, integrator="implicitfast")
    ix = ModelIndex.of(model)
    assert_allclose(model.actuator_gainprm[ix.position_actuators, 0], gains.kp)
    assert_allclose(model.actuator_biasprm[ix.position_actuators, 1], [-300.0, -400.0])
    assert_allclose(model.actuator_biasprm[ix.position_actuators, 2], 0.0)
    assert_allclose(model.actuator_gainprm[ix.velocity_actuators, 0], gains.kv)
    assert_allclose(model.actuator_biasprm[ix.velocity_actuators, 2], [-20.0, -30.0])
    assert_allclose(model.actuator_gainprm[ix.torque_actuators, 0], 1.0)
    assert model.opt.timestep == 1e-4
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"gains": (1.0, 2.0)}, "ServoGains"),
        ({"timestep": 0.0}, "timestep"),
        ({"timestep": -1e-3}, "timestep"),
        ({"timestep": math.nan}, "timestep"),
        ({"timestep": "fast"}, "timestep"),
        ({"integrator": "leapfrog"}, "leapfrog"),
    ],
)
def test_bad_build_inputs_raise(kwargs, match) -> None:
    with pytest.raises(InvalidInputError, match=match):
        build_model(DIVE_PARAMS, **kwargs)


@pytest.mark.parametrize(
    ("kp", "kv"),
    [
        ((-1.0, 1.0), (1.0, 1.0)),
        ((1.0, 0.0), (1.0, 1.0)),
        ((1.0, 1.0), (math.inf, 1.0)),
        ((1.0,), (1.0, 1.0)),
        ((1.0, 1.0), "fast"),
    ],
)
def test_bad_gains_raise(kp, kv) -> None:
    with pytest.raises(InvalidInputError):
        ServoGains(kp=kp, kv=kv)


def test_zero_inertia_is_refused() -> None:
    params = GymnastParams(**{**DIVE_PARAMS.to_dict(), "J1": 0.0})
    with pytest.raises(InvalidParametersError, match="J1"):
        build_spec(params)


def test_params_from_model_rejects_other_structures() -> None:
    spec = build_spec(DIVE_PARAMS)
    spec.body("leg").pos = [-0.2, 0.0, 0.0]
    with pytest.raises(ModelMismatchError, match="equally far"):
        params_from_model(spec.compile())
    spec = build_spec(DIVE_PARAMS)
    spec.joint("hip").axis = [0.0, 0.0, 1.0]
    with pytest.raises(ModelMismatchError, match="axis"):
        params_from_model(spec.compile())
    spec = build_spec(DIVE_PARAMS)
    spec.body("arm").name = "limb"
    with pytest.raises(ModelMismatchError, match="arm"):
        params_from_model(spec.compile())


def test_torso_quat_round_trip() -> None:
    assert_allclose(torso_quat(0.0), TORSO_QUAT0)
    for theta in np.linspace(-3.0, 3.0, 7):
        assert torso_angle(torso_quat(theta)) == pytest.approx(theta, abs=1e-12)
