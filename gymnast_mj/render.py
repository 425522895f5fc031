"""Videos of a simulated run: MuJoCo's gymnast, the plan as a translucent ghost, a text overlay.

:func:`render` writes an H.264 ``.mp4`` (streamed through ffmpeg, so memory stays small) or an
animated ``.gif``, atomically. :class:`FrameRenderer` renders single frames (numpy RGB arrays)
at any simulated time; :func:`frame_times` says which times a video shows.

Each frame shows the state recorded by :func:`gymnast_mj.simulate.simulate` at that time
(psi1, psi2 and theta linearly interpolated between the nonuniform samples), rebuilt with the
system COM at the origin; the planner's predicted pose behind it as a translucent green ghost
(where the two agree only a thin green rim shows around the body, where they differ the
planned limbs show on their own); and a box in the top-left corner with the time [s], the
phase (1, 2 or 3, from the switch times) and the body angle theta [deg].

Rendering is offscreen OpenGL chosen by ``MUJOCO_GL``: this module sets it to ``egl`` unless it
is already set (EGL works headless, on Mesa's llvmpipe on CPUs and natively on NVIDIA GPUs).
MuJoCo is imported lazily and the GL context is picked from ``MUJOCO_GL`` when a renderer is
made, so importing this module never fails and works after other modules imported mujoco; a
backend that does not work raises :class:`RenderBackendError` when the first renderer is made.
On a software renderer (llvmpipe) multisampling costs about 2.5x, so it is off there by default.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import importlib
import math
import os
import sys
import tempfile
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gymnast_mj.errors import InvalidInputError, OutputPathError, RenderBackendError
from gymnast_mj.params import GymnastParams
from gymnast_mj.result import SimResult

# Before anything imports mujoco (nothing above does; mujoco itself is imported lazily).
os.environ.setdefault("MUJOCO_GL", "egl")

__all__ = ["FORMATS", "GIF_MAX_FPS", "FrameRenderer", "frame_times", "render"]

FORMATS: tuple[str, ...] = (".mp4", ".gif")
"""Output suffixes :func:`render` accepts (case-insensitive)."""

GIF_MAX_FPS = 50.0
"""Highest GIF frame rate: GIF delays are whole centiseconds and players slow down those < 2."""

GHOST_RGBA: tuple[float, float, float, float] = (0.55, 1.0, 0.35, 0.3)
"""Colour of the planned-pose ghost (light green, unlike the suit, skin and backdrop)."""

GHOST_DEPTH = 1.25
"""The ghost is drawn this many times farther from the camera than the plan puts it: the same
picture, but behind the simulated body, so that the two never z-fight."""

GHOST_HALO = 0.03
"""Extra radius [m] of the ghost's parts: the rim that shows around the body where they agree."""

SOFTWARE_GL = ("llvmpipe", "softpipe", "swrast", "software")
"""GL_RENDERER substrings of software rasterizers (no multisampling by default there)."""

_TEXT_RGB = np.array([255.0, 255.0, 255.0], dtype=np.float32)
_BOX_ALPHA = 0.55
_CHARSET = "".join(chr(c) for c in range(32, 127)) + "θ°×−Δ"


# --------------------------------------------------------------------------- backend


def _backend_error(exc: BaseException) -> RenderBackendError:
    value = os.environ.get("MUJOCO_GL")
    shown = "unset" if value is None else repr(value)
    return RenderBackendError(
        f"no OpenGL backend works for offscreen rendering: MUJOCO_GL is {shown} "
        f"({type(exc).__name__}: {exc}). MUJOCO_GL=egl needs libEGL and Mesa "
        "(apt-get install libegl1 libgl1-mesa-dri) or an NVIDIA driver; MUJOCO_GL=osmesa needs "
        "libosmesa6 (apt-get install libosmesa6); MUJOCO_GL=glfw needs a display. Set it in the "
        "environment before Python starts, e.g. MUJOCO_GL=egl gymnast-mj ..."
    )


def _mujoco() -> ModuleType:
    """``import mujoco``, turning a broken OpenGL backend into :class:`RenderBackendError`.

    MuJoCo loads its GL platform at import: a missing OSMesa raises AttributeError there, an
    unknown MUJOCO_GL value RuntimeError.
    """
    try:
        import mujoco
    except Exception as exc:
        raise _backend_error(exc) from exc
    return mujoco


