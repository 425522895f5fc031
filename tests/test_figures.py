"""Tests of gymnast_mj.figures: the five plan figures, atomic writing and the pose geometry."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import types
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
from matplotlib.figure import Figure

import gymnast_mj
from gymnast_mj import figures
from gymnast_mj.case import DIVE
from gymnast_mj.dynamics import InertiaConstants
from gymnast_mj.errors import InvalidInputError, OutputPathError
from gymnast_mj.reduced import ReducedSystem
from gymnast_mj.sampling import reachable_random_cases


def fake_result(plan: gymnast_mj.Plan, *, beyond: float = 0.05) -> types.SimpleNamespace:
    """A stand-in for a simulated run: the plan plus small drifts, sampled past T."""
    t = np.linspace(0.0, plan.T + beyond, 400)
    x = plan.x(np.clip(t, 0.0, plan.T))
    return types.SimpleNamespace(
        t=t, psi1=x[:, 0] + 1e-3 * np.sin(5 * t), psi2=x[:, 1], theta=x[:, 2] + 2e-3 * t
    )


def listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


# --------------------------------------------------------------------------- writing


def test_write_figures_writes_five_nonuniform_pngs(dive_plan, tmp_path):
    paths = figures.write_figures(dive_plan, tmp_path)
    assert [p.name for p in paths] == [f"{name}.png" for name in figures.FIGURE_NAMES]
    assert listing(tmp_path) == sorted(p.name for p in paths)  # no temp files left behind
    for path in paths:
        assert path.stat().st_size > 0
        image = matplotlib.image.imread(path)
        assert image.ndim == 3 and min(image.shape[:2]) > 200
        assert float(np.std(image)) > 0.0


def test_write_figures_svg_on_request(dive_plan, tmp_path):
    paths = figures.write_figures(dive_plan, tmp_path / "new" / "folder", formats=("png", "SVG"))
    assert len(paths) == 2 * len(figures.FIGURE_NAMES)
    svgs = [p for p in paths if p.suffix == ".svg"]
    assert [p.stem for p in svgs] == list(figures.FIGURE_NAMES)
    for path in svgs:
        text = path.read_text(encoding="utf-8")
        assert "<svg" in text and text.rstrip().endswith("</svg>")


def test_single_format_string_and_leading_dot(dive_plan, tmp_path):
    paths = figures.write_figures(dive_plan, tmp_path, formats=".svg")
    assert {p.suffix for p in paths} == {".svg"}


def test_svg_output_is_reproducible(dive_plan, tmp_path):
    first = figures.write_figures(dive_plan, tmp_path / "a", formats="svg")
    second = figures.write_figures(dive_plan, tmp_path / "b", formats="svg")
    for a, b in zip(first, second, strict=True):
        assert a.read_bytes() == b.read_bytes()


def test_fake_result_is_accepted(dive_plan, tmp_path):
    result = fake_result(dive_plan)
    fig = figures.states_figure(dive_plan, result)
    assert isinstance(fig, Figure)
    assert len(fig.axes) == 2  # states with the MuJoCo overlay, and simulation minus plan
    labels = [line.get_label() for line in fig.axes[0].get_lines()]
    assert sum("MuJoCo" in label for label in labels) == 3
    # The lower panel shows the deviation in mrad over the samples within [0, T].
    theta_error = fig.axes[1].get_lines()[2].get_ydata()
    inside = result.t <= dive_plan.T
    np.testing.assert_allclose(theta_error, 1e3 * 2e-3 * result.t[inside], atol=1e-6)

    paths = figures.write_figures(dive_plan, tmp_path, result=result)
    assert len(paths) == 5
    assert float(np.std(matplotlib.image.imread(paths[0]))) > 0.0


def test_result_given_as_lists_is_accepted(dive_plan):
    result = fake_result(dive_plan)
    as_lists = types.SimpleNamespace(**{k: list(v) for k, v in vars(result).items()})
    assert isinstance(figures.states_figure(dive_plan, as_lists), Figure)


@pytest.mark.parametrize(
    "result",
    [
        types.SimpleNamespace(t=np.arange(3.0), psi1=np.zeros(3), psi2=np.zeros(3)),
        types.SimpleNamespace(t=np.arange(3.0), psi1=np.zeros(3), psi2=np.zeros(2),
                              theta=np.zeros(3)),
        types.SimpleNamespace(t=[], psi1=[], psi2=[], theta=[]),
        types.SimpleNamespace(t=[0.0, np.nan], psi1=[0, 0], psi2=[0, 0], theta=[0, 0]),
    ],
    ids=["missing-theta", "unequal-lengths", "empty", "nan-time"],
)
def test_malformed_result_is_rejected_before_writing(dive_plan, tmp_path, result):
    with pytest.raises(InvalidInputError):
        figures.write_figures(dive_plan, tmp_path / "out", result=result)
    assert not (tmp_path / "out").exists()


def test_path_under_a_regular_file_raises_output_path_error(dive_plan, tmp_path):
    blocker = tmp_path / "plain_file"
    blocker.write_text("not a folder")
    target = blocker / "figs"
    with pytest.raises(OutputPathError) as info:
        figures.write_figures(dive_plan, target)
    assert str(target) in str(info.value)
    assert isinstance(info.value, OSError)
    assert listing(tmp_path) == ["plain_file"]
    assert blocker.read_text() == "not a folder"


def test_out_dir_that_is_a_file_raises_output_path_error(dive_plan, tmp_path):
    blocker = tmp_path / "figs"
    blocker.write_text("x")
    with pytest.raises(OutputPathError, match="figs"):
        figures.write_figures(dive_plan, blocker)
    assert listing(tmp_path) == ["figs"]


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0,
                    reason="root ignores folder permissions")
def test_read_only_folder_raises_output_path_error(dive_plan, tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        with pytest.raises(OutputPathError, match="ro"):
            figures.write_figures(dive_plan, folder)
        assert listing(folder) == []
    finally:
        folder.chmod(0o700)


def test_failed_save_leaves_no_partial_file_and_keeps_the_old_one(dive_plan, tmp_path, monkeypatch):
    figures.write_figures(dive_plan, tmp_path)
    before = {name: (tmp_path / name).read_bytes() for name in listing(tmp_path)}

    def broken_savefig(self, handle, **kwargs):
        handle.write(b"\x89PNG partial")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", broken_savefig)
    with pytest.raises(OutputPathError, match=r"states\.png"):
        figures.write_figures(dive_plan, tmp_path)
    assert listing(tmp_path) == sorted(before)  # the temp file was removed
    for name, data in before.items():
        assert (tmp_path / name).read_bytes() == data


def test_non_os_failure_also_cleans_up(dive_plan, tmp_path, monkeypatch):
    def broken_savefig(self, handle, **kwargs):
        handle.write(b"partial")
        raise RuntimeError("renderer crashed")

    monkeypatch.setattr(Figure, "savefig", broken_savefig)
    with pytest.raises(RuntimeError, match="renderer crashed"):
        figures.write_figures(dive_plan, tmp_path)
    assert listing(tmp_path) == []


@pytest.mark.parametrize("formats", [("pdf",), ("png", "jpeg"), (), [3], "gif"])
def test_unknown_format_raises_invalid_input(dive_plan, tmp_path, formats):
    with pytest.raises(InvalidInputError):
        figures.write_figures(dive_plan, tmp_path / "out", formats=formats)
    assert not (tmp_path / "out").exists()


def test_not_a_plan_is_rejected(tmp_path):
    with pytest.raises(InvalidInputError, match="Plan"):
        figures.write_figures({"T": 1.0}, tmp_path)
    with pytest.raises(InvalidInputError, match="Plan"):
        figures.controls_figure(None)


# --------------------------------------------------------------------------- figures


def test_each_figure_function_returns_a_figure(dive_plan):
    built = figures.make_figures(dive_plan)
    assert list(built) == list(figures.FIGURE_NAMES)
    for fig in built.values():
        assert isinstance(fig, Figure)
        assert fig.get_dpi() == figures.DPI


def test_switching_times_are_marked(dive_plan):
    for fig in (figures.states_figure(dive_plan), figures.controls_figure(dive_plan)):
        ax = fig.axes[0]
        vertical = [line.get_xdata()[0] for line in ax.get_lines()
                    if len(line.get_xdata()) == 2 and line.get_xdata()[0] == line.get_xdata()[1]]
        assert any(math.isclose(x, dive_plan.t1) for x in vertical)
        assert any(math.isclose(x, dive_plan.t2) for x in vertical)


def test_h_curves_plot_the_reduced_system(dive_plan):
    fig = figures.h_curves_figure(dive_plan)
    lines = {line.get_label(): line for line in fig.axes[0].get_lines()}
    h1 = next(line for label, line in lines.items() if label.startswith("$h_1"))
    eta = np.asarray(h1.get_xdata())
    assert eta.min() <= -2 * math.pi and eta.max() >= 2 * math.pi
    plan = dive_plan
    red = ReducedSystem.at_target(InertiaConstants.of(plan.params), plan.xr[0], plan.xr[1],
                                  plan.P0, plan.u_max)
    np.testing.assert_allclose(h1.get_ydata(), red.H(eta, -1))


def test_phase_portrait_path_ends_at_the_origin(dive_plan):
    fig = figures.phase_portrait_figure(dive_plan)
    paths = [line for line in fig.axes[0].get_lines() if line.get_color() == figures.BODY_COLOR
             and len(line.get_xdata()) > 10]
    assert len(paths) == 2  # phase 1, and phases 2-3
    later = paths[1]
    assert abs(later.get_xdata()[-1]) < 1e-9 and abs(later.get_ydata()[-1]) < 1e-9
    q3_t1 = dive_plan.theta_t1 - dive_plan.x_final[2]
    assert math.isclose(later.get_ydata()[0], q3_t1, abs_tol=1e-9)


@pytest.mark.parametrize("case", reachable_random_cases(3, seed=11), ids=lambda c: f"P0={c.P0:.0f}")
def test_figures_draw_for_random_plans(case):
    planned = gymnast_mj.plan(case.params, case.x0, case.xr, case.P0, case.u_max)
    for alternative in (planned, *planned.alternatives[:1]):
        for fig in figures.make_figures(alternative).values():
            fig.canvas.draw()
            image = np.asarray(fig.canvas.buffer_rgba())
            assert float(np.std(image)) > 0.0


def test_filmstrip_pose_count_and_validation(dive_plan):
    fig = figures.filmstrip_figure(dive_plan, n=5)
    labels = [text.get_text() for text in fig.axes[0].texts if text.get_text().startswith("t =")]
    assert len(labels) == 5
    assert labels[0].startswith("t = 0.000 s") and f"{dive_plan.T:.3f}" in labels[-1]
    single = figures.filmstrip_figure(dive_plan, n=1)
    assert sum(text.get_text().startswith("t =") for text in single.axes[0].texts) == 1
    for bad in (0, -1, 2.5, True, 1000):
        with pytest.raises(InvalidInputError):
            figures.filmstrip_figure(dive_plan, n=bad)


def test_module_avoids_pyplot_and_mujoco(tmp_path):
    code = (
        "import sys\n"
        "import gymnast_mj\n"
        "from gymnast_mj.case import DIVE\n"
        "from gymnast_mj.figures import write_figures\n"
        "p = gymnast_mj.plan(DIVE.params, DIVE.x0, DIVE.xr, DIVE.P0, DIVE.u_max)\n"
        f"write_figures(p, {str(tmp_path)!r}, formats=('png', 'svg'))\n"
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'\n"
        "assert 'mujoco' not in sys.modules, 'mujoco imported'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)
    assert len(listing(tmp_path)) == 10


# --------------------------------------------------------------------------- geometry


def test_pose_points_puts_the_com_where_asked_and_keeps_limb_lengths():
    p = DIVE.params
    rng = np.random.default_rng(7)
    states = rng.uniform(-4.0, 4.0, size=(50, 3))
    com = np.array([1.5, -0.25])
    pts = figures.pose_points(p, states, com=com)
    for point in pts.values():
        assert point.shape == (50, 2)
    weighted = (p.M * pts["torso_cg"] + p.m1 * pts["arm_cg"] + p.m2 * pts["leg_cg"]) / p.total_mass
    np.testing.assert_allclose(weighted, np.broadcast_to(com, (50, 2)), atol=1e-12)
    np.testing.assert_allclose(pts["com"], np.broadcast_to(com, (50, 2)))

    def dist(a, b):
        return np.linalg.norm(pts[a] - pts[b], axis=-1)

    np.testing.assert_allclose(dist("shoulder", "hip"), 2 * p.r)
    np.testing.assert_allclose(dist("torso_cg", "shoulder"), p.r)
    np.testing.assert_allclose(dist("shoulder", "hand"), 2 * p.l1)
    np.testing.assert_allclose(dist("shoulder", "arm_cg"), p.l1)
    np.testing.assert_allclose(dist("hip", "foot"), 2 * p.l2)
    np.testing.assert_allclose(dist("hip", "leg_cg"), p.l2)


def test_pose_points_angles():
    p = DIVE.params
    theta, psi1, psi2 = 0.3, 0.7, -0.4
    pts = figures.pose_points(p, (psi1, psi2, theta))
    axis = pts["shoulder"] - pts["hip"]
    arm = pts["hand"] - pts["shoulder"]
    leg = pts["foot"] - pts["hip"]
    assert math.isclose(math.atan2(axis[1], axis[0]), theta)
    assert math.isclose(math.atan2(arm[1], arm[0]), theta - psi1)
    assert math.isclose(math.atan2(-leg[1], -leg[0]), theta - psi2)
    # Stretched posture (psi = 0): hand, shoulder, hip and foot on one line along e(theta).
    straight = figures.pose_points(p, (0.0, 0.0, theta))
    for name in ("hand", "foot"):
        d = straight[name] - straight["torso_cg"]
        assert abs(d[0] * math.sin(theta) - d[1] * math.cos(theta)) < 1e-12
    with pytest.raises(InvalidInputError):
        figures.pose_points(p, (0.0, 1.0))


def test_pose_geometry_carries_the_plans_angular_momentum(dive_plan):
    """The drawn bodies move with angular momentum P0 about their COM (paper eq. 1)."""
    plan, p, h = dive_plan, dive_plan.params, 1e-6
    for t in (0.5 * plan.t1, 0.5 * (plan.t1 + plan.t2), 0.5 * (plan.t2 + plan.T)):
        x_m, x_p = plan.x(t - h), plan.x(t + h)
        at, before, after = (figures.pose_points(p, x) for x in (plan.x(t), x_m, x_p))
        momentum = 0.0
        for name, mass in (("torso_cg", p.M), ("arm_cg", p.m1), ("leg_cg", p.m2)):
            r = at[name]
            v = (after[name] - before[name]) / (2 * h)
            momentum += mass * (r[0] * v[1] - r[1] * v[0])
        rate = (x_p - x_m) / (2 * h)
        momentum += p.J * rate[2] + p.J1 * (rate[2] - rate[0]) + p.J2 * (rate[2] - rate[1])
        assert math.isclose(momentum, plan.P0, rel_tol=1e-6)
