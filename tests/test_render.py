"""Tests of gymnast_mj.render: videos of a simulated run, rendered offscreen (EGL, Mesa on CPUs).

Kept fast: a 0.27 s plan, small frames, low frame rates.
"""

from __future__ import annotations

import dataclasses
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

import gymnast_mj
from gymnast_mj import InvalidInputError, OutputPathError, RenderBackendError
from gymnast_mj.case import DIVE
from gymnast_mj.render import FrameRenderer, frame_times, render
from gymnast_mj.result import SimResult
from gymnast_mj.simulate import simulate

W, H = 320, 240


@pytest.fixture(scope="module")
def short_result() -> SimResult:
    """A quick one-radian turn (T = 0.27 s)."""
    p = gymnast_mj.plan(DIVE.params, DIVE.x0, (0.0, 0.0, DIVE.x0[2] + 1.0), DIVE.P0, 8.0)
    return simulate(p, timestep=2e-3)


@pytest.fixture(scope="module")
def dive_result(dive_plan) -> SimResult:
    return simulate(dive_plan, timestep=2e-3)


@pytest.fixture(scope="module")
def saved_result(short_result, tmp_path_factory) -> Path:
    return short_result.save(tmp_path_factory.mktemp("saved") / "short.npz")


def listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def green(image: np.ndarray) -> int:
    """Pixels tinted like the ghost (green well above red and blue)."""
    i = image.astype(int)
    return int(np.sum((i[..., 1] > i[..., 0] + 20) & (i[..., 1] > i[..., 2] + 20)))


def body_mask(image: np.ndarray) -> np.ndarray:
    """Skin, suit and ghost pixels: red well above blue (the backdrop is blue-grey)."""
    i = image.astype(int)
    return i[..., 0] > i[..., 2] + 30


# --------------------------------------------------------------------------- frame times


def test_frame_times_pace_simulated_time():
    t = frame_times(1.0, fps=10)
    assert len(t) == 11 and t[0] == 0.0 and t[-1] == 1.0
    np.testing.assert_allclose(np.diff(t), 0.1)
    slow = frame_times(1.0, fps=10, slowmo=2.0)
    assert len(slow) == 21 and slow[-1] == 1.0
    np.testing.assert_allclose(np.diff(slow), 0.05)
    odd = frame_times(0.26, fps=10)  # the last frame shows the final state
    np.testing.assert_allclose(odd, [0.0, 0.1, 0.2, 0.26])
    assert len(frame_times(0.0, fps=30)) == 1


@pytest.mark.parametrize("kwargs", [{"fps": 0}, {"fps": -1}, {"fps": math.nan}, {"slowmo": 0},
                                    {"slowmo": math.inf}, {"fps": "fast"}])
def test_frame_times_rejects_bad_rates(kwargs):
    with pytest.raises(InvalidInputError):
        frame_times(1.0, **kwargs)


# --------------------------------------------------------------------------- videos


