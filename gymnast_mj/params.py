"""Body parameters of the planar three-link gymnast (torso, arm, leg), in SI units."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

from gymnast_mj.errors import InvalidParametersError

_MASSES = ("M", "m1", "m2")
_INERTIAS = ("J", "J1", "J2")
_LENGTHS = ("l1", "l2", "r")


@dataclasses.dataclass(frozen=True)
class GymnastParams:
    """Mass properties and geometry of the gymnast (Nam & Kim, Fig. 1).

    The torso's CG is the origin of its body axis; the shoulder sits at +r and the hip at -r
    along that axis. Each limb's CG lies on the limb axis at l1 (arm) or l2 (leg) from its
    joint. Inertias are planar (about the plane normal) and about each part's own CG.

    Attributes:
        M: torso mass [kg].
        J: torso inertia about its CG [kg m^2].
        m1: arm mass [kg].
        l1: shoulder-to-arm-CG distance [m].
        J1: arm inertia about its CG [kg m^2].
        m2: leg mass [kg].
        l2: hip-to-leg-CG distance [m].
        J2: leg inertia about its CG [kg m^2].
        r: distance from the torso CG to each joint [m].
    """

    M: float
    J: float
    m1: float
    l1: float
    J1: float
    m2: float
    l2: float
    J2: float
    r: float

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            try:
                number = float(value)
            except (TypeError, ValueError):
                raise InvalidParametersError(
                    f"GymnastParams.{field.name} must be a number, got {value!r}"
                ) from None
            if not math.isfinite(number):
                raise InvalidParametersError(
                    f"GymnastParams.{field.name} must be finite, got {value!r}"
                )
            object.__setattr__(self, field.name, number)
        for name in _MASSES + _LENGTHS:
            if getattr(self, name) <= 0.0:
                kind = "mass [kg]" if name in _MASSES else "length [m]"
                raise InvalidParametersError(
                    f"GymnastParams.{name} is a {kind} and must be > 0, got {getattr(self, name)}"
                )
        for name in _INERTIAS:
            if getattr(self, name) < 0.0:
                raise InvalidParametersError(
                    f"GymnastParams.{name} is an inertia [kg m^2] and must be >= 0, "
                    f"got {getattr(self, name)}"
                )

    @property
    def total_mass(self) -> float:
        """m0 = M + m1 + m2 [kg]."""
        return self.M + self.m1 + self.m2

    def to_dict(self) -> dict[str, float]:
        """The parameters as a plain dict (field name -> SI value)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> GymnastParams:
        """Build parameters from a mapping with exactly the nine field names."""
        names = [field.name for field in dataclasses.fields(cls)]
        missing = [name for name in names if name not in values]
        unknown = [key for key in values if key not in names]
        if missing:
            raise InvalidParametersError(
                f"gymnast parameters are missing {', '.join(missing)} (need {', '.join(names)})"
            )
        if unknown:
            raise InvalidParametersError(
                f"unknown gymnast parameter(s) {', '.join(map(str, unknown))} "
                f"(expected {', '.join(names)})"
            )
        return cls(**{name: values[name] for name in names})
