import dataclasses
import math

import pytest

from gymnast_mj import GymnastParams, InvalidParametersError
from gymnast_mj.case import DIVE_PARAMS

GOOD = DIVE_PARAMS.to_dict()


def test_fields_are_exactly_the_papers():
    assert [f.name for f in dataclasses.fields(GymnastParams)] == [
        "M", "J", "m1", "l1", "J1", "m2", "l2", "J2", "r"
    ]


def test_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        DIVE_PARAMS.M = 1.0  # type: ignore[misc]


@pytest.mark.parametrize("name", ["M", "m1", "m2", "l1", "l2", "r"])
@pytest.mark.parametrize("value", [0.0, -1.0])
def test_masses_and_lengths_must_be_positive(name, value):
    with pytest.raises(InvalidParametersError, match=rf"GymnastParams\.{name}\b.*> 0"):
        GymnastParams(**{**GOOD, name: value})


@pytest.mark.parametrize("name", ["J", "J1", "J2"])
def test_inertias_must_be_non_negative(name):
    with pytest.raises(InvalidParametersError, match=rf"GymnastParams\.{name}\b.*>= 0"):
        GymnastParams(**{**GOOD, name: -0.1})
    assert getattr(GymnastParams(**{**GOOD, name: 0.0}), name) == 0.0


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_rejected_naming_field(value):
    with pytest.raises(InvalidParametersError, match=r"GymnastParams\.l2 must be finite"):
        GymnastParams(**{**GOOD, "l2": value})


def test_non_number_rejected():
    with pytest.raises(InvalidParametersError, match=r"GymnastParams\.M must be a number"):
        GymnastParams(**{**GOOD, "M": "heavy"})


def test_error_is_also_a_value_error():
    with pytest.raises(ValueError):
        GymnastParams(**{**GOOD, "M": -1})


def test_from_mapping_round_trip_and_errors():
    assert GymnastParams.from_mapping(DIVE_PARAMS.to_dict()) == DIVE_PARAMS
    with pytest.raises(InvalidParametersError, match="missing J2"):
        GymnastParams.from_mapping({k: v for k, v in GOOD.items() if k != "J2"})
    with pytest.raises(InvalidParametersError, match=r"unknown gymnast parameter\(s\) mass"):
        GymnastParams.from_mapping({**GOOD, "mass": 3})


def test_total_mass():
    assert DIVE_PARAMS.total_mass == pytest.approx(65.0)
