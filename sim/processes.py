"""The world and agent processes of a launched run, over Zenoh (§7.3; issue 28).

`run_world` hosts `sim.world_run.WorldRun` behind a `ZenohWorldLink`; `run_agent` one
`sim.remote_agent.RemoteAgent` over `demircf.transport.zenoh_transport.ZenohTransport`.
Both are peers on loopback (`demircf.transport.session`); the keys are those of
`demircf.transport.keys`. The world asks for agent processes to be started and killed
with one JSON line each on its standard output (``{"spawn": ROBOT}``, ``{"kill":
ROBOT}``), which `demircf launch` acts on (a user may act on them by hand), and waits
for the effect on the key space: the agent's hello, or its liveliness token gone.

Every wait has a time limit; a world that loses an agent it did not have killed, or an
agent that loses its world, stops with a one-line error (exit 3), undeclaring and
closing its session on the way out (SIGTERM too).
"""

from __future__ import annotations

import json
import os
import queue
import resource
import signal
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import FrameType
from typing import Any

import zenoh

from demircf.transport.keys import KeySpace
from demircf.transport.lamport import LamportClock
from demircf.transport.merge import Stamped, stamped_record
from demircf.transport.session import close_all, open_peer
from demircf.transport.wire import ControlFrame, WireError, decode, encode_control
from demircf.transport.zenoh_transport import ZenohTransport
from sim.outputs import write_outputs
from sim.remote_agent import RemoteAgent
from sim.scenario import Scenario
from sim.world_run import WorldRun

WORLD = "world"
"""The world's name in the key space and among the per-process traces."""


class DeployError(RuntimeError):
    """A launched run that cannot go on (why, in one line)."""


class Stopped(BaseException):
    """SIGTERM arrived: leave cleanly."""


def _on_term(signum: int, frame: FrameType | None) -> None:
    raise Stopped


def _events(
    session: zenoh.Session, declared: list[Any], inbox: queue.SimpleQueue[Any]
) -> Callable[[str, str], None]:
    """A subscriber factory whose callbacks only queue ``(tag, key, bytes or kind)``."""

    def subscribe(tag: str, key: str) -> None:
        declared.append(
            session.declare_subscriber(
                key, lambda s: inbox.put((tag, str(s.key_expr), s.payload.to_bytes()))
            )
        )

    return subscribe


def _liveliness(
    session: zenoh.Session, declared: list[Any], inbox: queue.SimpleQueue[Any], key: str
) -> None:
    def on(sample: zenoh.Sample) -> None:
        inbox.put(("alive", str(sample.key_expr), sample.kind == zenoh.SampleKind.PUT))

    declared.append(session.liveliness().declare_subscriber(key, on, history=True))


