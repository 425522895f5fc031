import json
import math

import pytest

from gymnast_mj import CaseFileError
from gymnast_mj.case import DIVE, DIVE_PARAMS, Case, load_case, load_params, parse_angle

TOML_CASE = """
P0 = -50.0
u_max = 3.0
x0 = [0.1, "-pi/4", 0.0]
xr = [0.2, 0.3, "-2.5pi"]
extra_turns = 1

[params]
M = 45.0
J = 1.2
m1 = 8.0
l1 = 0.5
J1 = 0.05
m2 = 14.0
l2 = 0.8
J2 = 0.1
r = 0.2
"""


@pytest.mark.parametrize(
    ("text", "value"),
    [("2.5pi", 2.5 * math.pi), ("-pi/2", -math.pi / 2), ("0.5*pi", math.pi / 2),
     ("pi", math.pi), ("-1.25", -1.25), ("2pi/3", 2 * math.pi / 3), (3, 3.0)],
)
def test_parse_angle(text, value):
    assert parse_angle(text) == pytest.approx(value)


@pytest.mark.parametrize("text", ["two", "pi pi", "", True])
def test_parse_angle_rejects(text):
    with pytest.raises(ValueError):
        parse_angle(text)


def test_dive_preset_is_the_papers():
    assert (DIVE.P0, DIVE.u_max) == (70.0, 4.0)
    assert DIVE.x0 == (-0.5, 0.0, -0.5 * math.pi)
    assert DIVE.xr == (0.0, 0.0, 2.5 * math.pi)
    p = DIVE_PARAMS
    assert (p.M, p.m1, p.m2, p.l1, p.l2, p.r) == (40, 10, 15, 0.6, 0.9, 0.15)


def test_toml_case(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(TOML_CASE)
    case = load_case(path)
    assert case.P0 == -50.0 and case.extra_turns == 1
    assert case.x0[1] == pytest.approx(-math.pi / 4)
    assert case.xr[2] == pytest.approx(-2.5 * math.pi)
    assert case.params.M == 45.0
    assert load_params(path) == case.params


def test_json_case_round_trip_and_partial(tmp_path):
    path = tmp_path / "case.json"
    path.write_text(json.dumps(DIVE.to_dict()))
    assert load_case(path) == DIVE
    partial = tmp_path / "partial.json"
    partial.write_text(json.dumps({"P0": 80.0}))
    assert load_case(partial) == Case(DIVE.params, 80.0, DIVE.u_max, DIVE.x0, DIVE.xr)


def test_params_only_file(tmp_path):
    path = tmp_path / "p.json"
    path.write_text(json.dumps(DIVE_PARAMS.to_dict()))
    assert load_params(path) == DIVE_PARAMS


@pytest.mark.parametrize(
    ("name", "text", "pattern"),
    [
        ("bad.toml", "P0 = [", "not valid TOML"),
        ("bad.json", "{", "not valid JSON"),
        ("unknown.json", '{"p0": 3}', "unknown key.*p0"),
        ("short.json", '{"x0": [1, 2]}', "x0 must be three angles"),
        ("neg.json", '{"params": {"M": -1, "J": 1, "m1": 1, "l1": 1, "J1": 0, "m2": 1, '
                     '"l2": 1, "J2": 0, "r": 0.1}}', r"GymnastParams\.M.*> 0"),
        ("type.json", '{"P0": "lots"}', "P0 must be a number"),
    ],
)
def test_bad_case_files(tmp_path, name, text, pattern):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(CaseFileError, match=pattern):
        load_case(path)


def test_missing_file_names_path(tmp_path):
    with pytest.raises(CaseFileError, match=r"cannot read .*nope\.toml"):
        load_case(tmp_path / "nope.toml")
