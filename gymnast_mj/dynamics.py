"""Angular-momentum conservation of the free-flying gymnast (Nam & Kim eq. 1-3, App. I-II).

Corrected against a re-derivation from first principles (see README, "The paper's typos"):
the limb inertias enter as m0*J1 and m0*J2, the leg term of ``a`` is m2 M (l2^2 + r^2), and
``c`` uses k7 cos(psi2). With m0 = M + m1 + m2 the momentum about the system COM is

    m0 P0 = (m0 Ja + a) theta_dot - (m0 J1 + b) psi1_dot - (m0 J2 + c) psi2_dot.

All functions broadcast over numpy arrays; angles in rad, rates in rad/s, P0 in kg m^2/s.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gymnast_mj.params import GymnastParams


@dataclasses.dataclass(frozen=True)
class InertiaConstants:
    """The constants k1..k8 of Appendix I together with m0 [kg] and Ja = J + J1 + J2 [kg m^2].

    k1..k5 are in kg^2 m^2 and k6..k8 in kg^2 m^2 as well (products of two masses and two
    lengths), so every momentum term below is m0 times a plain inertia.
    """

    m0: float
    Ja: float
    J1: float
    J2: float
    k1: float
    k2: float
    k3: float
    k4: float
    k5: float
    k6: float
    k7: float
    k8: float

    @classmethod
    @functools.lru_cache(maxsize=256)
    def of(cls, p: GymnastParams) -> InertiaConstants:
        """The constants for parameters ``p`` (cached: params are frozen)."""
        return cls(
            m0=p.M + p.m1 + p.m2,
            Ja=p.J + p.J1 + p.J2,
            J1=p.J1,
            J2=p.J2,
            k1=p.m1 * p.M * (p.l1**2 + p.r**2),
            k2=p.m1 * p.m2 * (p.l1**2 + p.l2**2 + 4.0 * p.r**2),
            k3=p.m2 * p.M * (p.l2**2 + p.r**2),
            k4=p.m1 * (p.M + p.m2) * p.l1**2,
            k5=p.m2 * (p.M + p.m1) * p.l2**2,
            k6=p.m1 * p.l1 * p.r * (p.M + 2.0 * p.m2),
            k7=p.m2 * p.l2 * p.r * (p.M + 2.0 * p.m1),
            k8=p.m1 * p.m2 * p.l1 * p.l2,
        )


@dataclasses.dataclass(frozen=True)
class MomentumCoefficients:
    """Coefficients of the momentum balance at a posture, each m0 times an inertia [kg^2 m^2].

    ``body = m0 Ja + a``, ``arm = m0 J1 + b``, ``leg = m0 J2 + c`` (arrays broadcast over psi).
    """

    body: NDArray[np.float64]
    arm: NDArray[np.float64]
    leg: NDArray[np.float64]


def momentum_coefficients(
    p: GymnastParams | InertiaConstants, psi1: ArrayLike, psi2: ArrayLike
) -> MomentumCoefficients:
    """Momentum coefficients at joint angles ``psi1``, ``psi2`` [rad]."""
    k = p if isinstance(p, InertiaConstants) else InertiaConstants.of(p)
    psi1 = np.asarray(psi1, dtype=float)
    psi2 = np.asarray(psi2, dtype=float)
    c1 = np.cos(psi1)
    c2 = np.cos(psi2)
    c12 = np.cos(psi1 - psi2)
    body = k.m0 * k.Ja + k.k1 + k.k2 + k.k3 + 2.0 * (k.k6 * c1 + k.k7 * c2 + k.k8 * c12)
    arm = k.m0 * k.J1 + k.k4 + k.k6 * c1 + k.k8 * c12
    leg = k.m0 * k.J2 + k.k5 + k.k7 * c2 + k.k8 * c12
    return MomentumCoefficients(body=body, arm=arm, leg=leg)


def gammas(
    p: GymnastParams | InertiaConstants, psi1: ArrayLike, psi2: ArrayLike, P0: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """gamma1 [rad/s], gamma2, gamma3 [-] of eq. (2): theta_dot = g1 + g2 psi1_dot + g3 psi2_dot."""
    k = p if isinstance(p, InertiaConstants) else InertiaConstants.of(p)
    coef = momentum_coefficients(k, psi1, psi2)
    return k.m0 * P0 / coef.body, coef.arm / coef.body, coef.leg / coef.body


def body_rate(
    p: GymnastParams | InertiaConstants,
    psi1: ArrayLike,
    psi2: ArrayLike,
    psi1_dot: ArrayLike,
    psi2_dot: ArrayLike,
    P0: float,
) -> NDArray[np.float64]:
    """Absolute body rate theta_dot [rad/s] that conserves angular momentum P0 (eq. 2)."""
    g1, g2, g3 = gammas(p, psi1, psi2, P0)
    return g1 + g2 * np.asarray(psi1_dot, dtype=float) + g3 * np.asarray(psi2_dot, dtype=float)


def angular_momentum(
    p: GymnastParams | InertiaConstants,
    psi1: ArrayLike,
    psi2: ArrayLike,
    psi1_dot: ArrayLike,
    psi2_dot: ArrayLike,
    theta_dot: ArrayLike,
) -> NDArray[np.float64]:
    """Angular momentum about the system COM [kg m^2/s] of a state with the given rates (eq. 1)."""
    k = p if isinstance(p, InertiaConstants) else InertiaConstants.of(p)
    coef = momentum_coefficients(k, psi1, psi2)
    return (
        coef.body * np.asarray(theta_dot, dtype=float)
        - coef.arm * np.asarray(psi1_dot, dtype=float)
        - coef.leg * np.asarray(psi2_dot, dtype=float)
    ) / k.m0


def state_derivative(
    p: GymnastParams | InertiaConstants, x: ArrayLike, u: ArrayLike, P0: float
) -> NDArray[np.float64]:
    """Right-hand side of eq. (3): x_dot for state x = (psi1, psi2, theta) and input u = psi_dot."""
    x = np.asarray(x, dtype=float)
    u = np.asarray(u, dtype=float)
    theta_dot = body_rate(p, x[..., 0], x[..., 1], u[..., 0], u[..., 1], P0)
    return np.stack(np.broadcast_arrays(u[..., 0], u[..., 1], theta_dot), axis=-1)

