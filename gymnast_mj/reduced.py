"""The reduced system on the surface q1 = q2 = eta (Nam & Kim eq. 11-19), in closed form.

With both joints at psi_i = psi_ir + eta moving together at u = s * u_max (s = +1 or -1), the
body-angle error q3 follows dq3/deta = 1/2 + c_s / D(eta), where

    D(eta) = W3 + W1 sin(eta) + W2 cos(eta)      (m0 times the system inertia, > 0)
    c_s    = s m0 P0 / u_max + N0 - W3 / 2
    N0     = m0 J1 + m0 J2 + k4 + k5 + 2 k8 cos(psi1r - psi2r)

so q3 = H_s(eta) + const with H_s(eta) = eta / 2 + c_s F(eta) and F(eta) = integral_0^eta dp / D(p).
``H_{-1}`` is the paper's h1 and ``H_{+1}`` its h2 (eq. 15-19, with the m0 that the paper drops
from J1, J2 restored). F has the closed form of eq. (16), made continuous across eta = +-pi,
+-3pi, ... by the branch shift of eq. (17), and it is strictly increasing, so it has a closed-form
inverse too: that inverse replaces the garbled eq. (34)-(35).
"""

from __future__ import annotations

import dataclasses
import math
from types import ModuleType
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from gymnast_mj.dynamics import InertiaConstants

Real = TypeVar("Real", float, NDArray[np.float64])


@dataclasses.dataclass(frozen=True)
class ReducedSystem:
    """Closed-form h1/h2 machinery for one target posture (psi1r, psi2r) [rad].

    Attributes:
        W1, W2, W3: coefficients of D(eta) [kg^2 m^2] (paper's W1..W3).
        N0: eta-independent part of m0 (J1 + J2) + b + c on the surface [kg^2 m^2].
        m0P0: m0 times the angular momentum [kg^2 m^2 / s].
        u_max: joint-rate bound [rad/s].

    Methods take a Python float (evaluated with ``math``, fast for the planner) or a numpy array.
    """

    W1: float
    W2: float
    W3: float
    N0: float
    m0P0: float
    u_max: float

    @classmethod
    def at_target(
        cls, k: InertiaConstants, psi1r: float, psi2r: float, P0: float, u_max: float
    ) -> ReducedSystem:
        """The reduced system about the target joint angles ``psi1r``, ``psi2r`` [rad]."""
        coupling = 2.0 * k.k8 * math.cos(psi1r - psi2r)
        return cls(
            W1=-2.0 * (k.k6 * math.sin(psi1r) + k.k7 * math.sin(psi2r)),
            W2=2.0 * (k.k6 * math.cos(psi1r) + k.k7 * math.cos(psi2r)),
            W3=k.m0 * k.Ja + k.k1 + k.k2 + k.k3 + coupling,
            N0=k.m0 * (k.J1 + k.J2) + k.k4 + k.k5 + coupling,
            m0P0=k.m0 * P0,
            u_max=u_max,
        )

    @property
    def _sqrt_discriminant(self) -> float:
        return math.sqrt(self.W3**2 - self.W1**2 - self.W2**2)

    def slope_coefficient(self, direction: Real) -> Real:
        """c_s for joint direction s = +-1: H_s(eta) = eta/2 + c_s F(eta) [kg^2 m^2]."""
        return direction * self.m0P0 / self.u_max + self.N0 - 0.5 * self.W3

    def D(self, eta: Real) -> Real:
        """D(eta) = W3 + W1 sin(eta) + W2 cos(eta) [kg^2 m^2]."""
        lib = _lib(eta)
        return self.W3 + self.W1 * lib.sin(eta) + self.W2 * lib.cos(eta)

    def F(self, eta: Real) -> Real:
        """F(eta) = integral_0^eta dp / D(p) [1 / (kg^2 m^2)], continuous for all real eta."""
        lib = _lib(eta)
        S = self._sqrt_discriminant
        branch = lib.floor(eta / (2.0 * math.pi) + 0.5)
        half = 0.5 * eta - branch * math.pi
        angle = lib.atan(((self.W3 - self.W2) * lib.tan(half) + self.W1) / S) + branch * math.pi
        return 2.0 / S * (angle - math.atan(self.W1 / S))

    def F_inverse(self, value: Real) -> Real:
        """The eta [rad] with F(eta) = value (F is strictly increasing and onto)."""
        lib = _lib(value)
        S = self._sqrt_discriminant
        angle = 0.5 * S * value + math.atan(self.W1 / S)
        branch = lib.floor(angle / math.pi + 0.5)
        tan_half = (S * lib.tan(angle - branch * math.pi) - self.W1) / (self.W3 - self.W2)
        return 2.0 * (lib.atan(tan_half) + branch * math.pi)

    def H(self, eta: Real, direction: Real) -> Real:
        """H_s(eta) [rad]: body-angle change from eta = 0 to eta moving at u = s u_max.

        ``H(eta, -1)`` is the paper's h1, ``H(eta, +1)`` its h2; both vanish at eta = 0.
        """
        return 0.5 * eta + self.slope_coefficient(direction) * self.F(eta)

    def H_integrand(self, eta: Real, direction: Real) -> Real:
        """dH_s/deta = 1/2 + c_s / D(eta) [-], the integrand of eq. (15) and (19)."""
        return 0.5 + self.slope_coefficient(direction) / self.D(eta)


def _lib(x: object) -> ModuleType:
    """``math`` for Python scalars (fast), ``numpy`` for arrays: one formula serves both."""
    return math if isinstance(x, float | int) else np
