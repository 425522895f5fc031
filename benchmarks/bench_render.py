"""Video rendering speed: frames per second of gymnast_mj.render, and ``gymnast-mj demo``.

Run: python benchmarks/bench_render.py [--repeats 3] [--antialias auto|on|off] [--no-demo]

For 640x480 and 1280x720 it renders the paper's dive at 60 fps (117 frames, ghost and overlay
on) and prints medians over the repeats of

* render only: FrameRenderer.frame for every frame (GL context made beforehand);
* render + encode: the whole render() call writing an H.264 .mp4 (GL context, ffmpeg start,
  encoding and the atomic rename included) - what a user waits for.

Then the wall time of ``gymnast-mj demo`` (plan, verify, 1280x720 video, figures) in a
temporary folder, if the CLI has that command. Target: >= 30 frames/s at 1280x720.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import gymnast_mj
from gymnast_mj.case import DIVE
from gymnast_mj.render import FrameRenderer, frame_times, render
from gymnast_mj.simulate import simulate

SIZES = ((640, 480), (1280, 720))
FPS = 60.0
TARGET_FPS = 30.0


def bench_render_only(result, width: int, height: int, repeats: int,
                      antialias: bool | None) -> tuple[float, str, bool]:
    """Median frames/s of FrameRenderer.frame; also the GL renderer and whether it multisamples."""
    times = frame_times(result.t[-1], FPS)
    rates = []
    with FrameRenderer(result, width=width, height=height, antialias=antialias) as frames:
        frames.frame(0.0)  # warm-up (font atlas, first GL draw)
        for _ in range(repeats):
            start = time.perf_counter()
            for t in times:
                frames.frame(t)
            rates.append(len(times) / (time.perf_counter() - start))
        return statistics.median(rates), frames.gl_renderer, frames.antialias


def bench_render_encode(result, width: int, height: int, repeats: int,
                        antialias: bool | None) -> tuple[float, int]:
    """Median frames/s of a whole render() to .mp4, and the file size [bytes]."""
    count = len(frame_times(result.t[-1], FPS))
    rates, size = [], 0
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "dive.mp4"
        for _ in range(repeats):
            start = time.perf_counter()
            render(result, path, fps=FPS, width=width, height=height, antialias=antialias,
                   progress=False)
            rates.append(count / (time.perf_counter() - start))
            size = path.stat().st_size
    return statistics.median(rates), size


def cli_has_demo() -> bool:
    from gymnast_mj import cli

    parser = cli.build_parser()
    for action in parser._actions:  # argparse keeps subcommands on its subparsers action
        choices = getattr(action, "choices", None)
        if isinstance(choices, dict) and "demo" in choices:
            return True
    return False


def bench_demo() -> None:
    try:
        has_demo = cli_has_demo()
    except Exception as exc:  # the CLI may be mid-change; the render numbers still stand
        print(f"gymnast-mj demo: skipped (cannot inspect gymnast_mj.cli: {exc})")
        return
    if not has_demo:
        print("gymnast-mj demo: skipped (gymnast_mj.cli has no 'demo' command yet)")
        return
    script = Path(sys.executable).with_name("gymnast-mj")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "gymnast_mj.cli"]
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "renders"
        start = time.perf_counter()
        proc = subprocess.run([*command, "demo", "-o", str(out)], capture_output=True, text=True,
                              env=os.environ | {"MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})
        wall = time.perf_counter() - start
        written = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()) \
            if out.exists() else []
    status = {0: "passed", 1: "check failed"}.get(proc.returncode, f"exit {proc.returncode}")
    print(f"gymnast-mj demo: {wall:.2f} s wall ({status}); wrote {len(written)} files")
    if proc.returncode not in (0, 1):
        print(proc.stderr.strip())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--antialias", choices=["auto", "on", "off"], default="auto")
    parser.add_argument("--no-demo", action="store_true", help="skip timing gymnast-mj demo")
    args = parser.parse_args()
    antialias = {"auto": None, "on": True, "off": False}[args.antialias]

    p = gymnast_mj.plan(DIVE.params, DIVE.x0, DIVE.xr, DIVE.P0, DIVE.u_max)
    result = simulate(p)
    frames = len(frame_times(result.t[-1], FPS))
    print(f"dive: T = {result.t[-1]:.3f} s, {frames} frames at {FPS:g} fps, ghost + overlay, "
          f"MUJOCO_GL={os.environ.get('MUJOCO_GL')}, {os.cpu_count()} CPUs, "
          f"median of {args.repeats}")
    rows = []
    for width, height in SIZES:
        only, gl, aa = bench_render_only(result, width, height, args.repeats, antialias)
        full, size = bench_render_encode(result, width, height, args.repeats, antialias)
        rows.append((width, height, only, full, size))
        print(f"{width:4d}x{height:<4d}  render only {only:6.1f} frames/s   "
              f"render + encode {full:6.1f} frames/s   ({size / 1e3:.0f} kB)")
    print(f"GL renderer: {gl or 'unknown'}; multisampling {'on' if aa else 'off'}")
    full_720 = next(full for w, h, _, full, _ in rows if (w, h) == (1280, 720))
    verdict = "meets" if full_720 >= TARGET_FPS else "misses"
    print(f"1280x720 render + encode {full_720:.1f} frames/s {verdict} the {TARGET_FPS:g} target")
    if not args.no_demo:
        bench_demo()


if __name__ == "__main__":
    main()
