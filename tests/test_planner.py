"""The planner against the paper's dive, against numerical integration of eq. (3), and bad input."""

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from gymnast_mj import (
    GymnastError,
    InertiaConstants,
    InvalidInputError,
    ReducedSystem,
    UnreachableTargetError,
    ZeroMomentumError,
    plan,
)
from gymnast_mj.case import DIVE
from gymnast_mj.sampling import reachable_random_cases

RANDOM_CASES = reachable_random_cases(500, seed=2024)


def integrate_eq3(case, p):
    """Integrate eq. (3) along p.u(t), phase by phase (stepping exactly to each switch)."""
    k = InertiaConstants.of(case.params)

    def rhs(_t, x, u1, u2):
        c1, c2, c12 = math.cos(x[0]), math.cos(x[1]), math.cos(x[0] - x[1])
        body = k.m0 * k.Ja + k.k1 + k.k2 + k.k3 + 2 * (k.k6 * c1 + k.k7 * c2 + k.k8 * c12)
        arm = k.m0 * k.J1 + k.k4 + k.k6 * c1 + k.k8 * c12
        leg = k.m0 * k.J2 + k.k5 + k.k7 * c2 + k.k8 * c12
        return [u1, u2, (k.m0 * case.P0 + arm * u1 + leg * u2) / body]

    x = np.array(case.x0, dtype=float)
    pieces = []
    for phase in p.phases:
        if phase.duration <= 0:
            continue
        u1, u2 = p.u(0.5 * (phase.t_start + phase.t_end))
        sol = solve_ivp(rhs, (phase.t_start, phase.t_end), x, args=(u1, u2), rtol=1e-11,
                        atol=1e-12, dense_output=True)
        pieces.append((phase, sol.sol))
        x = sol.y[:, -1]
    return x, pieces


def test_dive_switching_times(dive_plan):
    assert dive_plan.t1 == 0.0625
    assert round(dive_plan.t2, 4) == 0.9628
    assert round(dive_plan.T, 4) == 1.9256
    assert dive_plan.direction == -1  # phase 2 swings both limbs back (paper eq. 21)


def test_dive_phases_and_controls(dive_plan):
    p1, p2, p3 = dive_plan.phases
    assert (p1.u1, p1.u2) == (4.0, -4.0)
    assert (p2.u1, p2.u2) == (-4.0, -4.0)
    assert (p3.u1, p3.u2) == (4.0, 4.0)
    assert p1.t_end == p2.t_start == dive_plan.t1
    assert p2.t_end == p3.t_start == dive_plan.t2
    assert p3.t_end == dive_plan.T
    t = np.array([0.0, 0.05, 0.5, 1.5, dive_plan.T])
    assert dive_plan.u(t).shape == (5, 2)
    assert_allclose(dive_plan.u(t), [[4, -4], [4, -4], [-4, -4], [4, 4], [4, 4]])


def test_dive_predicted_state_ends_at_target(dive, dive_plan):
    assert_allclose(dive_plan.x(0.0), dive.x0, atol=1e-15)
    assert_allclose(dive_plan.x(dive_plan.T), dive.xr, atol=1e-12)
    assert dive_plan.x(np.zeros((2, 4))).shape == (2, 4, 3)


@pytest.mark.parametrize("chunk", range(10))
def test_random_cases_reach_target_under_numerical_integration(chunk):
    for case in RANDOM_CASES[chunk::10]:
        p = plan(case.params, case.x0, case.xr, case.P0, case.u_max)
        x_end, pieces = integrate_eq3(case, p)
        assert_allclose(x_end, p.x_final, atol=1e-8, rtol=0)
        assert_allclose(p.x_final, case.xr, atol=1e-15)  # extra_turns = 0: no shift
        for phase, dense in pieces:
            t = np.linspace(phase.t_start, phase.t_end, 9)
            assert_allclose(p.x(t), dense(t).T, atol=1e-8, rtol=0)


