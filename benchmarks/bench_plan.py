"""Latency of plan() against a numerical shooting baseline that finds the same switch.

Run: python benchmarks/bench_plan.py [--cases 1000] [--baseline-cases 40]

The baseline integrates eq. (3) with solve_ivp (rtol 1e-10) through phases 1-3 and finds
eta(t2) for each phase-2 direction with brentq on the final body-angle error: the usual way
to get switching times without the closed form. It is slow, so it runs on a subset.
"""

from __future__ import annotations

import argparse
import math
import statistics

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from timing import median_time

from gymnast_mj import UnreachableTargetError, plan, state_derivative
from gymnast_mj.case import DIVE, Case
from gymnast_mj.sampling import reachable_random_cases


def shooting_plan(case: Case) -> float:
    """Final time T [s] found by shooting (solve_ivp + brentq), fastest direction."""
    um = case.u_max
    q = np.subtract(case.x0, case.xr)
    gap = q[1] - q[0]
    t1 = abs(gap) / (2 * um)
    u1 = np.array([math.copysign(um, gap), -math.copysign(um, gap)])

    def run(x, u, duration):
        if duration <= 0:
            return x
        sol = solve_ivp(lambda _t, y: state_derivative(case.params, y, u, case.P0),
                        (0.0, duration), x, rtol=1e-10, atol=1e-12)
        return sol.y[:, -1]

    x1 = run(np.array(case.x0, dtype=float), u1, t1)
    eta1 = 0.5 * (q[0] + q[1])
    best = math.inf
    for s in (1.0, -1.0):
        def final_error(eta_s, s=s):
            x2 = run(x1, np.array([s * um, s * um]), abs(eta_s - eta1) / um)
            x3 = run(x2, np.array([-s * um, -s * um]), abs(eta_s) / um)
            return x3[2] - case.xr[2]

        start = s * max(0.0, s * eta1)
        reach = 2 * math.pi  # widen the bracket until the error changes sign
        while reach <= 64 * math.pi and np.sign(final_error(start)) == np.sign(
                final_error(start + s * reach)):
            reach *= 2
        far = start + s * reach
        try:
            eta_s = brentq(final_error, min(start, far), max(start, far), xtol=1e-10)
        except ValueError:  # no sign change: this direction cannot reach the target
            continue
        best = min(best, t1 + (abs(eta_s - eta1) + abs(eta_s)) / um)
    if best == math.inf:
        raise UnreachableTargetError("shooting found no root")
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=1000)
    parser.add_argument("--baseline-cases", type=int, default=40)
    args = parser.parse_args()

    def plan_case(c: Case):
        return plan(c.params, c.x0, c.xr, c.P0, c.u_max)

    cases = reachable_random_cases(args.cases, seed=7)
    dive_us = median_time(lambda: plan_case(DIVE), 2000) * 1e6
    random_us = statistics.median(median_time(lambda c=c: plan_case(c), 5) for c in cases) * 1e6
    subset = cases[: args.baseline_cases]
    baseline = [median_time(lambda c=c: shooting_plan(c), 1) for c in subset]
    agreement = max(abs(shooting_plan(c) - plan_case(c).T) for c in subset[:10])
    baseline_us = statistics.median(baseline) * 1e6
    dive_baseline_us = median_time(lambda: shooting_plan(DIVE), 3) * 1e6

    print(f"plan() median latency, paper's dive:          {dive_us:10.1f} us")
    print(f"plan() median latency, {len(cases)} random cases:   {random_us:10.1f} us")
    print(f"shooting baseline median, dive:               {dive_baseline_us:10.1f} us")
    print(f"shooting baseline median, {len(subset)} random cases:  {baseline_us:10.1f} us")
    print(f"speed-up (baseline / plan), dive:             {dive_baseline_us / dive_us:10.0f} x")
    print(f"speed-up (baseline / plan), random:           {baseline_us / random_us:10.0f} x")
    print(f"largest |T_shooting - T_plan| over 10 cases:  {agreement:10.2e} s")
    target_ok = dive_us <= 50 and random_us <= 50 and baseline_us / random_us >= 100
    print(f"target (<= 50 us, >= 100x): {'met' if target_ok else 'MISSED'}")


if __name__ == "__main__":
    main()
