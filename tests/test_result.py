import numpy as np
import pytest
from numpy.testing import assert_array_equal

from gymnast_mj import InvalidInputError, OutputPathError
from gymnast_mj.result import Check, SimResult, Tolerances
from gymnast_mj.simulate import simulate


@pytest.fixture(scope="module")
def result(dive_plan):
    return simulate(dive_plan, timestep=2e-3)


def test_save_load_round_trip(result, tmp_path):
    path = result.save(tmp_path / "sub" / "dive.npz")
    loaded = SimResult.load(path)
    for name in ("t", "theta", "x_plan", "torque", "angular_momentum", "tilt"):
        assert_array_equal(getattr(loaded, name), getattr(result, name))
    assert loaded.plan == result.plan and loaded.settings == result.settings
    assert loaded.summary() == result.summary()
    assert [p.name for p in tmp_path.joinpath("sub").iterdir()] == ["dive.npz"]


def test_save_to_unwritable_place(result, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(OutputPathError, match="cannot write"):
        result.save(blocker / "dive.npz")


def test_load_garbage(tmp_path):
    path = tmp_path / "bad.npz"
    path.write_bytes(b"not a zip")
    with pytest.raises(InvalidInputError, match="cannot load"):
        SimResult.load(path)


def test_checks_follow_tolerances(result):
    strict = Tolerances(final_error=0.0)
    assert not result.passed(strict)
    assert [c.name for c in result.checks()] == [
        "final_error", "max_theta_deviation", "model_error", "momentum_drift", "max_tilt"]
    assert not Check("x", float("nan"), 1.0).passed


def test_metrics_are_consistent(result):
    assert result.final_error.shape == (3,)
    assert result.peak_torque.shape == (2,) and np.all(result.peak_torque > 0)
    assert np.all(result.peak_power > 0)
    assert result.x.shape == (result.t.size, 3)