def test_random_cases_cover_the_hard_parts():
    """Both signs of P0, nonzero psi_r, swings past +-pi and both phase-2 directions occur."""
    plans = [plan(c.params, c.x0, c.xr, c.P0, c.u_max) for c in RANDOM_CASES]
    assert {math.copysign(1, c.P0) for c in RANDOM_CASES} == {-1, 1}
    assert all(c.xr[0] != 0 and c.xr[1] != 0 for c in RANDOM_CASES)
    assert sum(abs(p.eta_switch) > math.pi for p in plans) > 50
    assert {p.direction for p in plans} == {-1, 1}


@pytest.mark.parametrize("case", [DIVE, *RANDOM_CASES[:40]])
def test_closed_form_switch_equals_bracketed_root(case):
    """The closed-form eta(t2) is the one root of the body-angle mismatch on its branch."""
    p = plan(case.params, case.x0, case.xr, case.P0, case.u_max)
    k = InertiaConstants.of(case.params)
    red = ReducedSystem.at_target(k, case.xr[0], case.xr[1], case.P0, case.u_max)
    s = p.direction
    eta1 = 0.5 * (case.x0[0] - case.xr[0] + case.x0[1] - case.xr[1])
    q3_t1 = p.theta_t1 - case.xr[2]

    def mismatch(eta):  # q3(T) as a function of the switch point, eq. (33)
        return q3_t1 + red.H(eta, s) - red.H(eta1, s) - red.H(eta, -s)

    start = s * max(0.0, s * eta1)
    far = start + s * 40.0
    root = brentq(mismatch, min(start, far), max(start, far), xtol=1e-14, rtol=1e-14)
    assert p.eta_switch == pytest.approx(root, abs=1e-9)


def test_alternative_is_the_other_direction_and_slower(dive_plan):
    assert len(dive_plan.alternatives) == 1
    other = dive_plan.alternatives[0]
    assert other.direction == -dive_plan.direction
    assert other.T > dive_plan.T
    assert_allclose(other.x(other.T), DIVE.xr, atol=1e-12)


def test_equal_start_angles_skip_phase_one():
    p = plan(DIVE.params, (0.3, 0.0, 0.0), (0.1, -0.2, 9.0), DIVE.P0, DIVE.u_max)
    assert p.t1 == 0.0
    assert p.phases[0].duration == 0.0
    x_end, _ = integrate_eq3(
        type(DIVE)(DIVE.params, DIVE.P0, DIVE.u_max, (0.3, 0.0, 0.0), (0.1, -0.2, 9.0)), p
    )
    assert_allclose(x_end, p.x_final, atol=1e-8)


def test_negative_momentum_mirrors_the_dive(dive_plan):
    """Mirroring all angles and P0 mirrors the plan: same times, opposite rates."""
    x0 = tuple(-v for v in DIVE.x0)
    xr = tuple(-v for v in DIVE.xr)
    p = plan(DIVE.params, x0, xr, -DIVE.P0, DIVE.u_max)
    assert (p.t1, p.t2, p.T) == pytest.approx((dive_plan.t1, dive_plan.t2, dive_plan.T), abs=1e-12)
    assert p.direction == -dive_plan.direction


def test_extra_turns_considers_shifted_targets():
    theta_r = DIVE.x0[2] - 0.5  # against the spin
    with pytest.raises(UnreachableTargetError):
        plan(DIVE.params, DIVE.x0, (0, 0, theta_r), DIVE.P0, DIVE.u_max)
    p = plan(DIVE.params, DIVE.x0, (0, 0, theta_r), DIVE.P0, DIVE.u_max, extra_turns=1)
    assert p.turns == 1
    assert_allclose(p.x(p.T), (0, 0, theta_r + 2 * math.pi), atol=1e-12)
    faster = plan(DIVE.params, DIVE.x0, DIVE.xr, DIVE.P0, DIVE.u_max, extra_turns=2)
    assert faster.T <= plan(DIVE.params, DIVE.x0, DIVE.xr, DIVE.P0, DIVE.u_max).T
    assert all(a.T >= faster.T for a in faster.alternatives)