class ZenohWorldLink:
    """`sim.world_run.WorldLink` over Zenoh; `announce` writes a request for the launcher."""

    def __init__(
        self,
        session: zenoh.Session,
        keys: KeySpace,
        timeout: float,
        speed: float,
        tick: float,
        announce: Callable[[dict[str, Any]], None],
    ) -> None:
        self.session = session
        self.keys = keys
        self.timeout = timeout
        self.speed = speed
        self.tick_s = tick
        self.announce = announce
        self.declared: list[Any] = []
        self.inbox: queue.SimpleQueue[Any] = queue.SimpleQueue()
        subscribe = _events(session, self.declared, self.inbox)
        subscribe("report", keys.report())
        subscribe("hello", keys.hello())
        _liveliness(session, self.declared, self.inbox, keys.alive())
        block = zenoh.CongestionControl.BLOCK
        self.clock_pub = session.declare_publisher(keys.clock, congestion_control=block)
        self.control_pub = session.declare_publisher(keys.control, congestion_control=block)
        self.declared += [self.clock_pub, self.control_pub]
        self.declared.append(session.liveliness().declare_token(keys.alive(WORLD)))
        self.lamport = LamportClock()
        self.live: set[str] = set()
        self.expected: set[str] = set()
        self.killing: set[str] = set()
        self.missions: dict[str, dict[str, Any]] = {}
        self.reports: dict[str, dict[str, Any]] = {}
        self.rejected: list[str] = []
        self.started_wall: float | None = None
        self.frames: dict[str, int] = {}

    def _pump(self, until: Callable[[], bool], what: str) -> None:
        deadline = time.monotonic() + self.timeout
        while not until():
            left = deadline - time.monotonic()
            if left <= 0:
                raise DeployError(f"world: no {what} within {self.timeout:g} s")
            try:
                tag, key, data = self.inbox.get(timeout=min(left, 0.1))
            except queue.Empty:
                continue
            self._handle(tag, key, data)

    def _handle(self, tag: str, key: str, data: Any) -> None:
        name = self.keys.name_of(key)
        if tag == "alive":
            if data:
                self.live.add(name)
                return
            self.live.discard(name)
            if name in self.expected and name not in self.killing:
                raise DeployError(f"world: agent {name} left the run (its process died)")
            return
        try:
            frame = decode(data)
        except WireError as error:
            self.rejected.append(f"{key}: {error}")
            return
        if not isinstance(frame, ControlFrame):
            self.rejected.append(f"{key}: not a control frame")
            return
        if tag == "hello" and name in self.missions:
            body = {**self.missions[name], "robot": name}
            self.session.put(
                self.keys.start(name),
                encode_control(self.lamport.tick(), body),
                congestion_control=zenoh.CongestionControl.BLOCK,
            )
        elif tag == "report" and name in self.expected:
            self.reports[name] = frame.body

    def start(self, missions: dict[str, dict[str, Any]], now: float) -> None:
        """Ask for each robot's agent, hand it its mission when it says hello, and wait
        for their ready reports (tick -1)."""
        live = sorted(self.expected | set(missions))
        for robot, mission in missions.items():
            self.missions[robot] = {
                **mission,
                "now": now,
                "frames": dict(self.frames),
                "live": live,
            }
            self.expected.add(robot)
            self.announce({"spawn": robot})
        self._pump(
            lambda: all(
                self.reports.get(r, {}).get("tick") == -1 and r in self.live for r in missions
            ),
            f"ready report from {', '.join(sorted(missions))}",
        )
        for robot in missions:
            del self.reports[robot]

    def tick(self, clock: dict[str, Any]) -> dict[str, dict[str, Any]]:
        """Publish `clock` (paced to `speed` times real time, if > 0) and wait for the
        report of every live agent."""
        if self.started_wall is None:
            self.started_wall = time.monotonic()
        if self.speed > 0:
            due = self.started_wall + float(clock["now"]) / self.speed
            time.sleep(max(0.0, due - time.monotonic()))
        self.frames = dict(clock["frames"])
        self.clock_pub.put(encode_control(self.lamport.tick(), clock))
        alive, tick = list(clock["alive"]), clock["tick"]
        self._pump(
            lambda: all(self.reports.get(r, {}).get("tick") == tick for r in alive),
            f"report of tick {tick} from every agent",
        )
        return {r: self.reports[r] for r in alive}

    def kill(self, robot: str) -> None:
        """Ask for `robot`'s process to be killed and wait for its token to go."""
        self.killing.add(robot)
        self.expected.discard(robot)
        self.announce({"kill": robot})
        self._pump(lambda: robot not in self.live, f"end of {robot}'s process")

    def stop(self) -> None:
        """Tell every agent the run is over."""
        self.control_pub.put(encode_control(self.lamport.tick(), {"stop": True}))


def _announce(request: dict[str, Any]) -> None:
    print(json.dumps(request, sort_keys=True), flush=True)


def run_world(
    scenario: Scenario,
    seed: int,
    keys: KeySpace,
    port: int,
    out: Path,
    timeout: float,
    speed: float = 0.0,
    render: bool = True,
) -> int:
    """Run the world of `scenario` on `port` and write `out`'s summary, events, picture,
    the world's stamped trace lines and the trace header; the exit status."""
    signal.signal(signal.SIGTERM, _on_term)
    session = None
    link: ZenohWorldLink | None = None
    try:
        session = open_peer(port, [])
        link = ZenohWorldLink(session, keys, timeout, speed, scenario.tick, _announce)
        run = WorldRun(scenario, seed, link)
        result = run.run()
        link.stop()
        procs = out / "procs"
        procs.mkdir(parents=True, exist_ok=True)
        result.summary["launched"] = {
            "run_id": keys.run,
            "agents": sorted(run.agents),
            "rejected_frames": len(link.rejected),
        }
        write_outputs(result, out, render=render, trace=False)
        (procs / "header.json").write_text(json.dumps(result.header, sort_keys=True) + "\n")
        with open(procs / f"{WORLD}.trace.jsonl", "w", encoding="utf-8") as file:
            for seq, (stamp, line) in enumerate(zip(run.stamps, result.lines, strict=True)):
                file.write(stamped_record(Stamped(stamp, WORLD, seq, line)) + "\n")
        _announce({"done": result.summary["outcome"]["status"]})
        time.sleep(0.2)  # let the stop reach the agents before the session closes
        return 0
    except DeployError as error:
        print(f"demircf world: {error}", file=sys.stderr)
        return 3
    except Stopped:
        print("demircf world: stopped (SIGTERM)", file=sys.stderr)
        return 3
    finally:
        close_all(session, link.declared if link is not None else [])


