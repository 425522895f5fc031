"""Command-line interface: ``gymnast-mj plan`` (and the simulation and rendering commands).

Every command takes the same case options (the paper's dive by default). Errors print one
line on stderr and exit with code 2; nothing prints a traceback.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

from gymnast_mj.case import DIVE, Case, load_case, load_params, parse_angle
from gymnast_mj.errors import GymnastError
from gymnast_mj.planner import Plan, plan
from gymnast_mj.result import SimResult, Tolerances

PROG = "gymnast-mj"
EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2


class UsageError(GymnastError, ValueError):
    """Wrong command-line usage."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line, like every other error here."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{message} (see '{self.prog} --help')")


def add_case_arguments(parser: argparse.ArgumentParser) -> None:
    """The options that pick a case; shared by every subcommand."""
    group = parser.add_argument_group("case (defaults: the paper's dive)")
    group.add_argument("--case", metavar="FILE",
                       help="TOML or JSON case file; the options below override it")
    group.add_argument("--params", metavar="FILE",
                       help="TOML or JSON file with the nine body parameters")
    group.add_argument("--x0", nargs=3, metavar=("PSI1", "PSI2", "THETA"), type=_angle,
                       help="initial state [rad]; '0.5pi' and '-pi/2' are accepted")
    group.add_argument("--xr", nargs=3, metavar=("PSI1", "PSI2", "THETA"), type=_angle,
                       help="target state [rad]")
    group.add_argument("--p0", type=float, metavar="P0", help="angular momentum [kg m^2/s]")
    group.add_argument("--u-max", type=float, metavar="U", help="joint-rate bound [rad/s]")
    group.add_argument("--extra-turns", type=int, metavar="K",
                       help="also try targets theta_r + 2 pi j, |j| <= K, and take the fastest")


def case_from_args(args: argparse.Namespace) -> Case:
    """The case the options describe: file first, then individual overrides."""
    case = load_case(args.case) if args.case else DIVE
    overrides: dict[str, Any] = {}
    if args.params:
        overrides["params"] = load_params(args.params)
    for name, key in (("x0", "x0"), ("xr", "xr"), ("p0", "P0"), ("u_max", "u_max"),
                      ("extra_turns", "extra_turns")):
        value = getattr(args, name)
        if value is not None:
            overrides[key] = tuple(value) if isinstance(value, list) else value
    return dataclasses.replace(case, **overrides)


def plan_case(case: Case) -> Plan:
    """Plan a case (the one place the CLI calls the planner)."""
    return plan(case.params, case.x0, case.xr, case.P0, case.u_max, extra_turns=case.extra_turns)


def format_plan(p: Plan) -> str:
    """A short human-readable table of the phases and times."""
    lines = [
        f"P0 = {p.P0:g} kg m^2/s, u_max = {p.u_max:g} rad/s",
        f"x0 = ({', '.join(f'{v:.4f}' for v in p.x0)}) rad -> "
        f"x(T) = ({', '.join(f'{v:.4f}' for v in p.x_final)}) rad"
        + (f"  [target theta + {p.turns} turn(s)]" if p.turns else ""),
        "",
        "phase   t_start [s]   t_end [s]   u1 [rad/s]   u2 [rad/s]",
    ]
    for number, phase in enumerate(p.phases, start=1):
        lines.append(f"{number:>5}   {phase.t_start:11.4f}   {phase.t_end:9.4f}   "
                     f"{phase.u1:10.3f}   {phase.u2:10.3f}")
    lines += ["", f"t1 = {p.t1:.4f} s   t2 = {p.t2:.4f} s   T = {p.T:.4f} s   "
                  f"eta(t2) = {p.eta_switch:.4f} rad"]
    if p.alternatives:
        other = p.alternatives[0]
        lines.append(f"(next fastest: T = {other.T:.4f} s, phase-2 direction {other.direction:+d})")
    return "\n".join(lines)


def _run_plan(args: argparse.Namespace) -> int:
    p = plan_case(case_from_args(args))
    print(json.dumps(p.to_dict(), indent=2) if args.json else format_plan(p))
    return 0


