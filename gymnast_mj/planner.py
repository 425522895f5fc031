"""The analytic two-switch bang-bang planner of Nam & Kim, for any parameters and targets.

With q = x - xr and x = (psi1, psi2, theta):

* Phase 1 (0 <= t < t1): u = (+-u_max, -+u_max) drives q1 and q2 together;
  t1 = |q2(0) - q1(0)| / (2 u_max). The body turns by a quadrature of eq. (2).
* Phase 2 (t1 <= t < t2): both joints at u = s u_max (s = +1 or -1) on the surface q1 = q2 = eta.
* Phase 3 (t2 <= t <= T): both joints at u = -s u_max back to eta = 0.

Matching the body angle of phases 2 and 3 at t2 (eq. 33) gives, with the reduced system's
H_s(eta) = eta/2 + c_s F(eta) and c_s - c_-s = 2 s m0 P0 / u_max,

    F(eta(t2)) = s u_max (H_s(eta(t1)) - q3(t1)) / (2 m0 P0),

solved in closed form by the inverse of F (strictly increasing), once for each direction s.
A direction is feasible when phase 2 moves eta away from eta(t1) in the sense s and phase 3
can return to 0 in the sense -s. The plan with the smaller T is returned.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gymnast_mj.dynamics import InertiaConstants, body_rate
from gymnast_mj.errors import InvalidInputError, UnreachableTargetError, ZeroMomentumError
from gymnast_mj.params import GymnastParams
from gymnast_mj.reduced import ReducedSystem

# Composite Gauss-Legendre rule for the phase-1 body rotation: one 16-node panel per
# PANEL_SWING_RAD of relative joint swing (psi1 - psi2 changes at 2 u_max). The integrand is
# analytic, so this is accurate to about machine precision (checked against adaptive quadrature
# in the tests).
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(16)
PANEL_SWING_RAD = 0.5

# Relative slack [-] below which a phase counts as zero-length (rounding of the inputs).
_FEASIBILITY_SLACK = 1e-12


@dataclasses.dataclass(frozen=True)
class Phase:
    """One constant-input phase: joint rates (u1, u2) [rad/s] held for t_start <= t < t_end [s]."""

    t_start: float
    t_end: float
    u1: float
    u2: float

    @property
    def duration(self) -> float:
        """t_end - t_start [s]."""
        return self.t_end - self.t_start

    def to_dict(self) -> dict[str, float]:
        """The phase as a plain dict."""
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True)
class Plan:
    """A two-switch bang-bang plan and the state it predicts.

    Attributes:
        params: body parameters the plan was made for.
        P0: angular momentum about the COM [kg m^2/s].
        u_max: joint-rate bound [rad/s].
        x0: initial state (psi1, psi2, theta) [rad].
        xr: requested target state [rad].
        t1, t2, T: switching times and final time [s].
        phases: the three phases (a phase may have zero length).
        eta_switch: common joint error q1 = q2 at t2 [rad].
        turns: whole turns j added to the target body angle (final theta = theta_r + 2 pi j).
        theta_t1: predicted absolute body angle at t1 [rad].
        alternatives: the other feasible plans (other phase-2 direction or turns), fastest first.
    """

    params: GymnastParams
    P0: float
    u_max: float
    x0: tuple[float, float, float]
    xr: tuple[float, float, float]
    t1: float
    t2: float
    T: float
    phases: tuple[Phase, Phase, Phase]
    eta_switch: float
    turns: int
    theta_t1: float
    alternatives: tuple[Plan, ...] = ()

    @functools.cached_property
    def reduced(self) -> ReducedSystem:
        """The reduced system (h1, h2 of eq. 15-19) about this plan's target joint angles."""
        k = InertiaConstants.of(self.params)
        return ReducedSystem.at_target(k, self.xr[0], self.xr[1], self.P0, self.u_max)

    @property
    def direction(self) -> int:
        """Sense s = +1 or -1 of the phase-2 joint rates."""
        return 1 if self.phases[1].u1 > 0 else -1

    @property
    def switch_times(self) -> tuple[float, float]:
        """(t1, t2) [s]."""
        return (self.t1, self.t2)

    @property
    def x_final(self) -> tuple[float, float, float]:
        """The state reached at T: xr with theta_r + 2 pi turns [rad]."""
        return (self.xr[0], self.xr[1], self.xr[2] + 2.0 * math.pi * self.turns)

    def u(self, t: ArrayLike) -> NDArray[np.float64]:
        """Planned joint rates (u1, u2) [rad/s] at times t [s], shape t.shape + (2,)."""
        t = self._checked_times(t)
        index = np.searchsorted(np.array([self.t1, self.t2]), t, side="right")
        table = np.array([[phase.u1, phase.u2] for phase in self.phases])
        return table[index]

    def x(self, t: ArrayLike) -> NDArray[np.float64]:
        """Predicted state (psi1, psi2, theta) [rad] at times t [s], shape t.shape + (3,)."""
        t = self._checked_times(t)
        red = self.reduced
        s = self.direction
        psi_r = np.array(self.xr[:2])
        theta_r = self.x_final[2]
        eta1 = 0.5 * ((self.x0[0] - self.xr[0]) + (self.x0[1] - self.xr[1]))
        q3_t1 = self.theta_t1 - theta_r
        q3_t2 = q3_t1 + float(red.H(self.eta_switch, s) - red.H(eta1, s))
        out = np.empty(t.shape + (3,))

        first = t < self.t1
        phase1 = self.phases[0]
        u1 = (phase1.u1, phase1.u2)
        out[first, :2] = np.array(self.x0[:2]) + t[first, None] * np.array(u1)
        out[first, 2] = self.x0[2] + _phase1_rotation(
            InertiaConstants.of(self.params), self.x0[:2], u1, self.P0, t[first], self.t1
        )

        second = (t >= self.t1) & (t < self.t2)
        eta = eta1 + s * self.u_max * (t[second] - self.t1)
        out[second, :2] = psi_r + eta[:, None]
        out[second, 2] = theta_r + q3_t1 + red.H(eta, s) - red.H(eta1, s)

        third = t >= self.t2
        eta = self.eta_switch - s * self.u_max * (t[third] - self.t2)
        out[third, :2] = psi_r + eta[:, None]
        out[third, 2] = theta_r + q3_t2 + red.H(eta, -s) - red.H(self.eta_switch, -s)
        return out

    def to_dict(self) -> dict[str, Any]:
        """The plan as JSON-ready data (times in s, angles in rad, rates in rad/s)."""
        return {
            "t1": self.t1,
            "t2": self.t2,
            "T": self.T,
            "phases": [phase.to_dict() for phase in self.phases],
            "eta_switch": self.eta_switch,
            "turns": self.turns,
            "direction": self.direction,
            "P0": self.P0,
            "u_max": self.u_max,
            "x0": list(self.x0),
            "xr": list(self.xr),
            "x_final": list(self.x_final),
            "params": self.params.to_dict(),
            "alternatives": [
                {"t1": a.t1, "t2": a.t2, "T": a.T, "direction": a.direction, "turns": a.turns}
                for a in self.alternatives
            ],
        }

    def _checked_times(self, t: ArrayLike) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=float)
        slack = 1e-12 * max(self.T, 1.0)
        if not np.all(np.isfinite(t)) or np.any(t < -slack) or np.any(t > self.T + slack):
            raise InvalidInputError(
                f"times must lie in [0, T] = [0, {self.T:.6g}] s; got values in "
                f"[{np.min(t):.6g}, {np.max(t):.6g}]"
            )
        return np.clip(t, 0.0, self.T)