def run_agent(
    scenario: Scenario,
    robot: str,
    seed: int,
    keys: KeySpace,
    world_port: int,
    port: int,
    out: Path,
    timeout: float,
) -> int:
    """Run `robot`'s agent until the world stops the run; the exit status."""
    signal.signal(signal.SIGTERM, _on_term)
    session = None
    declared: list[Any] = []
    transport: ZenohTransport | None = None
    procs = out / "procs"
    procs.mkdir(parents=True, exist_ok=True)
    core: RemoteAgent | None = None
    try:
        session = open_peer(port, [world_port])
        inbox: queue.SimpleQueue[Any] = queue.SimpleQueue()
        subscribe = _events(session, declared, inbox)
        subscribe("clock", keys.clock)
        subscribe("start", keys.start(robot))
        subscribe("control", keys.control)
        team = [r.id for r in scenario.mission.robots]
        transport = ZenohTransport(session, keys, robot, team)
        _liveliness(session, declared, inbox, keys.alive())
        block = zenoh.CongestionControl.BLOCK
        report_pub = session.declare_publisher(keys.report(robot), congestion_control=block)
        declared.append(report_pub)
        declared.append(session.liveliness().declare_token(keys.alive(robot)))
        core = RemoteAgent(scenario, robot, seed, transport)
        agent = _AgentLoop(session, keys, robot, inbox, timeout, core, transport)
        agent.hello()
        report_pub.put(
            encode_control(core.lamport.tick(), {"tick": -1, "lamport": core.lamport.value})
        )
        with open(procs / f"{robot}.trace.jsonl", "w", encoding="utf-8") as trace:
            written = 0
            while (clock := agent.next_clock()) is not None:
                report = core.step(clock)
                for seq in range(written, len(core.stamped)):
                    stamp, line = core.stamped[seq]
                    trace.write(stamped_record(Stamped(stamp, robot, seq, line)) + "\n")
                written = len(core.stamped)
                trace.flush()
                report_pub.put(encode_control(core.lamport.tick(), report))
        return 0
    except DeployError as error:
        print(f"demircf agent {robot}: {error}", file=sys.stderr)
        return 3
    except Stopped:
        print(f"demircf agent {robot}: stopped (SIGTERM)", file=sys.stderr)
        return 3
    finally:
        if transport is not None:
            transport.close()
        close_all(session, declared)
        if core is not None:
            _write_stats(procs / f"{robot}.stats.json", core, transport)


def _write_stats(path: Path, core: RemoteAgent, transport: ZenohTransport | None) -> None:
    """The agent's measures for `bench.deploy`: latencies, decision times, memory."""
    lat = sorted(transport.latencies) if transport is not None else []
    dec = sorted(core.decisions)

    def quantile(values: list[float], q: float) -> float | None:
        return values[min(len(values) - 1, int(q * len(values)))] if values else None

    stats = {
        "robot": core.robot.id,
        "frames_received": len(lat),
        "latency_s": {
            "median": statistics.median(lat) if lat else None,
            "p99": quantile(lat, 0.99),
        },
        "decision_s": {
            "median": statistics.median(dec) if dec else None,
            "p99": quantile(dec, 0.99),
            "total": sum(dec),
        },
        "ticks": len(dec),
        "max_rss_kib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
        "rejected_frames": transport.rejected if transport is not None else [],
        "latency_samples": [round(x, 6) for x in lat],
        "decision_samples": [round(x, 7) for x in dec],
        "pid": os.getpid(),
    }
    path.write_text(json.dumps(stats, indent=1, sort_keys=True) + "\n", encoding="utf-8")


