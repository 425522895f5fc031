"""gymnast_mj: plan somersaults of a free-flying three-link gymnast and prove them in MuJoCo.

The planner is Nam & Kim's analytic two-switch bang-bang scheme (with the paper's typos
corrected); MuJoCo, imported only by the simulation and rendering modules, is the judge.
"""

import importlib
from typing import Any

from gymnast_mj.case import DIVE, Case, load_case, load_params
from gymnast_mj.dynamics import (
    InertiaConstants,
    MomentumCoefficients,
    angular_momentum,
    body_rate,
    gammas,
    momentum_coefficients,
    state_derivative,
)
from gymnast_mj.errors import (
    CaseFileError,
    GymnastError,
    InvalidInputError,
    InvalidParametersError,
    ModelMismatchError,
    OutputPathError,
    RenderBackendError,
    UnreachableTargetError,
    ZeroMomentumError,
)
from gymnast_mj.params import GymnastParams
from gymnast_mj.planner import Phase, Plan, plan
from gymnast_mj.reduced import ReducedSystem
from gymnast_mj.result import SimResult, Tolerances

# Names from modules that import MuJoCo (or matplotlib): loaded on first use, so that
# ``import gymnast_mj`` stays light and never sets up OpenGL.
_LAZY = {
    "simulate": "gymnast_mj.simulate",
    "default_gains": "gymnast_mj.simulate",
    "build_model": "gymnast_mj.model",
    "ServoGains": "gymnast_mj.model",
    "render": "gymnast_mj.render",
    "write_figures": "gymnast_mj.figures",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'gymnast_mj' has no attribute {name!r}")

__all__ = [
    "DIVE",
    "Case",
    "CaseFileError",
    "GymnastError",
    "GymnastParams",
    "InertiaConstants",
    "InvalidInputError",
    "InvalidParametersError",
    "ModelMismatchError",
    "MomentumCoefficients",
    "OutputPathError",
    "Phase",
    "Plan",
    "ReducedSystem",
    "RenderBackendError",
    "ServoGains",
    "SimResult",
    "Tolerances",
    "UnreachableTargetError",
    "ZeroMomentumError",
    "angular_momentum",
    "body_rate",
    "build_model",
    "default_gains",
    "gammas",
    "load_case",
    "load_params",
    "momentum_coefficients",
    "plan",
    "render",
    "simulate",
    "state_derivative",
    "write_figures",
]