def plan(
    params: GymnastParams,
    x0: Sequence[float],
    xr: Sequence[float],
    P0: float,
    u_max: float,
    *,
    extra_turns: int = 0,
) -> Plan:
    """Plan the two-switch bang-bang motion from x0 to xr (Nam & Kim, sections 3-4).

    Args:
        params: body parameters.
        x0: initial state (psi1, psi2, theta) [rad].
        xr: target state (psi1, psi2, theta) [rad].
        P0: angular momentum about the COM [kg m^2/s], nonzero.
        u_max: joint-rate bound [rad/s], > 0.
        extra_turns: also try body targets theta_r + 2 pi j for |j| <= extra_turns and return
            the fastest plan (the paper's 2 pi shift).

    Raises:
        InvalidInputError: non-finite states, u_max <= 0, negative extra_turns.
        ZeroMomentumError: P0 == 0.
        UnreachableTargetError: neither phase-2 direction reaches the target.
    """
    if not isinstance(params, GymnastParams):
        raise InvalidInputError(f"params must be a GymnastParams, got {type(params).__name__}")
    x0 = _state("x0", x0)
    xr = _state("xr", xr)
    P0 = _finite("P0 [kg m^2/s]", P0)
    if P0 == 0.0:
        raise ZeroMomentumError(
            "P0 = 0: with no angular momentum the bang-bang scheme's out-and-back swing gives "
            "zero net body rotation, so it cannot reach a new body angle; give a nonzero P0"
        )
    u_max = _finite("u_max [rad/s]", u_max)
    if u_max <= 0.0:
        raise InvalidInputError(f"u_max is the joint-rate bound and must be > 0 rad/s, got {u_max}")
    if isinstance(extra_turns, bool) or not isinstance(extra_turns, int) or extra_turns < 0:
        raise InvalidInputError(f"extra_turns must be an integer >= 0, got {extra_turns!r}")

    k = InertiaConstants.of(params)
    q1, q2 = x0[0] - xr[0], x0[1] - xr[1]
    gap = q2 - q1
    if abs(gap) <= _FEASIBILITY_SLACK * (1.0 + abs(q1) + abs(q2)):
        gap = 0.0  # equal up to rounding: no phase 1
    sense = math.copysign(1.0, gap) if gap != 0.0 else 0.0
    u_phase1 = (sense * u_max, -sense * u_max)
    t1 = abs(gap) / (2.0 * u_max)
    eta1 = 0.5 * (q1 + q2)
    theta_t1 = x0[2] + float(_phase1_rotation(k, x0[:2], u_phase1, P0, np.array(t1), t1))
    red = ReducedSystem.at_target(k, xr[0], xr[1], P0, u_max)

    candidates = []  # (T, direction s, eta(t2), turns j), one per feasible branch
    for j in range(-extra_turns, extra_turns + 1):
        q3_t1 = theta_t1 - (xr[2] + 2.0 * math.pi * j)
        for s in (1.0, -1.0):
            eta_s = red.F_inverse(s * u_max * (red.H(eta1, s) - q3_t1) / (2.0 * red.m0P0))
            lower = max(s * eta1, 0.0)  # s * eta_s must reach this: phase 2 goes +s, phase 3 -s
            if s * eta_s < lower - _FEASIBILITY_SLACK * (1.0 + abs(eta1) + abs(eta_s)):
                continue
            eta_s = s * max(s * eta_s, lower)
            candidates.append((t1 + (abs(eta_s - eta1) + abs(eta_s)) / u_max, s, eta_s, j))
    if not candidates:
        raise UnreachableTargetError(_unreachable_message(red, eta1, theta_t1, xr[2], P0, u_max))

    candidates.sort(key=lambda c: c[0])
    plans = [
        _make_plan(params, P0, u_max, x0, xr, t1, u_phase1, s, eta_s, eta1, j, theta_t1, ())
        for _, s, eta_s, j in candidates[1:]
    ]
    _, s, eta_s, j = candidates[0]
    return _make_plan(params, P0, u_max, x0, xr, t1, u_phase1, s, eta_s, eta1, j, theta_t1,
                      tuple(plans))


