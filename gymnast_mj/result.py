"""The outcome of a MuJoCo verification run: time series, summary metrics, pass/fail, .npz I/O.

This module does not import MuJoCo, so saved results can be loaded and plotted anywhere.
"""

from __future__ import annotations

import dataclasses
import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gymnast_mj.errors import InvalidInputError, OutputPathError


@dataclasses.dataclass(frozen=True)
class Tolerances:
    """Acceptance bounds of a verification run.

    Attributes:
        final_error: largest |x(T) - x_final| over the three coordinates [rad].
        max_theta_deviation: largest |theta_mujoco - theta_plan| over the motion [rad].
        model_error: largest |theta_mujoco - theta_eq3| along MuJoCo's own psi(t) [rad].
        momentum_drift: largest relative change of the angular momentum [-].
        tilt: largest out-of-plane tilt of the torso [rad].
    """

    final_error: float = 1e-3
    max_theta_deviation: float = 5e-3
    model_error: float = 1e-6
    momentum_drift: float = 1e-6
    tilt: float = 1e-9


@dataclasses.dataclass(frozen=True)
class Check:
    """One metric against its bound."""

    name: str
    value: float
    limit: float

    @property
    def passed(self) -> bool:
        """value <= limit (NaN fails)."""
        return bool(self.value <= self.limit)


@dataclasses.dataclass(frozen=True, eq=False)
class SimResult:
    """Time series of one simulated plan, sampled at the step boundaries (N samples).

    Attributes:
        t: time [s], (N,).
        psi1, psi2: MuJoCo's joint angles [rad], (N,).
        psi1_dot, psi2_dot: MuJoCo's joint rates [rad/s], (N,).
        theta: MuJoCo's absolute body angle [rad], unwrapped from the free joint, (N,).
        x_plan: the planner's predicted state (psi1, psi2, theta) [rad], (N, 3).
        theta_model: eq. (3) integrated along MuJoCo's own psi(t), psi_dot(t) [rad], (N,).
        torque: total actuator torque on (shoulder, hip) [N m], (N, 2).
        angular_momentum: total angular momentum about the COM, world axes [kg m^2/s], (N, 3).
        linear_momentum: total linear momentum, world axes [kg m/s], (N, 3).
        tilt: angle between the torso's z axis and the plane normal [rad], (N,).
        x_final: the state the plan ends in [rad], (3,).
        P0: the plan's angular momentum [kg m^2/s].
        switch_times: (t1, t2) [s].
        settings: how it was simulated (timestep, integrator, gains, feedforward).
        plan: the plan as :meth:`Plan.to_dict` data.
    """

    t: NDArray[np.float64]
    psi1: NDArray[np.float64]
    psi2: NDArray[np.float64]
    psi1_dot: NDArray[np.float64]
    psi2_dot: NDArray[np.float64]
    theta: NDArray[np.float64]
    x_plan: NDArray[np.float64]
    theta_model: NDArray[np.float64]
    torque: NDArray[np.float64]
    angular_momentum: NDArray[np.float64]
    linear_momentum: NDArray[np.float64]
    tilt: NDArray[np.float64]
    x_final: NDArray[np.float64]
    P0: float
    switch_times: tuple[float, float]
    settings: dict[str, Any]
    plan: dict[str, Any]

    @property
    def x(self) -> NDArray[np.float64]:
        """MuJoCo's state (psi1, psi2, theta) [rad], (N, 3)."""
        return np.stack([self.psi1, self.psi2, self.theta], axis=-1)

    @property
    def final_error(self) -> NDArray[np.float64]:
        """x(T) - x_final [rad], three values."""
        return self.x[-1] - self.x_final

    @property
    def max_theta_deviation(self) -> float:
        """Largest |theta_mujoco - theta_plan| over the motion [rad]."""
        return float(np.max(np.abs(self.theta - self.x_plan[:, 2])))

    @property
    def model_error(self) -> float:
        """Largest |theta_mujoco - theta_eq3(realized psi)| [rad]: physics, not tracking."""
        return float(np.max(np.abs(self.theta - self.theta_model)))

    @property
    def momentum_drift(self) -> float:
        """Largest |L(t) - L(0)| / |L(0)| [-] (angular momentum, all three components)."""
        L = self.angular_momentum
        return float(np.max(np.linalg.norm(L - L[0], axis=-1)) / np.linalg.norm(L[0]))

    @property
    def max_linear_momentum(self) -> float:
        """Largest |p(t)| [kg m/s] (it starts at zero)."""
        return float(np.max(np.linalg.norm(self.linear_momentum, axis=-1)))

    @property
    def max_tilt(self) -> float:
        """Largest out-of-plane tilt [rad]."""
        return float(np.max(self.tilt))

    @property
    def peak_torque(self) -> NDArray[np.float64]:
        """Largest |torque| on (shoulder, hip) [N m]."""
        return np.max(np.abs(self.torque), axis=0)

    @property
    def peak_power(self) -> NDArray[np.float64]:
        """Largest |torque * joint rate| on (shoulder, hip) [W]."""
        rates = np.stack([self.psi1_dot, self.psi2_dot], axis=-1)
        return np.max(np.abs(self.torque * rates), axis=0)

    def checks(self, tolerances: Tolerances | None = None) -> list[Check]:
        """Every metric against its bound."""
        tol = tolerances or Tolerances()
        return [
            Check("final_error", float(np.max(np.abs(self.final_error))), tol.final_error),
            Check("max_theta_deviation", self.max_theta_deviation, tol.max_theta_deviation),
            Check("model_error", self.model_error, tol.model_error),
            Check("momentum_drift", self.momentum_drift, tol.momentum_drift),
            Check("max_tilt", self.max_tilt, tol.tilt),
        ]

    def passed(self, tolerances: Tolerances | None = None) -> bool:
        """True when every check passes."""
        return all(check.passed for check in self.checks(tolerances))

    def summary(self) -> dict[str, Any]:
        """The metrics as JSON-ready data."""
        return {
            "final_error": self.final_error.tolist(),
            "max_theta_deviation": self.max_theta_deviation,
            "model_error": self.model_error,
            "momentum_drift": self.momentum_drift,
            "max_linear_momentum": self.max_linear_momentum,
            "max_tilt": self.max_tilt,
            "peak_torque": self.peak_torque.tolist(),
            "peak_power": self.peak_power.tolist(),
            "steps": int(self.t.size - 1),
            "settings": self.settings,
        }

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the result to an .npz file atomically; returns the path."""
        path = Path(path)
        arrays = {
            f.name: getattr(self, f.name)
            for f in dataclasses.fields(self)
            if isinstance(getattr(self, f.name), np.ndarray)
        }
        meta = {
            "P0": self.P0,
            "switch_times": list(self.switch_times),
            "settings": self.settings,
            "plan": self.plan,
        }
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".npz")
        except OSError as exc:
            raise OutputPathError(f"cannot write {path}: {exc.strerror or exc}") from None
        try:
            with os.fdopen(fd, "wb") as handle:
                np.savez(handle, meta=np.array(json.dumps(meta)), **arrays)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> SimResult:
        """Read a result written by :meth:`save`."""
        try:
            with np.load(path, allow_pickle=False) as data:
                meta = json.loads(str(data["meta"]))
                arrays = {name: data[name] for name in data.files if name != "meta"}
        except (OSError, KeyError, ValueError) as exc:
            raise InvalidInputError(f"cannot load a SimResult from {path}: {exc}") from None
        return cls(
            **arrays,
            P0=meta["P0"],
            switch_times=tuple(meta["switch_times"]),
            settings=meta["settings"],
            plan=meta["plan"],
        )