_GL_MODULES = {"egl": "mujoco.egl", "osmesa": "mujoco.osmesa", "glfw": "mujoco.glfw",
               "cgl": "mujoco.cgl"}
_GL_OFF = ("disable", "disabled", "off", "false", "0")


def _gl_context_class() -> Any:
    """The GL context class for ``MUJOCO_GL`` as it is now.

    Chosen here rather than taken from :class:`mujoco.Renderer`, which keeps the backend of the
    first ``import mujoco`` anywhere in the process: that is glfw (it needs a display) whenever
    mujoco was imported, e.g. by :mod:`gymnast_mj.simulate`, before this module set egl.
    """
    value = os.environ.get("MUJOCO_GL", "").strip().lower()
    if value in _GL_OFF:
        raise RuntimeError("rendering is disabled")
    name = _GL_MODULES.get(value, "mujoco.gl_context")
    cls = getattr(importlib.import_module(name), "GLContext", None)
    if cls is None:
        raise RuntimeError(f"{name} has no GLContext")
    return cls


def _gl_renderer_name() -> str:
    """GL_RENDERER of the current context ('' when it cannot be read)."""
    try:
        from OpenGL import GL

        name = GL.glGetString(GL.GL_RENDERER)
    except Exception:
        return ""
    return name.decode(errors="replace") if isinstance(name, bytes) else str(name or "")


class _Offscreen:
    """An offscreen MuJoCo framebuffer of one size, with its GL context and scene.

    ``antialias`` None: the scene's multisampling on hardware GL, none on software GL.
    """

    def __init__(self, mj: ModuleType, model: Any, width: int, height: int,
                 antialias: bool | None) -> None:
        self._mj = mj
        self._gl: Any = None
        self._mjr: Any = None
        try:
            self._gl = _gl_context_class()(width, height)
            self._gl.make_current()
            self.gl_renderer = _gl_renderer_name()
            if antialias is None:
                antialias = not any(s in self.gl_renderer.lower() for s in SOFTWARE_GL)
            if not antialias:
                model.vis.quality.offsamples = 0
            self.antialias = bool(antialias and model.vis.quality.offsamples > 0)
            # The framebuffer needs only this size (smaller buffers resolve faster).
            model.vis.global_.offwidth, model.vis.global_.offheight = width, height
            self._mjr = mj.MjrContext(model, mj.mjtFontScale.mjFONTSCALE_150)
            mj.mjr_setBuffer(mj.mjtFramebuffer.mjFB_OFFSCREEN, self._mjr)
        except Exception as exc:
            self.close()
            raise _backend_error(exc) from exc
        self.scene = mj.MjvScene(model, maxgeom=4 * model.ngeom + 100)
        self._rect = mj.MjrRect(0, 0, width, height)
        self._rgb = np.empty((height, width, 3), dtype=np.uint8)

    def render(self) -> NDArray[np.uint8]:
        """The scene as a new (height, width, 3) image, top row first."""
        mj = self._mj
        self._gl.make_current()
        mj.mjr_render(self._rect, self.scene, self._mjr)
        mj.mjr_readPixels(self._rgb, None, self._rect, self._mjr)
        return self._rgb[::-1].copy()

    def close(self) -> None:
        if self._mjr is not None:
            self._gl.make_current()
            self._mjr.free()
            self._mjr = None
        if self._gl is not None:
            self._gl.free()
            self._gl = None


# --------------------------------------------------------------------------- frame times


def frame_times(duration: float, fps: float = 60.0, slowmo: float = 1.0) -> NDArray[np.float64]:
    """Simulated times [s] (from 0) of the frames of a video of a ``duration``-second motion.

    Frame k shows time k / (fps slowmo), so with ``slowmo`` = 2 the video lasts twice as long
    as the motion; the last frame shows exactly ``duration`` (it may follow its predecessor
    after less than a frame period). There are ceil(duration fps slowmo) + 1 frames.
    """
    fps = _positive("fps", fps)
    slowmo = _positive("slowmo", slowmo)
    try:
        duration = float(duration)
    except (TypeError, ValueError):
        raise InvalidInputError(f"duration must be a number of seconds, got {duration!r}") from None
    if not (math.isfinite(duration) and duration >= 0.0):
        raise InvalidInputError(f"duration must be finite and >= 0 s, got {duration!r}")
    step = 1.0 / (fps * slowmo)
    count = math.ceil(duration / step - 1e-9) + 1
    return np.minimum(np.arange(count) * step, duration)


