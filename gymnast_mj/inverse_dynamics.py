"""Joint torques that make the gymnast follow planned joint rates (analytic inverse dynamics).

With the COM at rest (no external force), the motion relative to the COM has the Lagrangian
T = 1/2 qd' A(psi) qd in q = (theta, psi1, psi2), where m0 A = S' B S, v = S qd holds the
absolute angular rates (theta_dot, theta_dot - psi1_dot, theta_dot - psi2_dot) and

    B = [[M m1 r^2 + M m2 r^2 + 4 m1 m2 r^2 + m0 J,  k6 cos psi1,          k7 cos psi2],
         [k6 cos psi1,                              k4 + m0 J1,           k8 cos(psi1 - psi2)],
         [k7 cos psi2,                              k8 cos(psi1 - psi2),  k5 + m0 J2]].

The hinge torques tau act on psi only (the body is free: no generalized force on theta), so

    A qdd + Adot qd - 1/2 [qd' dA/dq_i qd]_i = (0, tau1, tau2).

For constant joint rates (qdd = (theta_dd, 0, 0)) the first row gives theta_dd and the others
tau. A jump of the joint rates by du needs the angular impulse A (dtheta_dot, du) with
dtheta_dot fixed by momentum conservation. Units: N m for torques, N m s for impulses.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gymnast_mj.dynamics import InertiaConstants, body_rate
from gymnast_mj.params import GymnastParams

_S = np.array([[1.0, 0.0, 0.0], [1.0, -1.0, 0.0], [1.0, 0.0, -1.0]])


def mass_matrix(params: GymnastParams, psi1: ArrayLike, psi2: ArrayLike) -> NDArray[np.float64]:
    """A(psi) [kg m^2] in q = (theta, psi1, psi2), shape psi.shape + (3, 3)."""
    B = _absolute_mass_matrix(params, psi1, psi2, 0)
    return _S.T @ B @ _S / InertiaConstants.of(params).m0


def _absolute_mass_matrix(
    params: GymnastParams, psi1: ArrayLike, psi2: ArrayLike, derivative: int
) -> NDArray[np.float64]:
    """m0 * B(psi) (derivative 0) or its partial derivative in psi1 (1) or psi2 (2)."""
    k = InertiaConstants.of(params)
    p = params
    psi1, psi2 = np.broadcast_arrays(np.asarray(psi1, float), np.asarray(psi2, float))
    B = np.zeros(psi1.shape + (3, 3))
    if derivative == 0:
        B[..., 0, 0] = (p.M * (p.m1 + p.m2) + 4.0 * p.m1 * p.m2) * p.r**2 + k.m0 * p.J
        B[..., 1, 1] = k.k4 + k.m0 * p.J1
        B[..., 2, 2] = k.k5 + k.m0 * p.J2
        B[..., 0, 1] = B[..., 1, 0] = k.k6 * np.cos(psi1)
        B[..., 0, 2] = B[..., 2, 0] = k.k7 * np.cos(psi2)
        B[..., 1, 2] = B[..., 2, 1] = k.k8 * np.cos(psi1 - psi2)
    elif derivative == 1:
        B[..., 0, 1] = B[..., 1, 0] = -k.k6 * np.sin(psi1)
        B[..., 1, 2] = B[..., 2, 1] = -k.k8 * np.sin(psi1 - psi2)
    else:
        B[..., 0, 2] = B[..., 2, 0] = -k.k7 * np.sin(psi2)
        B[..., 1, 2] = B[..., 2, 1] = k.k8 * np.sin(psi1 - psi2)
    return B


def constant_rate_torque(
    params: GymnastParams, psi1: ArrayLike, psi2: ArrayLike, u: ArrayLike, P0: float
) -> NDArray[np.float64]:
    """Hinge torques (tau1, tau2) [N m] that hold the joint rates u [rad/s] constant.

    ``psi1``, ``psi2`` broadcast together; ``u`` has shape (..., 2). The body rate follows from
    the momentum P0 [kg m^2/s].
    """
    u = np.asarray(u, dtype=float)
    psi1, psi2 = np.broadcast_arrays(np.asarray(psi1, float), np.asarray(psi2, float))
    u = np.broadcast_to(u, psi1.shape + (2,))
    theta_dot = body_rate(params, psi1, psi2, u[..., 0], u[..., 1], P0)
    qd = np.stack([theta_dot, u[..., 0], u[..., 1]], axis=-1)
    m0 = InertiaConstants.of(params).m0
    A = mass_matrix(params, psi1, psi2)
    dA = [_S.T @ _absolute_mass_matrix(params, psi1, psi2, i) @ _S / m0 for i in (1, 2)]
    A_dot = dA[0] * u[..., 0, None, None] + dA[1] * u[..., 1, None, None]
    coriolis = np.einsum("...ij,...j->...i", A_dot, qd)
    centrifugal = np.stack([np.einsum("...i,...ij,...j->...", qd, d, qd) for d in dA], axis=-1)
    theta_dd = -coriolis[..., 0] / A[..., 0, 0]
    return A[..., 1:, 0] * theta_dd[..., None] + coriolis[..., 1:] - 0.5 * centrifugal


def switch_impulse(
    params: GymnastParams, psi1: float, psi2: float, u_before: ArrayLike, u_after: ArrayLike
) -> NDArray[np.float64]:
    """Angular impulses (N m s) on the two hinges that change the joint rates from u_before to
    u_after [rad/s] instantly at joint angles psi [rad], conserving the total momentum."""
    du = np.asarray(u_after, dtype=float) - np.asarray(u_before, dtype=float)
    A = mass_matrix(params, psi1, psi2)
    dtheta_dot = -(A[0, 1] * du[0] + A[0, 2] * du[1]) / A[0, 0]
    return A[1:, 0] * dtheta_dot + A[1:, 1:] @ du