def _make_plan(
    params: GymnastParams,
    P0: float,
    u_max: float,
    x0: tuple[float, float, float],
    xr: tuple[float, float, float],
    t1: float,
    u_phase1: tuple[float, float],
    s: float,
    eta_s: float,
    eta1: float,
    turns: int,
    theta_t1: float,
    alternatives: tuple[Plan, ...],
) -> Plan:
    t2 = t1 + abs(eta_s - eta1) / u_max
    T = t2 + abs(eta_s) / u_max
    rate = s * u_max
    phases = (
        Phase(0.0, t1, u_phase1[0], u_phase1[1]),
        Phase(t1, t2, rate, rate),
        Phase(t2, T, -rate, -rate),
    )
    return Plan(params, P0, u_max, x0, xr, t1, t2, T, phases, eta_s, turns, theta_t1,
                alternatives)


def _phase1_rotation(
    k: InertiaConstants,
    psi0: Sequence[float],
    u: Sequence[float],
    P0: float,
    t: NDArray[np.float64],
    t_phase: float,
) -> NDArray[np.float64]:
    """Body rotation theta(t) - theta(0) [rad] under joint rates u held for 0 <= t <= t_phase."""
    swing = 2.0 * abs(u[0]) * t_phase
    fractions, weights = _composite_rule(max(1, math.ceil(swing / PANEL_SWING_RAD)))
    times = np.asarray(t, dtype=float)[..., None] * fractions
    rate = body_rate(k, psi0[0] + u[0] * times, psi0[1] + u[1] * times, u[0], u[1], P0)
    return np.asarray(t, dtype=float) * (rate @ weights)