def _positive(name: str, value: object) -> float:
    if isinstance(value, bool):
        raise InvalidInputError(f"{name} must be a number > 0, got {value!r}")
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number > 0, got {value!r}") from None
    if not (math.isfinite(number) and number > 0.0):
        raise InvalidInputError(f"{name} must be finite and > 0, got {value!r}")
    return number


def _even_size(name: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise InvalidInputError(f"{name} must be an even positive int (pixels), got {value!r}")
    if value <= 0 or value % 2:
        raise InvalidInputError(
            f"{name} must be an even positive number of pixels (H.264 needs even sizes), "
            f"got {value}"
        )
    return int(value)


# --------------------------------------------------------------------------- text overlay


@dataclasses.dataclass(frozen=True)
class _Font:
    """Coverage bitmaps (0..1) of monospace glyphs, one ``slot`` per character.

    A character's advance box starts ``margin`` pixels into its slot, which is wider than the
    advance so that glyphs that overhang it keep their ink.
    """

    slots: dict[str, NDArray[np.float32]]
    advance: float
    margin: int
    height: int


@functools.lru_cache(maxsize=8)
def _font(px: int) -> _Font:
    """DejaVu Sans Mono Bold at ``px`` pixels per em, rasterized once by matplotlib's Agg."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.font_manager import FontProperties
    from matplotlib.transforms import IdentityTransform

    prop = FontProperties(family="DejaVu Sans Mono", weight="bold", size=px)
    measure = FigureCanvasAgg(Figure(dpi=72)).get_renderer()
    advance = measure.get_text_width_height_descent("0" * 20, prop, ismath=False)[0] / 20.0
    margin = math.ceil(0.2 * px) + 1
    baseline = math.ceil(0.95 * px) + 1
    height = baseline + math.ceil(0.28 * px) + 1
    slot_w = math.ceil(advance) + 2 * margin
    cols = 16
    rows = math.ceil(len(_CHARSET) / cols)
    fig = Figure(figsize=(cols * slot_w / 72.0, rows * height / 72.0), dpi=72)
    fig.patch.set_alpha(0.0)
    canvas = FigureCanvasAgg(fig)
    fig_h = round(fig.bbox.height)
    for i, char in enumerate(_CHARSET):
        row, col = divmod(i, cols)
        fig.text(col * slot_w + margin, fig_h - (row * height + baseline), char,
                 fontproperties=prop, color="white", ha="left", va="baseline",
                 transform=IdentityTransform())
    canvas.draw()
    alpha = np.asarray(canvas.buffer_rgba())[..., 3].astype(np.float32) / 255.0
    slots = {}
    for i, char in enumerate(_CHARSET):
        row, col = divmod(i, cols)
        slot = alpha[row * height:(row + 1) * height, col * slot_w:(col + 1) * slot_w]
        if slot.shape != (height, slot_w):  # the canvas came out a pixel short
            slot = np.pad(slot, ((0, height - slot.shape[0]), (0, slot_w - slot.shape[1])))
        slots[char] = np.ascontiguousarray(slot)
    return _Font(slots=slots, advance=advance, margin=margin, height=height)


def _text_mask(font: _Font, text: str) -> NDArray[np.float32]:
    """Coverage (height, width) of one line of text; unknown characters show as '?'."""
    slot_w = next(iter(font.slots.values())).shape[1]
    width = math.ceil(len(text) * font.advance) + 2 * font.margin
    mask = np.zeros((font.height, width), dtype=np.float32)
    for i, char in enumerate(text):
        if char == " ":
            continue
        x = round(i * font.advance)
        region = mask[:, x:x + slot_w]
        np.maximum(region, font.slots.get(char, font.slots["?"])[:, :region.shape[1]], out=region)
    return mask


def _blend(region: NDArray[np.uint8], alpha: NDArray[np.float32], rgb: NDArray[np.float32]
           ) -> None:
    """region = region (1 - alpha) + rgb alpha, in place (region and alpha same height/width)."""
    a = alpha[..., None]
    region[...] = (region * (1.0 - a) + rgb * a + 0.5).astype(np.uint8)


def _draw_overlay(frame: NDArray[np.uint8], lines: list[tuple[str, NDArray[np.float32]]]) -> None:
    """White (or coloured) text with a dark shadow on a dark translucent box, top left."""
    height, width = frame.shape[:2]
    px = max(9, round(height / 26))
    font = _font(px)
    masks = [(_text_mask(font, text), rgb) for text, rgb in lines]
    line_h = round(1.15 * px)
    pad = max(2, round(0.4 * px))
    shadow = max(1, round(px / 14))
    box_w = min(width, max(m.shape[1] for m, _ in masks) + 2 * pad - 2 * font.margin + shadow)
    box_h = min(height, (len(masks) - 1) * line_h + font.height + 2 * pad - round(0.2 * px))
    corner = max(2, round(0.015 * height))
    x0, y0 = corner, corner
    x1, y1 = min(width, x0 + box_w), min(height, y0 + box_h)
    if x1 <= x0 or y1 <= y0:
        return
    box = frame[y0:y1, x0:x1]
    box[...] = (box * (1.0 - _BOX_ALPHA) + 0.5).astype(np.uint8)
    for n, (mask, rgb) in enumerate(masks):
        top = y0 + pad + n * line_h - round(0.1 * px)
        left = x0 + pad - font.margin
        for dx, dy, color in ((shadow, shadow, np.zeros(3, np.float32)), (0, 0, rgb)):
            ty, tx = top + dy, left + dx
            sy, sx = max(0, -ty), max(0, -tx)
            h = min(mask.shape[0], y1 - ty)
            w = min(mask.shape[1], x1 - tx)
            if h > sy and w > sx:
                _blend(frame[ty + sy:ty + h, tx + sx:tx + w], mask[sy:h, sx:w], color)


def _phase(t: float, switch_times: tuple[float, float]) -> int:
    t1, t2 = switch_times
    return 1 if t < t1 else 2 if t < t2 else 3


# --------------------------------------------------------------------------- frames


class FrameRenderer:
    """Offscreen renderer of one simulated run; use it as a context manager (it holds a GL
    context, which :meth:`close` frees).

    Args:
        result: a :class:`SimResult` (its ``plan`` data supplies the body parameters).
        width, height: frame size [pixels], even, at most the scene's offscreen buffer
            (1920 x 1080).
        camera: camera name or id in ``models/gymnast/scene.xml`` (default ``side``).
        ghost: draw the planned pose as a translucent ghost.
        overlay: draw the time / phase / theta box.
        slowmo: only labels the overlay ("2× slow motion"); :func:`frame_times` paces videos.
        antialias: multisample; None: on for hardware GL, off for software GL (llvmpipe).

    Attributes:
        gl_renderer: the GL_RENDERER string ('' if unknown); antialias: whether it multisamples.

    Raises:
        InvalidInputError: bad size, camera or result.
        RenderBackendError: no OpenGL backend works (see ``MUJOCO_GL``).
    """

    def __init__(
        self,
        result: SimResult,
        *,
        width: int = 1280,
        height: int = 720,
        camera: str | int = "side",
        ghost: bool = True,
        overlay: bool = True,
        slowmo: float = 1.0,
        antialias: bool | None = None,
    ) -> None:
        self._offscreen: _Offscreen | None = None
        if not isinstance(result, SimResult):
            raise InvalidInputError(f"render needs a SimResult, got {type(result).__name__}")
        width, height = _even_size("width", width), _even_size("height", height)
        self.slowmo = _positive("slowmo", slowmo)
        try:
            params = GymnastParams.from_mapping(result.plan["params"])
        except (KeyError, TypeError) as exc:
            raise InvalidInputError(f"the result's plan data has no usable params: {exc}") from None
        t = np.asarray(result.t, dtype=float)
        if t.ndim != 1 or t.size < 1 or not np.all(np.diff(t) >= 0.0):
            raise InvalidInputError("result.t must be a non-empty, non-decreasing 1-D array")
        self.result = result
        self.ghost = bool(ghost)
        self.overlay = bool(overlay)
        self._t = t
        self._x = np.stack([result.psi1, result.psi2, result.theta], axis=-1).astype(float)
        self._x_plan = np.asarray(result.x_plan, dtype=float)

        mj = self._mj = _mujoco()
        from gymnast_mj.model import ModelIndex, build_model, torso_quat

        self._torso_quat = torso_quat
        model = self.model = build_model(params, scene=True)
        buffer = (int(model.vis.global_.offwidth), int(model.vis.global_.offheight))
        if width > buffer[0] or height > buffer[1]:
            raise InvalidInputError(
                f"frame size {width}x{height} exceeds the scene's offscreen buffer "
                f"{buffer[0]}x{buffer[1]} (visual/global offwidth, offheight)"
            )
        cam_id = -1
        if isinstance(camera, str):
            cam_id = mj.mj_name2id(model, mj.mjtObj.mjOBJ_CAMERA, camera)
        elif isinstance(camera, int | np.integer) and not isinstance(camera, bool):
            cam_id = int(camera) if 0 <= camera < model.ncam else -1
        if cam_id < 0:
            names = [mj.mj_id2name(model, mj.mjtObj.mjOBJ_CAMERA, i) for i in range(model.ncam)]
            raise InvalidInputError(f"unknown camera {camera!r} (the scene has {names})")
        self.width, self.height = width, height
        self._index = ModelIndex.of(model)
        self._data = mj.MjData(model)
        self._ghost_data = mj.MjData(model)
        self._camera = mj.MjvCamera()
        self._camera.type = mj.mjtCamera.mjCAMERA_FIXED
        self._camera.fixedcamid = cam_id
        self._option = mj.MjvOption()
        self._perturb = mj.MjvPerturb()
        self._offscreen = _Offscreen(mj, model, width, height, antialias)
        self.gl_renderer = self._offscreen.gl_renderer
        self.antialias = self._offscreen.antialias
        flags = self._offscreen.scene.flags
        for flag in (mj.mjtRndFlag.mjRND_SHADOW, mj.mjtRndFlag.mjRND_REFLECTION,
                     mj.mjtRndFlag.mjRND_SKYBOX):  # the backdrop hides the skybox
            flags[flag] = False
        self._ghost_rgba = np.array(GHOST_RGBA, dtype=np.float32)
        self._ghost_rgb = np.array(GHOST_RGBA[:3], dtype=np.float32) * 255.0
        self._radial = {int(mj.mjtGeom.mjGEOM_CAPSULE): 2, int(mj.mjtGeom.mjGEOM_CYLINDER): 2,
                        int(mj.mjtGeom.mjGEOM_SPHERE): 3, int(mj.mjtGeom.mjGEOM_ELLIPSOID): 3,
                        int(mj.mjtGeom.mjGEOM_BOX): 3}

    @property
    def t0(self) -> float:
        """Time of the result's first sample [s]."""
        return float(self._t[0])

    @property
    def duration(self) -> float:
        """Simulated time the result covers [s]."""
        return float(self._t[-1] - self._t[0])

    def close(self) -> None:
        """Free the GL context (idempotent)."""
        if self._offscreen is not None:
            self._offscreen.close()
            self._offscreen = None

    def __enter__(self) -> FrameRenderer:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    def __del__(self) -> None:
        # At interpreter shutdown the GL library may be gone already.
        with contextlib.suppress(Exception):
            self.close()

    def state(self, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(simulated, planned) states (psi1, psi2, theta) [rad] at time ``t`` [s]."""
        sim = np.array([np.interp(t, self._t, self._x[:, i]) for i in range(3)])
        planned = np.array([np.interp(t, self._t, self._x_plan[:, i]) for i in range(3)])
        return sim, planned

    def _pose(self, data: Any, x: NDArray[np.float64]) -> None:
        """Positions for (psi1, psi2, theta) with the system COM at the origin (as simulate)."""
        mj, index, model = self._mj, self._index, self.model
        root = index.root_qpos.start
        data.qpos[index.root_qpos] = [0.0, 0.0, 0.0, *self._torso_quat(x[2])]
        data.qpos[index.joint_qpos] = x[:2]
        mj.mj_kinematics(model, data)
        mj.mj_comPos(model, data)
        data.qpos[root:root + 3] = -data.subtree_com[index.torso_body]
        mj.mj_kinematics(model, data)
        mj.mj_comPos(model, data)
        mj.mj_camlight(model, data)

    def _style_ghost(self, scene: Any, first: int) -> None:
        """Tint the ghost's geoms ``first:`` and move them behind the body, same on screen.

        Each is scaled about the camera's eye by ``GHOST_DEPTH``, which moves it back without
        changing where or how large it appears, and thickened by ``GHOST_HALO``: where plan and
        simulation agree the opaque body hides the ghost but for a thin rim, where they differ
        the planned limb shows on its own.
        """
        eye = np.array(scene.camera[0].pos, dtype=float)
        k = GHOST_DEPTH
        for i in range(first, scene.ngeom):
            geom = scene.geoms[i]
            geom.pos[:] = eye + k * (np.asarray(geom.pos) - eye)
            size = k * np.asarray(geom.size)
            size[:self._radial.get(int(geom.type), 0)] += k * GHOST_HALO
            geom.size[:] = size
            geom.rgba[:] = self._ghost_rgba
            geom.matid = -1
            geom.emission = 0.4
            geom.specular = 0.0

    def frame(self, t: float) -> NDArray[np.uint8]:
        """The picture (height, width, 3) at simulated time ``t`` [s] (clamped to the run)."""
        if self._offscreen is None:
            raise InvalidInputError("this FrameRenderer is closed")
        mj = self._mj
        t = float(np.clip(t, self._t[0], self._t[-1]))
        sim, planned = self.state(t)
        scene = self._offscreen.scene
        self._pose(self._data, sim)
        mj.mjv_updateScene(self.model, self._data, self._option, None, self._camera,
                           mj.mjtCatBit.mjCAT_ALL, scene)
        if self.ghost:
            self._pose(self._ghost_data, planned)
            first = scene.ngeom
            mj.mjv_addGeoms(self.model, self._ghost_data, self._option, self._perturb,
                            mj.mjtCatBit.mjCAT_DYNAMIC, scene)
            self._style_ghost(scene, first)
        image = self._offscreen.render()
        if self.overlay:
            lines = [
                (f"t = {t - self._t[0]:6.3f} s", _TEXT_RGB),
                (f"phase {_phase(t, self.result.switch_times)} of 3", _TEXT_RGB),
                (f"θ = {math.degrees(float(sim[2])):6.1f}°", _TEXT_RGB),
            ]
            if self.ghost:
                lines.append(("ghost: plan", self._ghost_rgb))
            if self.slowmo != 1.0:
                lines.append((f"{self.slowmo:g}× slow motion", _TEXT_RGB))
            _draw_overlay(image, lines)
        return image


# --------------------------------------------------------------------------- writing


def _encoder_threads() -> int:
    """x264 threads: half the CPUs, leaving the rest to a software renderer."""
    try:
        cpus = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cpus = os.cpu_count() or 2
    return max(1, cpus // 2)


class _Mp4Writer:
    """H.264 (yuv420p, crf 20) through mediapy's streaming ffmpeg pipe."""

    def __init__(self, path: Path, width: int, height: int, fps: float) -> None:
        import imageio_ffmpeg
        import mediapy

        mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())
        self._writer = mediapy.VideoWriter(
            path, (height, width), fps=fps, codec="h264", crf=20,
            ffmpeg_args=["-preset", "veryfast", "-threads", str(_encoder_threads()),
                         "-movflags", "+faststart"],
        )
        self._writer.__enter__()

    def add(self, frame: NDArray[np.uint8]) -> None:
        self._writer.add_image(frame)

    def close(self) -> None:
        self._writer.close()


class _GifWriter:
    """Looping GIF through imageio's pillow plugin (which keeps every frame until closing).

    Delays are whole centiseconds; they alternate (e.g. 3, 3, 4 at 30 fps) so that the
    average rate is ``fps``.
    """

    def __init__(self, path: Path, width: int, height: int, fps: float) -> None:
        import imageio.v3 as iio

        self._file = iio.imopen(path, "w", plugin="pillow", extension=".gif")
        self._fps = fps
        self._durations: list[int] = []  # ms; pillow reads the list when it saves at close

    def add(self, frame: NDArray[np.uint8]) -> None:
        k = len(self._durations)
        cs = round(100.0 * (k + 1) / self._fps) - round(100.0 * k / self._fps)
        self._durations.append(10 * cs)
        self._file.write(frame, is_batch=False, duration=self._durations, loop=0)

    def close(self) -> None:
        self._file.close()


def render(
    result: SimResult,
    path: str | os.PathLike[str],
    *,
    fps: float = 60,
    width: int = 1280,
    height: int = 720,
    camera: str | int = "side",
    slowmo: float = 1.0,
    ghost: bool = True,
    overlay: bool = True,
    progress: bool | None = None,
    antialias: bool | None = None,
) -> Path:
    """Write a video of a simulated run; returns its path.

    Args:
        result: the run (:func:`gymnast_mj.simulate.simulate`'s output, or a loaded one).
        path: ``.mp4`` (H.264, streamed to ffmpeg) or ``.gif`` output file; its folder is
            created. Written atomically: a temporary file beside it is renamed over it at the
            end, and removed on any error or interrupt.
        fps: frames per second of the video (at most ``GIF_MAX_FPS`` = 50 for a GIF).
        width, height: frame size [pixels]: even, at most 1920 x 1080.
        camera: camera of ``models/gymnast/scene.xml`` (``side``: looks along the plane normal,
            centred on the COM).
        slowmo: slow-motion factor: the video lasts ``slowmo`` times the motion (frame k shows
            simulated time k / (fps slowmo); the last frame shows the final state).
        ghost: draw the plan's pose as a translucent green ghost.
        overlay: draw time [s], phase and body angle theta [deg] in the top-left corner.
        progress: show a tqdm bar on stderr; None: only when stderr is a terminal.
        antialias: multisample; None: on for hardware GL, off for software GL (llvmpipe).

    Raises:
        InvalidInputError: bad fps, size, slowmo, camera, suffix or result.
        OutputPathError: the file cannot be written.
        RenderBackendError: no OpenGL backend works (see ``MUJOCO_GL``).
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise InvalidInputError(
            f"cannot tell the video format of {path}: use a {' or '.join(FORMATS)} suffix"
        )
    fps = _positive("fps", fps)
    slowmo = _positive("slowmo", slowmo)
    if suffix == ".gif" and fps > GIF_MAX_FPS:
        raise InvalidInputError(
            f"fps {fps:g} is too high for a GIF: its frame delays are whole centiseconds and "
            f"players slow down delays under 20 ms; use fps <= {GIF_MAX_FPS:g} (e.g. 25) or .mp4"
        )
    if progress is None:
        isatty = getattr(sys.stderr, "isatty", None)
        progress = bool(isatty and isatty())
    with FrameRenderer(result, width=width, height=height, camera=camera, ghost=ghost,
                       overlay=overlay, slowmo=slowmo, antialias=antialias) as frames:
        times = frames.t0 + frame_times(frames.duration, fps, slowmo)
        tmp = _temporary_beside(path, suffix)
        try:
            _write(frames, times, tmp, suffix, fps, path, bool(progress))
            os.chmod(tmp, 0o666 & ~_umask())
            os.replace(tmp, path)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
    return path


def _temporary_beside(path: Path, suffix: str) -> Path:
    """An empty temporary file in ``path``'s folder (created), for an atomic rename onto it."""
    if path.is_dir():
        raise OutputPathError(f"cannot write {path}: it is a folder")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=suffix)
        os.close(fd)
    except OSError as exc:
        raise OutputPathError(f"cannot write {path}: {exc.strerror or exc}") from None
    return Path(name)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _write(frames: FrameRenderer, times: NDArray[np.float64], tmp: Path, suffix: str,
           fps: float, path: Path, progress: bool) -> None:
    from tqdm import tqdm

    writer_cls = _Mp4Writer if suffix == ".mp4" else _GifWriter
    try:
        writer = writer_cls(tmp, frames.width, frames.height, fps)
    except (OSError, RuntimeError) as exc:
        raise OutputPathError(f"cannot write {path}: {exc}") from None
    try:
        with tqdm(total=len(times), unit="frame", desc=path.name, disable=not progress,
                  file=sys.stderr) as bar:
            for t in times:
                image = frames.frame(t)
                try:
                    writer.add(image)
                except (OSError, RuntimeError) as exc:  # ffmpeg died (disk full, ...)
                    raise OutputPathError(f"cannot write {path}: {exc}") from None
                bar.update()
    except BaseException:
        with contextlib.suppress(Exception):  # the first error is the one to report
            writer.close()
        raise
    try:
        writer.close()
    except (OSError, RuntimeError) as exc:  # ffmpeg or pillow could not finish the file
        raise OutputPathError(f"cannot write {path}: {exc}") from None
