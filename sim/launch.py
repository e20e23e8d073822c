"""`demircf launch`: one world process and one agent process per robot (§7.3; issue 28).

The launcher starts the world (`demircf world`) and acts on its requests (one JSON line
each on the world's standard output): ``spawn`` starts `demircf agent` for a robot (the
robots present at the start, a late one when it is due), ``kill`` ends a robot's process
with SIGKILL (a crash), ``done`` says the run is over. Ports are picked free, the run id
is fresh, so two launches on one machine never meet. Every process it started is ended
before it returns (SIGTERM, then SIGKILL), and dies with the launcher if the launcher
dies (PR_SET_PDEATHSIG). Then it merges the per-process traces by Lamport order into
``trace.jsonl`` (`demircf.transport.merge`).
"""

from __future__ import annotations

import ctypes
import json
import secrets
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from demircf.runtime.trace import write_trace
from demircf.transport.merge import MergeError, merge, read_stamped
from demircf.transport.session import free_port
from sim.processes import WORLD

_PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    """In the child before exec: be killed when the launcher dies."""
    try:
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    except OSError:
        pass


@dataclass
class Launch:
    """What a launch did: the processes, the kills and how the world ended."""

    out: Path
    world_status: int | None = None
    agents: dict[str, int | None] = field(default_factory=dict)
    killed: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    wall_s: float = 0.0


class Launcher:
    """Launch `scenario` (a file) with `options` (the scenario overrides as command-line
    arguments, given to every process) into `out`."""

    def __init__(
        self,
        scenario: Path,
        seed: int,
        out: Path,
        options: Sequence[str] = (),
        speed: float = 0.0,
        timeout: float = 30.0,
        render: bool = True,
    ) -> None:
        self.scenario = scenario
        self.seed = seed
        self.out = out
        self.options = list(options)
        self.speed = speed
        self.timeout = timeout
        self.render = render
        self.run_id = f"r{secrets.token_hex(6)}"
        self.world_port = free_port()
        self.procs: dict[str, subprocess.Popen[Any]] = {}
        self.logs: dict[str, IO[Any]] = {}
        self.result = Launch(out)

    def _common(self) -> list[str]:
        return [
            str(self.scenario),
            "--seed",
            str(self.seed),
            "--run-id",
            self.run_id,
            "--world-port",
            str(self.world_port),
            "--out",
            str(self.out),
            "--timeout",
            str(self.timeout),
            *self.options,
        ]

    def _start(self, name: str, argv: list[str], stdout: Any) -> subprocess.Popen[Any]:
        log = open(self.out / "procs" / f"{name}.log", "w", encoding="utf-8")  # noqa: SIM115
        self.logs[name] = log
        proc = subprocess.Popen(
            [sys.executable, "-m", "demircf", *argv],
            stdout=stdout,
            stderr=log,
            stdin=subprocess.DEVNULL,
            text=True,
            preexec_fn=_die_with_parent,
        )
        self.procs[name] = proc
        return proc

    def run(self) -> Launch:
        """Launch, wait for the world to end, end every process, merge the traces."""
        started = time.monotonic()
        (self.out / "procs").mkdir(parents=True, exist_ok=True)
        for old in (self.out / "procs").glob("*.trace.jsonl"):
            old.unlink()
        try:
            world_argv = ["world", *self._common(), "--speed", str(self.speed)]
            if not self.render:
                world_argv.append("--no-render")
            world = self._start(WORLD, world_argv, subprocess.PIPE)
            assert world.stdout is not None
            for raw in world.stdout:
                self._request(raw)
            self.result.world_status = world.wait()
        finally:
            self._end_all()
            self.result.wall_s = time.monotonic() - started
        if self.result.world_status == 0:
            self._merge()
        return self.result

    def _request(self, raw: str) -> None:
        try:
            request = json.loads(raw)
        except json.JSONDecodeError:
            return
        if not isinstance(request, dict):
            return
        if "spawn" in request:
            robot = str(request["spawn"])
            argv = ["agent", "--robot", robot, "--port", str(free_port()), *self._common()]
            self._start(robot, argv, subprocess.DEVNULL)
        elif "kill" in request:
            robot = str(request["kill"])
            proc = self.procs.get(robot)
            if proc is not None and proc.poll() is None:
                proc.send_signal(signal.SIGKILL)
                proc.wait()
            self.result.killed.append(robot)

    def _end_all(self) -> None:
        """End every process started: wait a little, then SIGTERM, then SIGKILL."""
        deadline = time.monotonic() + 5.0
        for proc in self.procs.values():
            try:
                proc.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                proc.terminate()
        for proc in self.procs.values():
            try:
                proc.wait(timeout=3.0)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        for name, proc in self.procs.items():
            if name != WORLD:
                self.result.agents[name] = proc.returncode
        for log in self.logs.values():
            log.close()
        for name, proc in self.procs.items():
            crashed = name in self.result.killed
            if proc.returncode not in (0, None) and not crashed:
                tail = (self.out / "procs" / f"{name}.log").read_text(encoding="utf-8").strip()
                last = tail.splitlines()[-1] if tail else f"exit status {proc.returncode}"
                self.result.errors.append(f"{name}: {last}")

    def _merge(self) -> None:
        procs = self.out / "procs"
        try:
            head = json.loads((procs / "header.json").read_text(encoding="utf-8"))
            streams = [read_stamped(p) for p in sorted(procs.glob("*.trace.jsonl"))]
        except (OSError, json.JSONDecodeError, MergeError) as error:
            self.result.errors.append(f"merge: {error}")
            return
        write_trace(self.out / "trace.jsonl", head, merge(streams))