class _AgentLoop:
    """The agent process's waits on the key space."""

    def __init__(
        self,
        session: zenoh.Session,
        keys: KeySpace,
        robot: str,
        inbox: queue.SimpleQueue[Any],
        timeout: float,
        core: RemoteAgent,
        transport: ZenohTransport,
    ) -> None:
        self.session = session
        self.keys = keys
        self.robot = robot
        self.inbox = inbox
        self.timeout = timeout
        self.core = core
        self.transport = transport
        self.live: set[str] = set()
        self.clocks: list[dict[str, Any]] = []
        self.mission: dict[str, Any] | None = None
        self.stopped = False
        self.world_seen = False
        self.mourned: set[str] = set()
        """Robots gone whose last frames were waited for (once)."""

    def _pump(
        self, until: Callable[[], bool], what: str, tick: Callable[[], None] | None = None
    ) -> None:
        deadline = time.monotonic() + self.timeout
        while not until():
            left = deadline - time.monotonic()
            if left <= 0:
                raise DeployError(f"no {what} within {self.timeout:g} s (is the world up?)")
            if tick is not None:
                tick()
            try:
                tag, key, data = self.inbox.get(timeout=min(left, 0.2))
            except queue.Empty:
                continue
            self._handle(tag, key, data)

    def _handle(self, tag: str, key: str, data: Any) -> None:
        name = self.keys.name_of(key)
        if tag == "alive":
            if data:
                self.live.add(name)
                self.world_seen |= name == WORLD
            else:
                self.live.discard(name)
                if name == WORLD and not self.stopped:
                    raise DeployError("the world process is gone")
            return
        try:
            frame = decode(data)
        except WireError as error:
            self.transport.rejected.append(f"{key}: {error}")
            return
        if not isinstance(frame, ControlFrame):
            return
        if tag == "start" and self.mission is None:
            self.mission = frame.body
        elif tag == "clock":
            self.clocks.append(frame.body)
        elif tag == "control" and frame.body.get("stop"):
            self.stopped = True

    def hello(self) -> None:
        """Say hello until the world hands over the mission; start the agent, then wait
        to see every live robot's token (so that their subscribers are known here)."""

        def say() -> None:
            body = encode_control(0, {"robot": self.robot})
            self.session.put(self.keys.hello(self.robot), body)

        self._pump(lambda: self.mission is not None, "mission from the world", say)
        mission = self.mission
        assert mission is not None
        self.core.start(mission)
        for src, count in mission.get("frames", {}).items():
            self.transport.frames_seen[src] = int(count)
        live = set(mission.get("live", ())) - {self.robot}
        self._pump(lambda: live <= self.live, "token of every live robot")

    def next_clock(self) -> dict[str, Any] | None:
        """The next tick's clock once its copies are in; None when the run is over."""
        last = self.core.tick_index
        self._pump(lambda: self.stopped or any(c["tick"] > last for c in self.clocks), "clock")
        if not any(c["tick"] > last for c in self.clocks):
            return None
        clock = next(c for c in self.clocks if c["tick"] > last)
        self.clocks = [c for c in self.clocks if c["tick"] > clock["tick"]]
        alive = set(clock["alive"])
        self._pump(
            lambda: alive <= self.live | {self.robot},
            f"token of every robot at tick {clock['tick']}",
        )
        counts = {s: n for s, n in clock["frames"].items() if s in alive}
        # A robot killed since its last report may have sent frames before it died: wait
        # a little for them, so that their copies are dropped as a crash's, as recorded.
        gone = {
            s: n for s, n in clock["frames"].items() if s not in alive and s not in self.mourned
        }
        if gone:
            self.transport.wait_frames(gone, min(1.0, self.timeout))
            self.mourned |= set(gone)
        deadline = time.monotonic() + self.timeout
        while not self.transport.wait_frames(counts, 0.02):
            self._drain()  # a world gone while copies are awaited ends the wait
            if time.monotonic() > deadline:
                raise DeployError(
                    f"copies of tick {clock['tick']} missing after {self.timeout:g} s"
                )
        return clock

    def _drain(self) -> None:
        while True:
            try:
                tag, key, data = self.inbox.get_nowait()
            except queue.Empty:
                return
            self._handle(tag, key, data)