def test_mp4_reads_back_with_expected_frames(short_result, tmp_path):
    out = render(short_result, tmp_path / "short.mp4", fps=30, width=W, height=H)
    assert out == tmp_path / "short.mp4"
    assert listing(tmp_path) == ["short.mp4"]  # no temporary file left beside it
    frames = iio.imread(out)
    expected = math.ceil(short_result.t[-1] * 30 - 1e-9) + 1
    assert frames.shape == (expected, H, W, 3)
    assert all(frame.std() > 10.0 for frame in frames)  # not blank
    assert os.stat(out).st_mode & 0o777 == 0o666 & ~_umask()


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def test_body_rotates_between_first_and_last_frame(short_result, tmp_path):
    out = render(short_result, tmp_path / "turn.mp4", fps=20, width=W, height=H, overlay=False)
    frames = iio.imread(out).astype(float)
    middle = (slice(H // 6, 5 * H // 6), slice(W // 4, 3 * W // 4))
    assert np.abs(frames[0][middle] - frames[-1][middle]).mean() > 2.0
    # The principal axis of the body's pixels turns with theta (~1 rad, psi changes too).
    angles = []
    for frame in (frames[0], frames[-1]):
        ys, xs = np.nonzero(body_mask(frame))
        cov = np.cov(np.stack([xs, ys]))
        _, v = np.linalg.eigh(cov)
        angles.append(math.atan2(v[1, -1], v[0, -1]))
    turn = abs((angles[1] - angles[0] + math.pi / 2) % math.pi - math.pi / 2)
    assert turn > math.radians(20)


@pytest.mark.parametrize("size", [(640, 480), (1280, 720)])
def test_whole_dive_stays_in_frame(dive_result, size):
    width, height = size
    with FrameRenderer(dive_result, width=width, height=height, overlay=False) as frames:
        for t in np.linspace(0.0, dive_result.t[-1], 9):
            mask = body_mask(frames.frame(t))
            ys, xs = np.nonzero(mask)
            assert mask.sum() > 0.005 * width * height
            assert xs.min() > 0 and ys.min() > 0
            assert xs.max() < width - 1 and ys.max() < height - 1
            # The COM is at the origin and the camera tracks it: the body is about centred.
            assert abs(xs.mean() - width / 2) < width / 4
            assert abs(ys.mean() - height / 2) < height / 4


def test_ghost_shows_the_plan(short_result):
    late = dataclasses.replace(short_result, psi1=short_result.psi1 + 0.5)
    counts = {}
    for name, result in (("agree", short_result), ("differ", late)):
        for ghost in (False, True):
            with FrameRenderer(result, width=W, height=H, ghost=ghost, overlay=False) as frames:
                counts[name, ghost] = green(frames.frame(0.1))
    assert counts["agree", False] < 10 and counts["differ", False] < 10
    assert counts["agree", True] > 100  # a rim around the body
    assert counts["differ", True] > counts["agree", True] + 100  # the planned arm on its own


def test_overlay_box_in_the_top_left_corner(short_result):
    with FrameRenderer(short_result, width=640, height=480, overlay=True) as frames:
        with_text = frames.frame(0.2)
    with FrameRenderer(short_result, width=640, height=480, overlay=False) as frames:
        plain = frames.frame(0.2)
    corner = (slice(0, 120), slice(0, 160))
    assert np.abs(with_text[corner].astype(int) - plain[corner]).mean() > 5.0
    text = with_text[corner].min(axis=-1)
    assert np.sum(text > 200) > 200  # white glyphs
    assert with_text[corner].mean() < plain[corner].mean()  # on a dark box
    rest = (slice(200, None), slice(None))
    np.testing.assert_array_equal(with_text[rest], plain[rest])


def test_overlay_text_changes_with_time(short_result):
    with FrameRenderer(short_result, width=W, height=H, ghost=False) as frames:
        a, b = frames.frame(0.0), frames.frame(0.25)
    corner = (slice(0, 70), slice(0, 110))
    assert np.any(a[corner] != b[corner])


def test_gif(short_result, tmp_path):
    out = render(short_result, tmp_path / "short.gif", fps=10, width=160, height=96)
    frames = iio.imread(out)
    assert frames.shape[:3] == (len(frame_times(short_result.t[-1], 10)), 96, 160)
    assert listing(tmp_path) == ["short.gif"]


def test_gif_refuses_rates_players_cannot_show(short_result, tmp_path):
    with pytest.raises(InvalidInputError, match="GIF"):
        render(short_result, tmp_path / "fast.gif", fps=60, width=160, height=96)
    assert listing(tmp_path) == []


def test_slowmo_lengthens_the_video(short_result, tmp_path):
    out = render(short_result, tmp_path / "slow.mp4", fps=10, slowmo=2.0, width=160, height=96)
    assert iio.imread(out).shape[0] == len(frame_times(short_result.t[-1], 10, 2.0))
    assert len(frame_times(short_result.t[-1], 10, 2.0)) > len(frame_times(short_result.t[-1], 10))


def test_replaces_an_existing_file(short_result, tmp_path):
    target = tmp_path / "old.mp4"
    target.write_bytes(b"old")
    render(short_result, target, fps=10, width=160, height=96)
    assert iio.imread(target).shape[1:] == (96, 160, 3)
    assert listing(tmp_path) == ["old.mp4"]


def test_progress_bar(short_result, tmp_path, capsys):
    render(short_result, tmp_path / "p.mp4", fps=10, width=160, height=96, progress=True)
    assert "frame" in capsys.readouterr().err
    render(short_result, tmp_path / "q.mp4", fps=10, width=160, height=96, progress=False)
    assert capsys.readouterr().err == ""


# --------------------------------------------------------------------------- errors


@pytest.mark.parametrize("kwargs", [
    {"width": 321}, {"width": 0}, {"height": -2}, {"width": 320.0}, {"height": True},
    {"width": 1922}, {"height": 1082}, {"fps": 0}, {"slowmo": -1.0}, {"camera": "nope"},
    {"camera": 7},
])
def test_bad_arguments(short_result, tmp_path, kwargs):
    args = {"fps": 10, "width": 160, "height": 96} | kwargs
    with pytest.raises(InvalidInputError):
        render(short_result, tmp_path / "bad.mp4", **args)
    assert listing(tmp_path) == []


def test_bad_suffix_and_result(short_result, tmp_path):
    with pytest.raises(InvalidInputError, match=r"\.mp4 or \.gif"):
        render(short_result, tmp_path / "video.avi")
    with pytest.raises(InvalidInputError, match="SimResult"):
        render(object(), tmp_path / "video.mp4")  # type: ignore[arg-type]


def test_unwritable_output(short_result, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(OutputPathError, match="cannot write") as info:
        render(short_result, blocker / "video.mp4", fps=10, width=160, height=96)
    assert str(blocker / "video.mp4") in str(info.value)
    (tmp_path / "folder.mp4").mkdir()
    with pytest.raises(OutputPathError, match="folder"):
        render(short_result, tmp_path / "folder.mp4", fps=10, width=160, height=96)
    assert listing(tmp_path) == ["file", "folder.mp4"]
    assert listing(tmp_path / "folder.mp4") == []


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root ignores permissions")
def test_read_only_folder(short_result, tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        with pytest.raises(OutputPathError, match="cannot write"):
            render(short_result, folder / "video.mp4", fps=10, width=160, height=96)
        assert listing(folder) == []
    finally:
        folder.chmod(0o700)


@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_interrupt_leaves_no_file(short_result, tmp_path, monkeypatch, suffix):
    calls = []
    original = FrameRenderer.frame

    def interrupted(self, t):
        calls.append(t)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return original(self, t)

    monkeypatch.setattr(FrameRenderer, "frame", interrupted)
    with pytest.raises(KeyboardInterrupt):
        render(short_result, tmp_path / f"cut{suffix}", fps=30, width=160, height=96)
    assert listing(tmp_path) == []


def test_closed_renderer_refuses(short_result):
    frames = FrameRenderer(short_result, width=160, height=96)
    frames.close()
    frames.close()
    with pytest.raises(InvalidInputError, match="closed"):
        frames.frame(0.0)


# --------------------------------------------------------------------------- GL backends


def _run(code: str, env_changes: dict[str, str | None], cwd: Path
         ) -> subprocess.CompletedProcess[str]:
    """Run Python code in a fresh interpreter (MUJOCO_GL is read at mujoco's first import)."""
    env = dict(os.environ)
    for key, value in env_changes.items():
        if value is None:
            env.pop(key, None)
        else:
            env[key] = value
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], env=env, cwd=cwd,
                          capture_output=True, text=True, timeout=120)


_RENDER_SAVED = """
    import sys
    from pathlib import Path
    import gymnast_mj.render as render_module
    from gymnast_mj import RenderBackendError
    from gymnast_mj.result import SimResult
    result = SimResult.load(sys.argv[1] if len(sys.argv) > 1 else {saved!r})
    out = Path({out!r})
    try:
        render_module.render(result, out, fps=10, width=160, height=96)
    except RenderBackendError as exc:
        print("BACKEND:", exc)
    else:
        print("RENDERED", out.exists())
"""


@pytest.mark.parametrize("backend", ["osmesa", "glfw", "bogus"])
def test_missing_backend_names_mujoco_gl(saved_result, tmp_path, backend):
    code = _RENDER_SAVED.format(saved=str(saved_result), out=str(tmp_path / "v.mp4"))
    proc = _run(code, {"MUJOCO_GL": backend, "DISPLAY": None, "WAYLAND_DISPLAY": None,
                       "PYOPENGL_PLATFORM": None}, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("BACKEND:"), proc.stdout + proc.stderr
    message = proc.stdout
    assert f"MUJOCO_GL is '{backend}'" in message
    assert "libegl1" in message and "libosmesa6" in message
    assert listing(tmp_path) in ([], ["MUJOCO_LOG.TXT"])


def test_import_survives_a_broken_backend(tmp_path):
    proc = _run("import gymnast_mj.render; print('ok')", {"MUJOCO_GL": "osmesa"}, tmp_path)
    assert proc.returncode == 0 and proc.stdout.strip() == "ok", proc.stderr


def test_renders_after_mujoco_was_imported_without_mujoco_gl(saved_result, tmp_path):
    """mujoco.Renderer would keep glfw here (no display); render picks EGL itself."""
    code = "import mujoco, gymnast_mj.simulate\n" + textwrap.dedent(
        _RENDER_SAVED.format(saved=str(saved_result), out=str(tmp_path / "v.mp4")))
    proc = _run(code, {"MUJOCO_GL": None, "DISPLAY": None, "WAYLAND_DISPLAY": None,
                       "PYOPENGL_PLATFORM": None}, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "RENDERED True", proc.stdout + proc.stderr


def test_backend_error_type():
    assert issubclass(RenderBackendError, RuntimeError)
