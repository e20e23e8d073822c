"""Launched runs: the world and one process per robot over Zenoh on loopback (issue 28).

Every test starts real processes and checks that none outlives it. The reference run
(its crash a SIGKILL, loss 0.2) is shared by the tests that read it.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from demircf.runtime.messages import Message
from demircf.transport.keys import KeySpace
from demircf.transport.session import close_all, open_peer
from demircf.transport.wire import WIRE_VERSION, Entry, encode_copy
from generated.message_types import MsgType
from sim.faults import Crash
from sim.launch import Launch, Launcher
from sim.outputs import Overrides, prepare
from sim.remote_agent import LocalLink
from sim.world_run import WorldRun, hosting_problem

pytestmark = pytest.mark.deploy

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


def _gone(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    return False


def _no_orphans(launcher: Launcher) -> None:
    pids = [proc.pid for proc in launcher.procs.values()]
    assert pids, "the launch started no process"
    assert all(proc.poll() is not None for proc in launcher.procs.values())
    assert all(_gone(pid) for pid in pids)


def _summary(out: Path) -> dict:  # type: ignore[type-arg]
    return json.loads((out / "summary.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Launcher, Launch]:
    out = tmp_path_factory.mktemp("reference")
    launcher = Launcher(SCENARIOS / "reference.yaml", 1, out, ["--loss", "0.2"], render=False)
    return launcher, launcher.run()


def _crashed() -> str:
    """The robot the reference scenario crashes (at 18 s)."""
    (fault,) = prepare(SCENARIOS / "reference.yaml", Overrides()).faults.of(Crash)
    return fault.robot


def test_reference_with_its_crash_and_loss_completes(reference: tuple[Launcher, Launch]) -> None:
    launcher, result = reference
    dead = _crashed()
    assert result.errors == [] and result.world_status == 0
    assert result.killed == [dead]
    assert result.agents[dead] == -9, "the crash is a SIGKILL"
    assert all(code == 0 for robot, code in result.agents.items() if robot != dead)
    summary = _summary(result.out)
    assert summary["completed"]
    assert summary["copies"]["dropped"]["loss"] > 0
    crash = next(m for m in summary["faults"]["applied"] if m["kind"] == "crash")
    assert crash["robot"] == dead and crash["t"] == pytest.approx(18.0)
    _no_orphans(launcher)


def test_the_killed_agents_task_is_redone(reference: tuple[Launcher, Launch]) -> None:
    summary = _summary(reference[1].out)
    crash = next(m for m in summary["faults"]["applied"] if m["kind"] == "crash")
    assert crash["executing"] is not None, "the robot was working on a task when killed"
    achievers = summary["achievers"][str(crash["executing"])]
    assert _crashed() not in achievers and achievers


def test_the_merged_trace_validates(reference: tuple[Launcher, Launch], tlc: Path) -> None:
    from demircf.verify.tracecheck import check_trace

    out = reference[1].out
    lines = (out / "trace.jsonl").read_text(encoding="utf-8").splitlines()
    robots = {json.loads(line)["robot"] for line in lines[1:]}
    assert robots == {"R1", "R2", "R3"}
    verdict = check_trace(out / "trace.jsonl", timeout=300)
    assert verdict.ok, verdict.describe()


def test_launched_equals_the_same_protocol_in_one_process(
    reference: tuple[Launcher, Launch],
) -> None:
    scenario = prepare(SCENARIOS / "reference.yaml", Overrides(loss=0.2))
    local = WorldRun(scenario, 1, LocalLink(scenario, 1)).run().summary
    launched = _summary(reference[1].out)
    for key in ("outcome", "sim_time_s", "copies", "achievers", "path_m"):
        assert launched[key] == local[key], key


def test_heavy_box_coalition_completes_across_processes(tmp_path: Path) -> None:
    launcher = Launcher(SCENARIOS / "heavy_box.yaml", 1, tmp_path, render=False)
    result = launcher.run()
    summary = _summary(tmp_path)
    assert result.errors == [] and summary["completed"]
    [(task, achievers)] = summary["achievers"].items()
    assert len(achievers) == 2, f"task {task}, the box, needs both robots"
    _no_orphans(launcher)


def _bad_frames(run: str, port: int, stop: threading.Event) -> None:
    """Put malformed, other-version and forged frames on R1's copy key until `stop`."""
    keys = KeySpace(run)
    session = open_peer(None, [port])
    declared: list[object] = []
    try:
        forged = Message(MsgType.ACHIEVED, "R2", "", 1)
        good = encode_copy(1, "R2", 1, 0.0, [Entry("R1", 1, 0.0)], forged)
        frames = [
            b"garbage, not a frame at all",
            b"DCF" + bytes([WIRE_VERSION + 1]) + good[4:],
            good[:-2],
            good,
        ]
        while not stop.is_set():
            for frame in frames:
                session.put(keys.copy("R1"), frame)
            time.sleep(0.05)
    finally:
        close_all(session, declared)


