"""A planning case (parameters, P0, u_max, x0, xr), its file format, and the paper's dive.

Case files are TOML or JSON with top-level ``P0`` [kg m^2/s], ``u_max`` [rad/s], ``x0`` and
``xr`` (three angles each, rad), optional ``extra_turns``, and a ``params`` table holding the
nine :class:`GymnastParams` fields. Angles may be numbers or strings such as ``"2.5pi"``,
``"-pi/2"`` or ``"0.5*pi"``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
import tomllib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from gymnast_mj.errors import CaseFileError, GymnastError
from gymnast_mj.params import GymnastParams

_ANGLE = re.compile(
    r"^\s*(?P<sign>[+-]?)\s*(?P<coef>(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?)?\s*\*?\s*pi"
    r"\s*(/\s*(?P<div>\d+(\.\d*)?))?\s*$"
)

_CASE_KEYS = ("params", "P0", "u_max", "x0", "xr", "extra_turns")

DIVE_PARAMS = GymnastParams(
    M=40.0, J=1.052, m1=10.0, l1=0.6, J1=0.001, m2=15.0, l2=0.9, J2=0.001, r=0.15
)
"""The paper's diving gymnast (section 5), with the inertias it does not print.

The paper gives M, m1, m2, l1, l2, r but not J, J1, J2. Assumed: near-point-mass limbs,
J1 = J2 = 0.001 kg m^2 (its Appendix I treats the limbs as masses at their CGs; MuJoCo needs
a positive inertia, and 0.001 is < 0.01 % of m1 l1^2), and a torso inertia J = 1.052 kg m^2,
fitted so that the reported times come out: t2 = 0.96279 s and T = 1.92558 s (paper 0.9628,
1.9256). Uniform-rod limbs (J_i = m_i l_i^2 / 3) cannot reproduce them: T >= 2.5 s even with J = 0.
"""


@dataclasses.dataclass(frozen=True)
class Case:
    """Everything :func:`gymnast_mj.plan` needs.

    Attributes:
        params: body parameters.
        P0: angular momentum about the COM [kg m^2/s].
        u_max: joint-rate bound [rad/s].
        x0: initial state (psi1, psi2, theta) [rad].
        xr: target state (psi1, psi2, theta) [rad].
        extra_turns: whole extra body turns the planner may add (>= 0).
    """

    params: GymnastParams
    P0: float
    u_max: float
    x0: tuple[float, float, float]
    xr: tuple[float, float, float]
    extra_turns: int = 0

    def to_dict(self) -> dict[str, Any]:
        """The case as JSON/TOML-ready data."""
        return {
            "P0": self.P0,
            "u_max": self.u_max,
            "x0": list(self.x0),
            "xr": list(self.xr),
            "extra_turns": self.extra_turns,
            "params": self.params.to_dict(),
        }


DIVE = Case(
    params=DIVE_PARAMS,
    P0=70.0,
    u_max=4.0,
    x0=(-0.5, 0.0, -0.5 * math.pi),
    xr=(0.0, 0.0, 2.5 * math.pi),
)
"""The paper's platform dive: one and a half somersaults (section 5, Fig. 5-6)."""


def parse_angle(value: Any) -> float:
    """An angle [rad] from a number or a string like ``"2.5pi"``, ``"-pi/2"``, ``"1.2"``."""
    if isinstance(value, bool):
        raise ValueError(f"not an angle: {value!r}")
    if isinstance(value, int | float):
        return float(value)
    text = str(value).strip()
    match = _ANGLE.match(text)
    if match:
        coef = float(match["coef"]) if match["coef"] else 1.0
        divisor = float(match["div"]) if match["div"] else 1.0
        sign = -1.0 if match["sign"] == "-" else 1.0
        return sign * coef * math.pi / divisor
    try:
        return float(text)
    except ValueError:
        raise ValueError(
            f"not an angle: {value!r} (use rad, e.g. 1.57, '0.5pi', '-pi/2')"
        ) from None


def read_table(path: str | Path) -> dict[str, Any]:
    """Read a TOML (``.toml``) or JSON (anything else) file into a dict."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise CaseFileError(f"cannot read {path}: {exc.strerror or exc}") from None
    try:
        data = tomllib.loads(text) if path.suffix.lower() == ".toml" else json.loads(text)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        kind = "TOML" if path.suffix.lower() == ".toml" else "JSON"
        raise CaseFileError(f"{path} is not valid {kind}: {exc}") from None
    if not isinstance(data, dict):
        raise CaseFileError(f"{path} must hold a table/object at top level")
    return data


def load_params(path: str | Path) -> GymnastParams:
    """Parameters from a file holding either the nine fields or a case with a ``params`` table."""
    data = read_table(path)
    table = data.get("params", data)
    if not isinstance(table, Mapping):
        raise CaseFileError(f"{path}: 'params' must be a table of the nine parameter fields")
    try:
        return GymnastParams.from_mapping(table)
    except GymnastError as exc:
        raise CaseFileError(f"{path}: {exc}") from None


def load_case(path: str | Path, base: Case = DIVE) -> Case:
    """A case from a TOML/JSON file; keys it leaves out are taken from ``base``."""
    data = read_table(path)
    unknown = [key for key in data if key not in _CASE_KEYS]
    if unknown:
        raise CaseFileError(
            f"{path}: unknown key(s) {', '.join(unknown)} (a case has {', '.join(_CASE_KEYS)})"
        )
    try:
        return case_from_mapping(data, base)
    except (GymnastError, ValueError, TypeError) as exc:
        raise CaseFileError(f"{path}: {exc}") from None


def case_from_mapping(data: Mapping[str, Any], base: Case = DIVE) -> Case:
    """A case from a mapping with any of the case keys; missing keys come from ``base``."""
    params = base.params
    if "params" in data:
        if not isinstance(data["params"], Mapping):
            raise CaseFileError("'params' must be a table of the nine parameter fields")
        params = GymnastParams.from_mapping(data["params"])
    return Case(
        params=params,
        P0=_number("P0", data.get("P0", base.P0)),
        u_max=_number("u_max", data.get("u_max", base.u_max)),
        x0=_angles("x0", data.get("x0", base.x0)),
        xr=_angles("xr", data.get("xr", base.xr)),
        extra_turns=int(data.get("extra_turns", base.extra_turns)),
    )


def _number(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise CaseFileError(f"{name} must be a number, got {value!r}")
    return float(value)


def _angles(name: str, values: Sequence[Any]) -> tuple[float, float, float]:
    if isinstance(values, str | bytes) or len(values) != 3:
        raise CaseFileError(f"{name} must be three angles (psi1, psi2, theta) in rad")
    return tuple(parse_angle(v) for v in values)  # type: ignore[return-value]
