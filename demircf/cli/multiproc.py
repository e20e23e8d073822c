"""`demircf world`, `demircf agent` and `demircf launch`: a run as processes (issue 28).

`launch` is the one a user runs; `world` and `agent` are the processes it starts, and
may be started by hand (the world prints its requests to start and kill agents as JSON
lines). See README, "Running as processes".
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from demircf.cli.run import add_scenario_options, load

DEFAULT_TIMEOUT = 30.0


def _common(parser: argparse.ArgumentParser, launched: bool) -> None:
    add_scenario_options(parser)
    parser.add_argument("--seed", type=int, default=1, help="the run's seed (1)")
    parser.add_argument(
        "--timeout",
        type=float,
        default=DEFAULT_TIMEOUT,
        help=f"seconds any wait on another process may take ({DEFAULT_TIMEOUT:g})",
    )
    if not launched:
        parser.add_argument("--run-id", required=True, help="the run id of the key space")
        parser.add_argument(
            "--world-port", type=int, required=True, help="the world's port on 127.0.0.1"
        )
        parser.add_argument("--out", type=Path, required=True, help="the run's output folder")


def register(sub: Any) -> None:
    """Add the `world`, `agent` and `launch` sub-commands."""
    world = sub.add_parser(
        "world",
        help="the world process of a launched run",
        description=(
            "The Box2D world, its controllers and the fault schedule of SCENARIO, publishing "
            "a simulated clock on the key space of RUN_ID from tcp/127.0.0.1:WORLD_PORT; it "
            "asks for agents to be started and killed with JSON lines on stdout and writes "
            "OUT/summary.json, events.jsonl, paths.png and OUT/procs/. Exit 0 when the run "
            "ended, 2 on bad input, 3 when an agent died unasked or a wait timed out."
        ),
    )
    _common(world, launched=False)
    world.add_argument(
        "--speed",
        type=float,
        default=0.0,
        help="at most X simulated seconds a wall second (0: as fast as the agents keep up)",
    )
    world.add_argument("--no-render", action="store_true", help="write no picture")
    world.set_defaults(run=run_world)
    agent = sub.add_parser(
        "agent",
        help="one robot's agent process of a launched run",
        description=(
            "One RobotAgent of SCENARIO over Zenoh, following the world's clock at "
            "tcp/127.0.0.1:WORLD_PORT, writing OUT/procs/ID.trace.jsonl (Lamport-stamped) "
            "and OUT/procs/ID.stats.json. Exit 0 when the world ended the run, 2 on bad "
            "input, 3 when the world is gone or a wait timed out (SIGTERM: clean exit 3)."
        ),
    )
    agent.add_argument("--robot", required=True, metavar="ID", help="the robot of this agent")
    agent.add_argument("--port", type=int, help="this agent's port (a free one by default)")
    _common(agent, launched=False)
    agent.set_defaults(run=run_agent)
    launch = sub.add_parser(
        "launch",
        help="run a scenario as a world process and one process per robot",
        description=(
            "Start the world and one agent process per robot over Zenoh on loopback (late "
            "robots when due; a crash is a SIGKILL), wait for the end, stop every process, "
            "merge the per-process traces by Lamport order into OUT/trace.jsonl beside "
            "summary.json, events.jsonl and paths.png. Exit 0 when the mission completed "
            "(and, with --check-trace, the merged trace is a behaviour of the spec), 1 when "
            "it did not, 2 on bad input, 3 when a process failed."
        ),
    )
    _common(launch, launched=True)
    launch.add_argument("--out", type=Path, help="output folder (out/launch/SCENARIO/seed-N)")
    launch.add_argument(
        "--speed",
        type=float,
        default=0.0,
        help="at most X simulated seconds a wall second (0: as fast as the agents keep up)",
    )
    launch.add_argument("--no-render", action="store_true", help="write no picture")
    launch.add_argument(
        "--check-trace", action="store_true", help="then validate OUT/trace.jsonl with TLC"
    )
    launch.add_argument("--json", action="store_true", help="print the summary as JSON")
    launch.set_defaults(run=run_launch)


def scenario_argv(args: argparse.Namespace) -> list[str]:
    """The scenario options of `args` as arguments for the processes."""
    argv: list[str] = []
    for flag, value in (
        ("--robots", args.robots),
        ("--loss", args.loss),
        ("--time-limit", args.time_limit),
        ("--objective", args.objective),
        ("--bid", args.bid),
        ("--task-switching", args.task_switching),
    ):
        if value is not None:
            argv += [flag, str(value)]
    for spec in args.fault:
        argv += ["--fault", spec]
    return argv


def _problem(args: argparse.Namespace) -> str | None:
    if not (math.isfinite(args.timeout) and args.timeout > 0):
        return "--timeout must be a number of seconds > 0"
    if hasattr(args, "speed") and not (math.isfinite(args.speed) and args.speed >= 0):
        return "--speed must be a number >= 0"
    for name in ("world_port", "port"):
        port = getattr(args, name, None)
        if port is not None and not 1 <= port <= 65535:
            return f"--{name.replace('_', '-')} must be a TCP port in 1..65535"
    if hasattr(args, "run_id"):
        from demircf.transport.keys import RUN_ID

        if not RUN_ID.match(args.run_id):
            return "--run-id: use 1-64 letters, digits, '_' or '-'"
    return None


def _scenario(args: argparse.Namespace, command: str) -> Any:
    """The scenario, hostable by the world process, or None after saying why not."""
    from sim.world_run import hosting_problem

    problem = _problem(args)
    if problem:
        print(f"demircf {command}: {problem}", file=sys.stderr)
        return None
    scenario = load(args, command)
    if scenario is None:
        return None
    why = hosting_problem(scenario)
    if why:
        print(
            f"demircf {command}: {args.scenario}: not hosted as processes: {why}", file=sys.stderr
        )
        return None
    return scenario


def run_world(args: argparse.Namespace) -> int:
    """The world process."""
    from demircf.transport.keys import KeySpace
    from demircf.transport.session import SessionError
    from sim.processes import run_world as world

    scenario = _scenario(args, "world")
    if scenario is None:
        return 2
    try:
        return world(
            scenario,
            args.seed,
            KeySpace(args.run_id),
            args.world_port,
            args.out,
            args.timeout,
            args.speed,
            render=not args.no_render,
        )
    except SessionError as error:
        print(f"demircf world: {error}", file=sys.stderr)
        return 2


def run_agent(args: argparse.Namespace) -> int:
    """One agent process."""
    from demircf.transport.keys import KeySpace
    from demircf.transport.session import SessionError, free_port
    from sim.processes import run_agent as agent

    scenario = _scenario(args, "agent")
    if scenario is None:
        return 2
    if args.robot not in {r.id for r in scenario.mission.robots}:
        team = ", ".join(r.id for r in scenario.mission.robots)
        print(
            f"demircf agent: --robot {args.robot}: no such robot (the team: {team})",
            file=sys.stderr,
        )
        return 2
    try:
        return agent(
            scenario,
            args.robot,
            args.seed,
            KeySpace(args.run_id),
            args.world_port,
            args.port if args.port is not None else free_port(),
            args.out,
            args.timeout,
        )
    except SessionError as error:
        print(f"demircf agent {args.robot}: {error}", file=sys.stderr)
        return 2


def run_launch(args: argparse.Namespace) -> int:
    """Launch the processes and report how the run ended."""
    import json

    from sim.launch import Launcher
    from sim.outcome import outcome_line
    from sim.outputs import writable_problem

    scenario = _scenario(args, "launch")
    if scenario is None:
        return 2
    out = args.out or Path("out") / "launch" / args.scenario.stem / f"seed-{args.seed}"
    problem = writable_problem(out)
    if problem:
        print(f"demircf launch: --out {out}: {problem}", file=sys.stderr)
        return 2
    launcher = Launcher(
        args.scenario,
        args.seed,
        out,
        scenario_argv(args),
        args.speed,
        args.timeout,
        render=not args.no_render,
    )
    result = launcher.run()
    for error in result.errors:
        print(f"demircf launch: {error}", file=sys.stderr)
    if result.world_status != 0 or result.errors:
        return 3
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    if args.json:
        print(json.dumps(summary, indent=1))
    else:
        print(f"{summary['scenario']} seed {summary['seed']}: {outcome_line(summary)}")
        killed = ", ".join(result.killed) or "none"
        print(
            f"{len(result.agents)} agent processes (killed: {killed}), "
            f"{summary['copies']['sent']} copies sent, wall {result.wall_s:.2f} s"
        )
        print(f"summary: {out / 'summary.json'}, trace: {out / 'trace.jsonl'}")
    if args.check_trace:
        from demircf.cli.check_trace import check

        verdict = check(out)
        if verdict != 0:
            return verdict
    return 0 if summary["completed"] else 1