def test_unreachable_message_says_what_is_reachable():
    with pytest.raises(UnreachableTargetError) as info:
        plan(DIVE.params, DIVE.x0, (0, 0, DIVE.x0[2] - 0.5), DIVE.P0, DIVE.u_max)
    message = str(info.value)
    assert "unreachable" in message and "at least" in message
    assert "u_max" in message and "extra_turns >= 1" in message
    with pytest.raises(UnreachableTargetError, match="at most"):
        plan(DIVE.params, DIVE.x0, (0, 0, DIVE.x0[2] + 0.5), -DIVE.P0, DIVE.u_max)
    with pytest.raises(ValueError):  # also the fitting builtin
        plan(DIVE.params, DIVE.x0, (0, 0, DIVE.x0[2] - 0.5), DIVE.P0, DIVE.u_max)


def test_reported_minimum_rotation_is_reachable_and_sharp():
    """Just past the reported bound plans; just short of it fails."""
    with pytest.raises(UnreachableTargetError) as info:
        plan(DIVE.params, DIVE.x0, (0, 0, DIVE.x0[2] - 0.5), DIVE.P0, DIVE.u_max)
    bound = float(str(info.value).split("at least ")[1].split(" rad")[0])
    theta_t1 = plan(DIVE.params, DIVE.x0, DIVE.xr, DIVE.P0, DIVE.u_max).theta_t1
    plan(DIVE.params, DIVE.x0, (0, 0, theta_t1 + bound * (1 + 1e-4)), DIVE.P0, DIVE.u_max)
    with pytest.raises(UnreachableTargetError):
        plan(DIVE.params, DIVE.x0, (0, 0, theta_t1 + bound * (1 - 1e-4)), DIVE.P0, DIVE.u_max)


@pytest.mark.parametrize(
    ("kwargs", "error", "pattern"),
    [
        ({"P0": 0.0}, ZeroMomentumError, "P0 = 0.*angular momentum"),
        ({"P0": math.nan}, InvalidInputError, "P0.*finite"),
        ({"u_max": 0.0}, InvalidInputError, "u_max.*> 0"),
        ({"u_max": -2.0}, InvalidInputError, "u_max.*> 0"),
        ({"u_max": math.inf}, InvalidInputError, "u_max.*finite"),
        ({"x0": (0.0, math.nan, 0.0)}, InvalidInputError, r"x0\.psi2.*finite"),
        ({"xr": (0.0, 0.0, math.inf)}, InvalidInputError, r"xr\.theta.*finite"),
        ({"xr": (0.0, 0.0)}, InvalidInputError, "xr must be three angles"),
        ({"x0": 3.0}, InvalidInputError, "x0 must be three angles"),
        ({"extra_turns": -1}, InvalidInputError, "extra_turns"),
        ({"extra_turns": 1.5}, InvalidInputError, "extra_turns"),
        ({"params": {"M": 1}}, InvalidInputError, "GymnastParams"),
    ],
)
def test_bad_input(kwargs, error, pattern):
    args = {"params": DIVE.params, "x0": DIVE.x0, "xr": DIVE.xr, "P0": DIVE.P0,
            "u_max": DIVE.u_max, **kwargs}
    extra = {"extra_turns": args.pop("extra_turns")} if "extra_turns" in args else {}
    with pytest.raises(error, match=pattern) as info:
        plan(**args, **extra)
    assert isinstance(info.value, GymnastError)
    assert isinstance(info.value, ValueError)


def test_times_outside_the_plan_are_rejected(dive_plan):
    with pytest.raises(InvalidInputError, match=r"\[0, T\]"):
        dive_plan.x(dive_plan.T + 0.1)
    with pytest.raises(InvalidInputError):
        dive_plan.u(-0.5)


def test_to_dict_is_json(dive_plan):
    data = json.loads(json.dumps(dive_plan.to_dict()))
    assert data["t1"] == dive_plan.t1 and data["T"] == dive_plan.T
    assert len(data["phases"]) == 3 and set(data["phases"][0]) == {"t_start", "t_end", "u1", "u2"}
    assert data["params"]["J"] == DIVE.params.J