@functools.lru_cache(maxsize=64)
def _composite_rule(panels: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Nodes in [0, 1] and weights of a composite Gauss-Legendre rule with ``panels`` panels."""
    edges = np.arange(panels)[:, None]
    fractions = ((edges + 0.5 * (_GL_NODES + 1.0)) / panels).ravel()
    return fractions, np.tile(_GL_WEIGHTS, panels) / (2.0 * panels)


def _unreachable_message(
    red: ReducedSystem, eta1: float, theta_t1: float, theta_r: float, P0: float, u_max: float
) -> str:
    """Explain which body rotations phases 2 and 3 can add and how to reach the target."""
    needed = theta_r - theta_t1
    extremes = []
    for s in (1.0, -1.0):
        eta_min = s * max(0.0, s * eta1)  # the shortest swing allowed in direction s
        extremes.append(float(red.H(eta_min, s) - red.H(eta1, s) - red.H(eta_min, -s)))
    if P0 > 0:
        bound, relation = min(extremes), "at least"
        turns_needed = math.ceil((bound - needed) / (2.0 * math.pi))
    else:
        bound, relation = max(extremes), "at most"
        turns_needed = math.ceil((needed - bound) / (2.0 * math.pi))
    return (
        f"target theta_r = {theta_r:.6g} rad is unreachable: after phase 1 the body must still "
        f"turn {needed:.6g} rad, but with P0 = {P0:.6g} kg m^2/s and u_max = {u_max:.6g} rad/s "
        f"phases 2-3 always turn it by {relation} {bound:.6g} rad (it keeps spinning with P0). "
        f"Aim that far on, raise u_max, or pass extra_turns >= {max(turns_needed, 1)} "
        f"(--extra-turns) to allow whole extra turns"
    )


def _finite(name: str, value: Any) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise InvalidInputError(f"{name} must be finite, got {value!r}")
    return number


def _state(name: str, values: Any) -> tuple[float, float, float]:
    try:
        items = list(values)
    except TypeError:
        raise InvalidInputError(
            f"{name} must be three angles (psi1, psi2, theta) in rad, got {values!r}"
        ) from None
    if len(items) != 3:
        raise InvalidInputError(
            f"{name} must be three angles (psi1, psi2, theta) in rad, got {len(items)} values"
        )
    labels = ("psi1", "psi2", "theta")
    return tuple(_finite(f"{name}.{label} [rad]", v) for label, v in zip(labels, items))  # type: ignore[return-value]
