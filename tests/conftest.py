"""Shared fixtures: the paper's dive and its plan."""

from __future__ import annotations

import pytest

from gymnast_mj import Plan, plan
from gymnast_mj.case import DIVE, Case


@pytest.fixture(scope="session")
def dive() -> Case:
    return DIVE


@pytest.fixture(scope="session")
def dive_plan(dive: Case) -> Plan:
    return plan(dive.params, dive.x0, dive.xr, dive.P0, dive.u_max)
