"""MuJoCo as the judge: simulated plans end where the planner says (dm_control lqr_test style)."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gymnast_mj import GymnastParams, InvalidInputError, ModelMismatchError, plan
from gymnast_mj.case import DIVE
from gymnast_mj.model import ServoGains, build_model
from gymnast_mj.result import Tolerances
from gymnast_mj.sampling import reachable_random_cases
from gymnast_mj.simulate import _schedule, default_gains, simulate

TOL = Tolerances()
RANDOM_CASES = reachable_random_cases(30, seed=99)


@pytest.fixture(scope="module")
def dive_result(dive_plan):
    return simulate(dive_plan)


def test_dive_final_state(dive_result, dive_plan):
    assert_allclose(dive_result.x[-1], dive_plan.x_final, atol=1e-5, rtol=0)
    assert dive_result.t[-1] == pytest.approx(dive_plan.T, abs=1e-12)


def test_dive_agreement_and_conservation(dive_result):
    assert dive_result.max_theta_deviation <= TOL.max_theta_deviation
    assert dive_result.model_error <= TOL.model_error
    assert dive_result.momentum_drift <= TOL.momentum_drift
    assert dive_result.max_tilt <= TOL.tilt
    assert dive_result.max_linear_momentum <= 1e-6
    assert dive_result.passed()


def test_initial_momentum_is_P0_about_the_plane_normal(dive_result, dive_plan):
    assert_allclose(dive_result.angular_momentum[0], [0.0, dive_plan.P0, 0.0], atol=1e-10 * 70)
    assert_allclose(dive_result.linear_momentum[0], 0.0, atol=1e-10)


def test_joints_follow_the_bang_bang_plan(dive_result, dive_plan):
    """Outside the switch windows the joints track the plan.

    Residuals, measured and understood: a rate error of ~3e-3 rad/s right after a switch
    (the impulse is computed at the corner posture; 0.04 % of the 8 rad/s jump), decaying at
    the servo bandwidth, plus a ~2e-4 rad/s ripple from holding the feed-forward torque over
    each step; the angles stay within ~1.4e-5 rad.
    """
    outside = np.ones_like(dive_result.t, dtype=bool)
    for t_switch in dive_plan.switch_times:
        outside &= np.abs(dive_result.t - t_switch) > 5e-4
    planned = dive_plan.x(dive_result.t[outside])
    rates = dive_plan.u(dive_result.t[outside])
    assert_allclose(dive_result.psi1[outside], planned[:, 0], atol=5e-5, rtol=0)
    assert_allclose(dive_result.psi2[outside], planned[:, 1], atol=5e-5, rtol=0)
    assert_allclose(dive_result.psi1_dot[outside], rates[:, 0], atol=5e-3, rtol=0)
    assert_allclose(dive_result.psi2_dot[outside], rates[:, 1], atol=5e-3, rtol=0)


@pytest.mark.parametrize("case", RANDOM_CASES, ids=[f"case{i}" for i in range(len(RANDOM_CASES))])
def test_random_cases_meet_every_bound(case):
    p = plan(case.params, case.x0, case.xr, case.P0, case.u_max)
    result = simulate(p)
    failed = [(c.name, c.value) for c in result.checks(TOL) if not c.passed]
    assert not failed


def test_random_cases_are_varied():
    plans = [plan(c.params, c.x0, c.xr, c.P0, c.u_max) for c in RANDOM_CASES]
    assert {math.copysign(1, c.P0) for c in RANDOM_CASES} == {-1, 1}
    assert any(abs(p.eta_switch) > math.pi for p in plans)


def test_without_feedforward_the_servo_lag_shows(dive_plan, dive_result):
    """Feed-forward is what makes the final error small: the comparison can fail."""
    lagging = simulate(dive_plan, feedforward=False)
    assert np.max(np.abs(lagging.final_error)) > 100 * np.max(np.abs(dive_result.final_error))


def test_first_order_integrator_drifts(dive_plan):
    """Euler/implicitfast lose momentum at O(timestep): the conservation check catches it."""
    result = simulate(dive_plan, integrator="implicitfast")
    assert result.momentum_drift > TOL.momentum_drift


def test_schedule_puts_switches_mid_step(dive_plan):
    segments, switches = _schedule(dive_plan, 5e-4)
    edges = [seg.t_start for seg in segments] + [dive_plan.T]
    for (time, width, _, _), seg in zip(switches, [s for s in segments if s.switch >= 0]):
        assert seg.t_start == pytest.approx(time - width / 2)
        assert seg.steps * seg.dt == pytest.approx(width)
    assert edges[0] == 0.0
    assert all(seg.dt <= 5e-4 + 1e-15 for seg in segments)
    total = sum(seg.steps * seg.dt for seg in segments)
    assert total == pytest.approx(dive_plan.T, abs=1e-12)


def test_short_phases_and_no_phase_one():
    p = plan(DIVE.params, (0.2, 0.2, 0.0), (0.0, 0.0, 2.0), DIVE.P0, DIVE.u_max)
    assert p.t1 == 0.0
    result = simulate(p)
    assert result.passed()


def test_model_argument_must_fit_the_plan(dive_plan):
    other = GymnastParams(**{**dive_plan.params.to_dict(), "m1": 11.0})
    with pytest.raises(ModelMismatchError, match="m1"):
        simulate(dive_plan, model=build_model(other))
    result = simulate(dive_plan, model=build_model(dive_plan.params))
    assert result.passed()


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [({"timestep": 0.0}, "timestep"), ({"timestep": math.nan}, "timestep"),
     ({"integrator": "leapfrog"}, "integrator"), ],
)
def test_bad_settings(dive_plan, kwargs, pattern):
    with pytest.raises(InvalidInputError, match=pattern):
        simulate(dive_plan, **kwargs)


def test_bad_gains_and_plan(dive_plan):
    with pytest.raises(InvalidInputError, match="kp"):
        ServoGains(kp=(1.0, -1.0), kv=(1.0, 1.0))
    with pytest.raises(InvalidInputError, match="bandwidth"):
        default_gains(dive_plan.params, bandwidth=math.inf)
    with pytest.raises(InvalidInputError, match="Plan"):
        simulate({"t1": 0.1})


def test_no_mujoco_warnings(dive_result):
    assert dive_result.settings["mujoco_warnings"] == 0