def test_malformed_and_foreign_frames_are_survived(tmp_path: Path) -> None:
    launcher = Launcher(SCENARIOS / "heavy_box.yaml", 1, tmp_path, speed=8.0, render=False)
    stop = threading.Event()
    result: list[Launch] = []
    runner = threading.Thread(target=lambda: result.append(launcher.run()))
    runner.start()
    deadline = time.monotonic() + 60
    while len(launcher.procs) < 3 and time.monotonic() < deadline:
        time.sleep(0.05)
    injector = threading.Thread(
        target=_bad_frames, args=(launcher.run_id, launcher.world_port, stop)
    )
    injector.start()
    runner.join(timeout=120)
    stop.set()
    injector.join(timeout=10)
    assert result and result[0].errors == []
    assert _summary(tmp_path)["completed"]
    stats = json.loads((tmp_path / "procs" / "R2.stats.json").read_text(encoding="utf-8"))
    reasons = " ".join(stats["rejected_frames"])
    for why in ("bad magic", "wire version", "truncated", "not of this key's robot"):
        assert why in reasons
    _no_orphans(launcher)


def _cli(*args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    command = [sys.executable, "-m", "demircf", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=timeout, cwd=ROOT)


def test_bad_scenarios_exit_2_without_a_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nmission: 3\n", encoding="utf-8")
    for path, why in [
        (bad, "bad.yaml"),
        (tmp_path / "none.yaml", "none.yaml"),
        (SCENARIOS / "naval_mcm_ci.yaml", "not hosted as processes"),
    ]:
        done = _cli("launch", str(path), "--out", str(tmp_path / "o"))
        assert done.returncode == 2, done.stderr
        assert why in done.stderr and "Traceback" not in done.stderr


def test_a_port_in_use_and_an_unknown_robot_exit_2(tmp_path: Path) -> None:
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        common = ["--run-id", "t1", "--world-port", str(port), "--out", str(tmp_path)]
        done = _cli("world", str(SCENARIOS / "heavy_box.yaml"), *common)
        assert done.returncode == 2 and f"port {port}" in done.stderr, done.stderr
        assert "Traceback" not in done.stderr
    done = _cli("agent", "--robot", "R9", str(SCENARIOS / "heavy_box.yaml"), *common)
    assert done.returncode == 2 and "no such robot" in done.stderr


def test_an_agent_without_a_world_stops_cleanly(tmp_path: Path) -> None:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    common = ["--run-id", "t2", "--world-port", str(port), "--out", str(tmp_path)]
    done = _cli(
        "agent", "--robot", "R1", str(SCENARIOS / "heavy_box.yaml"), *common, "--timeout", "2"
    )
    assert done.returncode == 3 and "mission from the world" in done.stderr, done.stderr
    assert "Traceback" not in done.stderr


def test_a_dead_world_ends_the_launch_without_orphans(tmp_path: Path) -> None:
    launcher = Launcher(SCENARIOS / "pickup_delivery.yaml", 1, tmp_path, speed=4.0, render=False)
    result: list[Launch] = []
    runner = threading.Thread(target=lambda: result.append(launcher.run()))
    runner.start()
    traces = tmp_path / "procs"
    deadline = time.monotonic() + 60
    while len(list(traces.glob("C*.trace.jsonl"))) < 3 and time.monotonic() < deadline:
        time.sleep(0.05)  # every agent has its mission and runs
    time.sleep(0.5)
    launcher.procs["world"].kill()
    runner.join(timeout=60)
    assert result and result[0].world_status == -9
    assert any("world process is gone" in e for e in result[0].errors), result[0].errors
    assert not any("Traceback" in e for e in result[0].errors)
    _no_orphans(launcher)


def test_which_scenarios_the_world_hosts() -> None:
    hosted = {
        path.stem
        for path in SCENARIOS.glob("*.yaml")
        if hosting_problem(prepare(path, Overrides())) is None
    }
    assert {"naval_mcm", "naval_mcm_ci", "homeland_security"}.isdisjoint(hosted)
    assert {"reference", "heavy_box", "pickup_delivery", "walled_target"} <= hosted
    assert {"fig7_3_s1", "fig7_3_s2", "fig7_4"} <= hosted
    assert len(hosted) == len(list(SCENARIOS.glob("*.yaml"))) - 3


def test_a_late_robot_starts_when_due_and_the_trace_validates(tmp_path: Path, tlc: Path) -> None:
    from demircf.verify.tracecheck import check_trace

    faults = ["--fault", "arrive:R2@5", "--fault", "loss:0.3@0-20"]
    launcher = Launcher(SCENARIOS / "heavy_box.yaml", 2, tmp_path, faults, render=False)
    result = launcher.run()
    summary = _summary(tmp_path)
    assert result.errors == [] and summary["completed"]
    arrival = next(m for m in summary["faults"]["applied"] if m["kind"] == "arrive")
    assert arrival["robot"] == "R2" and arrival["t"] == pytest.approx(5.0)
    first = json.loads((tmp_path / "procs" / "R2.trace.jsonl").read_text().splitlines()[0])
    assert first["line"]["t"] >= 5.0, "R2's agent acts only once it has arrived"
    verdict = check_trace(tmp_path / "trace.jsonl", timeout=300)
    assert verdict.ok, verdict.describe()
    _no_orphans(launcher)
