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
from typing import Any, NoReturn

from gymnast_mj.case import DIVE, Case, load_case, load_params, parse_angle
from gymnast_mj.errors import GymnastError
from gymnast_mj.planner import Plan, plan

PROG = "gymnast-mj"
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
