"""Analytic inverse dynamics against MuJoCo's own dynamics of the gymnast model."""

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose

from gymnast_mj import angular_momentum, body_rate
from gymnast_mj.inverse_dynamics import constant_rate_torque, mass_matrix, switch_impulse
from gymnast_mj.model import ModelIndex, build_model
from gymnast_mj.sampling import random_params


def mujoco_state(params, psi, u, theta_dot):
    """A MuJoCo state with the COM at rest, joint rates u and body rate theta_dot."""
    model = build_model(params)
    data = mujoco.MjData(model)
    index = ModelIndex.of(model)
    data.qpos[index.joint_qpos] = psi
    data.qvel[index.joint_qvel] = u
    data.qvel[index.root_qvel.start + 5] = theta_dot  # torso z = plane normal
    mujoco.mj_forward(model, data)
    jac = np.zeros((3, model.nv))
    mujoco.mj_jacSubtreeCom(model, data, jac, index.torso_body)
    # Cancel the COM velocity with a torso translation (does not change L about the COM).
    data.qvel[index.root_qvel.start:index.root_qvel.start + 3] = 0.0
    data.qvel[index.root_qvel.start:index.root_qvel.start + 3] -= np.linalg.solve(
        jac[:, index.root_qvel.start:index.root_qvel.start + 3], jac @ data.qvel)
    data.ctrl[index.position_actuators] = psi  # servos at rest: only applied torques act
    data.ctrl[index.velocity_actuators] = u
    mujoco.mj_forward(model, data)
    return model, data, index


@pytest.mark.parametrize("seed", range(4))
def test_constant_rate_torque_gives_zero_joint_acceleration(seed):
    rng = np.random.default_rng(seed)
    params = random_params(rng)
    psi = rng.uniform(-3, 3, size=2)
    u = rng.uniform(-6, 6, size=2)
    P0 = rng.uniform(-100, 100)
    theta_dot = float(body_rate(params, psi[0], psi[1], u[0], u[1], P0))
    model, data, index = mujoco_state(params, psi, u, theta_dot)
    data.qfrc_applied[index.joint_qvel] = constant_rate_torque(params, psi[0], psi[1], u, P0)
    mujoco.mj_forward(model, data)
    assert_allclose(data.qacc[index.joint_qvel], 0.0, atol=1e-9)
    # and with a different torque the joints do accelerate (the check can fail)
    data.qfrc_applied[index.joint_qvel] += 1.0
    mujoco.mj_forward(model, data)
    assert np.max(np.abs(data.qacc[index.joint_qvel])) > 0.1


@pytest.mark.parametrize("seed", range(4))
def test_switch_impulse_changes_rates_and_keeps_momentum(seed):
    rng = np.random.default_rng(seed)
    params = random_params(rng)
    psi = rng.uniform(-3, 3, size=2)
    u_before, u_after = rng.uniform(-6, 6, size=(2, 2))
    impulse = switch_impulse(params, psi[0], psi[1], u_before, u_after)
    A = mass_matrix(params, psi[0], psi[1])
    dq = np.linalg.solve(A, np.concatenate([[0.0], impulse]))
    assert_allclose(dq[1:], u_after - u_before, atol=1e-12)
    L_before = angular_momentum(params, psi[0], psi[1], *u_before, 1.0)
    L_after = angular_momentum(params, psi[0], psi[1], *u_after, 1.0 + dq[0])
    assert L_after == pytest.approx(L_before, abs=1e-12)


def test_mass_matrix_matches_mujoco():
    """The planar block of MuJoCo's mass matrix, about the COM, equals A(psi)."""
    params = random_params(np.random.default_rng(3))
    psi = (0.7, -1.1)
    model, data, index = mujoco_state(params, psi, (0.0, 0.0), 0.0)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    # Eliminate the three translations (the COM is free): Schur complement.
    t = np.arange(index.root_qvel.start, index.root_qvel.start + 3)
    r = np.array([index.root_qvel.start + 5, *range(index.joint_qvel.start, index.joint_qvel.stop)])
    reduced = M[np.ix_(r, r)] - M[np.ix_(r, t)] @ np.linalg.solve(M[np.ix_(t, t)], M[np.ix_(t, r)])
    assert_allclose(reduced, mass_matrix(params, *psi), rtol=1e-10, atol=1e-10)
