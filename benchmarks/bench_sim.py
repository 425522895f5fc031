"""Speed and convergence of the MuJoCo verification of the paper's dive.

Run: python benchmarks/bench_sim.py

Prints (1) the median wall time of simulate(plan) at defaults against a bare mj_step loop of
the same length and settings, (2) final error and model error as the timestep halves,
(3) the same as the servo gains grow, with and without feed-forward, and (4) the momentum
drift of Euler, implicitfast and RK4 at equal timestep: why the defaults are what they are.
"""

from __future__ import annotations

import warnings

import mujoco
import numpy as np
from timing import median_time

from gymnast_mj import plan
from gymnast_mj.case import DIVE
from gymnast_mj.model import build_model
from gymnast_mj.simulate import DEFAULT_BANDWIDTH, DEFAULT_TIMESTEP, default_gains, simulate


def row(label: str, result) -> str:
    final = np.max(np.abs(result.final_error))
    return (f"{label:<28} {final:10.2e} {result.model_error:10.2e} "
            f"{result.momentum_drift:10.2e} {result.max_theta_deviation:10.2e}")


def main() -> None:
    p = plan(DIVE.params, DIVE.x0, DIVE.xr, DIVE.P0, DIVE.u_max)
    result = simulate(p)
    steps = result.t.size - 1

    model = build_model(p.params, timestep=DEFAULT_TIMESTEP, integrator="RK4")
    data = mujoco.MjData(model)

    def bare_loop() -> None:
        mujoco.mj_resetData(model, data)
        for _ in range(steps):
            mujoco.mj_step(model, data)

    sim_ms = median_time(lambda: simulate(p)) * 1e3
    bare_ms = median_time(bare_loop) * 1e3
    print("== wall time, paper's dive at defaults (RK4, <= 0.5 ms, feed-forward + servos)")
    print(f"simulate(plan) median:            {sim_ms:8.1f} ms  ({steps} steps, target <= 100 ms)")
    print(f"bare mj_step loop, same steps:    {bare_ms:8.1f} ms")
    print(f"ratio simulate / bare loop:       {sim_ms / bare_ms:8.2f}")

    header = f"{'':<28} {'final err':>10} {'model err':>10} {'L drift':>10} {'max dtheta':>10}"
    print("\n== timestep halving (RK4, default gains)")
    print(header)
    for dt in (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4):
        print(row(f"timestep {dt:g} s", simulate(p, timestep=dt)))

    print(f"\n== servo bandwidth (RK4, {DEFAULT_TIMESTEP:g} s), default {DEFAULT_BANDWIDTH:g}")
    print(header)
    for feedforward in (True, False):
        for bandwidth in (10.0, 20.0, 30.0, 50.0, 100.0, 200.0):
            gains = default_gains(p.params, p.x0[:2], bandwidth)
            label = f"{bandwidth:g} rad/s, ff {'on' if feedforward else 'off'}"
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                print(row(label, simulate(p, gains=gains, feedforward=feedforward)))

    print("\n== integrators at equal timestep (default gains)")
    print(header)
    for dt in (1e-3, 5e-4):
        for integrator in ("Euler", "implicitfast", "RK4"):
            print(row(f"{integrator} {dt:g} s", simulate(p, timestep=dt, integrator=integrator)))


if __name__ == "__main__":
    main()