def add_simulation_arguments(parser: argparse.ArgumentParser) -> None:
    """MuJoCo settings, shared by the commands that simulate."""
    group = parser.add_argument_group("simulation")
    group.add_argument("--timestep", type=float, default=5e-4, metavar="S",
                       help="largest MuJoCo step [s] (default 5e-4)")
    group.add_argument("--integrator", default="RK4",
                       help="RK4 (default), implicitfast, implicit or Euler")
    group.add_argument("--bandwidth", type=float, default=None, metavar="RAD_S",
                       help="servo natural frequency [rad/s] (default 30)")
    group.add_argument("--no-feedforward", action="store_true",
                       help="servos only: no inverse-dynamics torque")


def simulate_case(args: argparse.Namespace) -> tuple[Plan, SimResult]:
    """Plan the case the options describe and simulate it with the options' settings."""
    from gymnast_mj.simulate import default_gains, simulate  # imports MuJoCo

    p = plan_case(case_from_args(args))
    gains = None if args.bandwidth is None else default_gains(p.params, p.x0[:2], args.bandwidth)
    result = simulate(p, timestep=args.timestep, integrator=args.integrator, gains=gains,
                      feedforward=not args.no_feedforward)
    return p, result


def format_agreement(result: SimResult, tolerances: Tolerances) -> str:
    """The agreement table and the pass/fail line."""
    lines = ["", "MuJoCo vs planner                 value        bound   ok"]
    labels = {"final_error": "final error |x(T) - xr| [rad]",
              "max_theta_deviation": "max |theta_mj - theta_plan| [rad]",
              "model_error": "model error (eq. 3 on MuJoCo psi)",
              "momentum_drift": "angular-momentum drift [-]",
              "max_tilt": "out-of-plane tilt [rad]"}
    for check in result.checks(tolerances):
        lines.append(f"{labels[check.name]:<33} {check.value:9.2e}   {check.limit:8.1e}   "
                     f"{'yes' if check.passed else 'NO'}")
    torque, power = result.peak_torque, result.peak_power
    lines += [f"{'peak torque shoulder/hip [N m]':<33} {torque[0]:9.1f} / {torque[1]:.1f}",
              f"{'peak power shoulder/hip [W]':<33} {power[0]:9.1f} / {power[1]:.1f}",
              f"{'steps, integrator':<33} {result.t.size - 1:9d}   "
              f"{result.settings['integrator']} at <= {result.settings['timestep']:g} s", ""]
    verdict = "PASS" if result.passed(tolerances) else "FAIL"
    failed = [c.name for c in result.checks(tolerances) if not c.passed]
    lines.append(f"{verdict}: MuJoCo " + ("agrees with the plan within every bound" if not failed
                                         else f"misses {', '.join(failed)}"))
    return "\n".join(lines)


def _run_verify(args: argparse.Namespace) -> int:
    p, result = simulate_case(args)
    tolerances = Tolerances()
    if args.save:
        result.save(args.save)
    if args.json:
        print(json.dumps({"plan": p.to_dict(), **result.summary(),
                          "passed": result.passed(tolerances)}, indent=2))
    else:
        print(format_plan(p))
        print(format_agreement(result, tolerances))
    return 0 if result.passed(tolerances) else EXIT_CHECK_FAILED


def _run_figures(args: argparse.Namespace) -> int:
    from gymnast_mj.figures import write_figures

    p, result = simulate_case(args)
    paths = write_figures(p, args.output, result=result, formats=tuple(args.format))
    for path in paths:
        print(path)
    return 0


def _run_render(args: argparse.Namespace) -> int:
    from gymnast_mj.render import render

    _, result = simulate_case(args)
    fps = args.fps or (25.0 if str(args.output).lower().endswith(".gif") else 60.0)
    path = render(result, args.output, fps=fps, width=args.width, height=args.height,
                  slowmo=args.slowmo)
    print(path)
    return 0


