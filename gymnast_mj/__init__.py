"""gymnast_mj: plan somersaults of a free-flying three-link gymnast and prove them in MuJoCo.

The planner is Nam & Kim's analytic two-switch bang-bang scheme (with the paper's typos
corrected); MuJoCo, imported only by the simulation and rendering modules, is the judge.
"""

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

__all__ = [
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
    "UnreachableTargetError",
    "ZeroMomentumError",
    "angular_momentum",
    "body_rate",
    "gammas",
    "momentum_coefficients",
    "plan",
    "state_derivative",
]
