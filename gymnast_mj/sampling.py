"""Random planning cases in plausible human ranges, for tests, benchmarks and sweeps."""

from __future__ import annotations

import math

import numpy as np

from gymnast_mj.case import Case
from gymnast_mj.errors import UnreachableTargetError
from gymnast_mj.params import GymnastParams
from gymnast_mj.planner import plan

# (low, high) for each parameter, SI units.
PARAM_RANGES: dict[str, tuple[float, float]] = {
    "M": (25.0, 60.0),
    "J": (0.3, 3.0),
    "m1": (4.0, 15.0),
    "l1": (0.25, 0.7),
    "J1": (0.001, 0.5),
    "m2": (8.0, 25.0),
    "l2": (0.4, 1.0),
    "J2": (0.001, 1.0),
    "r": (0.08, 0.3),
}


def random_params(rng: np.random.Generator) -> GymnastParams:
    """Parameters drawn uniformly from :data:`PARAM_RANGES`."""
    return GymnastParams(**{name: rng.uniform(lo, hi) for name, (lo, hi) in PARAM_RANGES.items()})


def random_case(rng: np.random.Generator) -> Case:
    """A random case: either sign of P0, nonzero target joint angles, 0.5 to 3 body turns.

    The target body angle lies ahead of theta0 in the sense of P0 (where a spinning body can
    go); some draws are still unreachable, see :func:`reachable_random_cases`.
    """
    sign = rng.choice([-1.0, 1.0])
    x0 = tuple(rng.uniform(-math.pi, math.pi, size=3))
    xr = (
        rng.choice([-1.0, 1.0]) * rng.uniform(0.05, 1.5),
        rng.choice([-1.0, 1.0]) * rng.uniform(0.05, 1.5),
        x0[2] + sign * rng.uniform(math.pi, 6.0 * math.pi),
    )
    return Case(
        params=random_params(rng),
        P0=sign * rng.uniform(20.0, 120.0),
        u_max=rng.uniform(2.0, 8.0),
        x0=x0,
        xr=xr,
    )


def reachable_random_cases(count: int, seed: int = 0) -> list[Case]:
    """``count`` random cases that the planner can reach, drawn reproducibly from ``seed``."""
    rng = np.random.default_rng(seed)
    cases: list[Case] = []
    while len(cases) < count:
        case = random_case(rng)
        try:
            plan(case.params, case.x0, case.xr, case.P0, case.u_max)
        except UnreachableTargetError:
            continue
        cases.append(case)
    return cases
