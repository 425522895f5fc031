"""Closed-form h1/h2 (eq. 16-19) against direct quadrature of their integrands."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad

from gymnast_mj import InertiaConstants, ReducedSystem, body_rate
from gymnast_mj.case import DIVE
from gymnast_mj.sampling import reachable_random_cases

CASES = [DIVE, *reachable_random_cases(6, seed=11)]


def reduced(case):
    k = InertiaConstants.of(case.params)
    return ReducedSystem.at_target(k, case.xr[0], case.xr[1], case.P0, case.u_max)


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("direction", [1, -1])
def test_closed_form_matches_quadrature_over_four_turns(case, direction):
    red = reduced(case)
    edges = np.linspace(0.0, 4.0 * np.pi, 97)  # crosses eta = pi, 3pi, ... many times
    for sign in (1.0, -1.0):
        total = 0.0
        for a, b in zip(edges[:-1], edges[1:]):
            total += quad(lambda eta: float(red.H_integrand(eta, direction)),
                          sign * a, sign * b, epsabs=1e-14, epsrel=1e-14)[0]
            assert float(red.H(sign * b, direction)) == pytest.approx(total, abs=1e-10)


@pytest.mark.parametrize("case", CASES)
def test_integrand_is_the_reduced_body_rate(case):
    """dq3/deta on q1 = q2 = eta equals eq. (2) divided by the joint rate."""
    red = reduced(case)
    eta = np.linspace(-7, 7, 31)
    for s in (1, -1):
        u = s * case.u_max
        rate = body_rate(case.params, case.xr[0] + eta, case.xr[1] + eta, u, u, case.P0)
        assert_allclose(red.H_integrand(eta, s), rate / u, rtol=1e-12)


@pytest.mark.parametrize("case", CASES)
def test_F_is_continuous_increasing_and_inverted(case):
    red = reduced(case)
    eta = np.linspace(-4 * np.pi, 4 * np.pi, 20001)
    F = red.F(eta)
    assert np.all(np.diff(F) > 0)
    assert red.F(0.0) == 0.0
    assert_allclose(red.F_inverse(F), eta, atol=1e-11)


def test_h1_h2_vanish_at_zero():
    red = reduced(DIVE)
    assert red.H(0.0, -1) == 0.0
    assert red.H(0.0, 1) == 0.0
