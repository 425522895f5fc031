"""Eq. (1)-(3) against angular momentum computed directly from the geometry of Fig. 1."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gymnast_mj import GymnastParams, angular_momentum, body_rate, gammas, state_derivative
from gymnast_mj.sampling import random_params


def e(angle):
    return np.stack([np.cos(angle), np.sin(angle)], axis=-1)


def e_dot(angle, rate):
    return np.stack([-np.sin(angle), np.cos(angle)], axis=-1) * rate[..., None]


def cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def momentum_from_geometry(p: GymnastParams, psi1, psi2, theta, psi1_dot, psi2_dot, theta_dot):
    """L about the COM from CG positions and velocities (torso CG at the origin)."""
    phi1, phi2 = theta - psi1, theta - psi2
    w1, w2 = theta_dot - psi1_dot, theta_dot - psi2_dot
    pos = [0 * e(theta), p.r * e(theta) + p.l1 * e(phi1), -p.r * e(theta) - p.l2 * e(phi2)]
    vel = [0 * e(theta), p.r * e_dot(theta, theta_dot) + p.l1 * e_dot(phi1, w1),
           -p.r * e_dot(theta, theta_dot) - p.l2 * e_dot(phi2, w2)]
    masses = [p.M, p.m1, p.m2]
    m0 = sum(masses)
    com = sum(m * x for m, x in zip(masses, pos)) / m0
    vcom = sum(m * v for m, v in zip(masses, vel)) / m0
    orbital = sum(m * cross(x - com, v - vcom) for m, x, v in zip(masses, pos, vel))
    return orbital + p.J * theta_dot + p.J1 * w1 + p.J2 * w2


@pytest.mark.parametrize("seed", range(5))
def test_momentum_matches_geometry(seed):
    rng = np.random.default_rng(seed)
    p = random_params(rng)
    psi1, psi2, theta = rng.uniform(-4, 4, size=(3, 50))
    rates = rng.uniform(-6, 6, size=(3, 50))
    expected = momentum_from_geometry(p, psi1, psi2, theta, *rates)
    assert_allclose(angular_momentum(p, psi1, psi2, *rates), expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_body_rate_conserves_the_given_momentum(seed):
    rng = np.random.default_rng(seed)
    p = random_params(rng)
    psi1, psi2 = rng.uniform(-4, 4, size=(2, 50))
    u1, u2 = rng.uniform(-6, 6, size=(2, 50))
    P0 = rng.uniform(-100, 100)
    theta_dot = body_rate(p, psi1, psi2, u1, u2, P0)
    assert_allclose(momentum_from_geometry(p, psi1, psi2, 0.0, u1, u2, theta_dot), P0, rtol=1e-12)


def test_gammas_and_state_derivative_broadcast():
    p = random_params(np.random.default_rng(9))
    g1, g2, g3 = gammas(p, np.zeros((4, 2)), 0.3, 50.0)
    assert g1.shape == g2.shape == g3.shape == (4, 2)
    x = np.zeros((5, 3))
    u = np.tile([1.0, -2.0], (5, 1))
    xdot = state_derivative(p, x, u, 50.0)
    assert xdot.shape == (5, 3)
    assert_allclose(xdot[:, :2], u)
    h1, h2, h3 = gammas(p, 0.0, 0.0, 50.0)
    assert_allclose(xdot[:, 2], h1 + h2 * 1.0 + h3 * -2.0)


def test_limb_inertia_enters_with_m0():
    """The paper's eq. (2) drops m0 from J1: with J1 > 0 only the corrected form conserves L."""
    base = random_params(np.random.default_rng(4))
    p = GymnastParams(**{**base.to_dict(), "J1": 0.5})
    theta_dot = body_rate(p, 0.4, -0.2, 3.0, 0.0, 30.0)
    assert momentum_from_geometry(p, 0.4, -0.2, 0.0, 3.0, 0.0, theta_dot) == pytest.approx(30.0)