def _run_demo(args: argparse.Namespace) -> int:
    """The main job: plan the case, verify it in MuJoCo, write the video and the figures."""
    from gymnast_mj.figures import write_figures
    from gymnast_mj.render import render

    p, result = simulate_case(args)
    tolerances = Tolerances()
    print(format_plan(p))
    print(format_agreement(result, tolerances))
    out = Path(args.output)
    video = render(result, out / "dive.mp4", fps=args.fps or 60.0, width=args.width,
                   height=args.height, slowmo=args.slowmo)
    figures = write_figures(p, out / "figures", result=result)
    saved = result.save(out / "dive.npz")
    print(f"\nvideo:   {video}\nfigures: {', '.join(str(f) for f in figures)}\ndata:    {saved}")
    return 0 if result.passed(tolerances) else EXIT_CHECK_FAILED


def _add_video_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("video")
    group.add_argument("--width", type=int, default=1280, help="frame width [px] (default 1280)")
    group.add_argument("--height", type=int, default=720, help="frame height [px] (default 720)")
    group.add_argument("--fps", type=float, default=None,
                       help="frames per second (default 60; 25 for a GIF)")
    group.add_argument("--slowmo", type=float, default=1.0,
                       help="slow-motion factor: 2 plays at half speed (default 1)")


Command = Callable[[argparse.Namespace], int]


def build_parser() -> argparse.ArgumentParser:
    """The ``gymnast-mj`` parser with all subcommands."""
    parser = _Parser(prog=PROG, description="Plan somersaults of a free-flying three-link "
                     "gymnast (Nam & Kim's bang-bang planner) and verify them in MuJoCo.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                parser_class=_Parser)
    plan_parser = sub.add_parser("plan", help="plan the switching times (default: paper's dive)")
    add_case_arguments(plan_parser)
    plan_parser.add_argument("--json", action="store_true", help="print the plan as JSON")
    plan_parser.set_defaults(run=_run_plan)

    verify = sub.add_parser("verify", help="plan, simulate in MuJoCo, compare (exit 1 on fail)")
    add_case_arguments(verify)
    add_simulation_arguments(verify)
    verify.add_argument("--json", action="store_true", help="print the metrics as JSON")
    verify.add_argument("--save", metavar="FILE.npz", help="also save the time series")
    verify.set_defaults(run=_run_verify)

    render = sub.add_parser("render", help="simulate and write a video (.mp4, or .gif)")
    add_case_arguments(render)
    add_simulation_arguments(render)
    _add_video_arguments(render)
    render.add_argument("-o", "--output", required=True, metavar="PATH", help="video file")
    render.set_defaults(run=_run_render)

    figures = sub.add_parser("figures", help="simulate and write the paper's figures")
    add_case_arguments(figures)
    add_simulation_arguments(figures)
    figures.add_argument("-o", "--output", required=True, metavar="DIR", help="output folder")
    figures.add_argument("--format", nargs="+", default=["png"], choices=["png", "svg"],
                         help="file format(s) (default png)")
    figures.set_defaults(run=_run_figures)

    demo = sub.add_parser("demo", help="plan the dive, verify it, write video and figures")
    add_case_arguments(demo)
    add_simulation_arguments(demo)
    _add_video_arguments(demo)
    demo.add_argument("-o", "--output", default="renders", metavar="DIR",
                      help="output folder (default renders/)")
    demo.set_defaults(run=_run_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code (0 ok, 1 check failed, 2 bad input)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        args = build_parser().parse_args(_protect_negative_angles(argv))
        run: Command = args.run
        return run(args)
    except GymnastError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. piped into `head`: the reader left, nothing to report
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


def _protect_negative_angles(argv: list[str]) -> list[str]:
    """Let '-0.5pi' or '-pi/2' be option values: argparse would take them for options."""
    protected = []
    for token in argv:
        if token.startswith("-") and not token.startswith("--"):
            try:
                parse_angle(token)
            except ValueError:
                pass
            else:
                token = " " + token
        protected.append(token)
    return protected


def _angle(text: str) -> float:
    try:
        return parse_angle(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


if __name__ == "__main__":
    sys.exit(main())
