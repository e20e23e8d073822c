"""In-process against multi-process runs of the same scenarios and seeds (issue 28, §7.3).

For each scenario, seed, loss and team size the benchmark runs the scenario three ways:

* ``in-process``: `demircf run` (the simulator's radio, every agent in one process), in
  a child process so that its peak memory is its own;
* ``loopback``: `sim.world_run.WorldRun` over `sim.remote_agent.LocalLink`, the launched
  run's protocol and fault layer in one process (its agents' decision times are those
  of the in-process column: the same agent code with no middleware);
* ``launched``: `demircf launch`, the world and one process per robot over Zenoh.

It reports completion, simulated time, copies sent, wall seconds per simulated second
(the run's ticks, without starting the processes; `wall_s` is the whole run's),
per-frame latency (put to arrival, one machine's clock; median and p99 over every
agent), decision time (a tick's handling of copies, the agent's tick and its sends;
median and p99) and peak memory per agent (the in-process run's peak divided by its
agents). Writes DIR/deploy_runs.json, DIR/deploy.md and DIR/deploy.png.

    .venv/bin/python -m bench.deploy [--scenarios NAME...] [--seeds N] [--losses L...]
        [--team K...] [--team-scenario NAME] [--out DIR] [--modes M...] [--check-trace]
        [--quick]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tqdm import tqdm

from bench.options import positive_int
from sim.launch import Launcher
from sim.outputs import Overrides, prepare
from sim.remote_agent import LocalLink
from sim.world_run import WorldRun, hosting_problem

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
SHIPPED = sorted(p.stem for p in SCENARIOS.glob("*.yaml"))


def _quantile(values: list[float], q: float) -> float | None:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))] if ordered else None


def _options(loss: float | None, robots: int | None) -> list[str]:
    argv: list[str] = []
    if loss is not None:
        argv += ["--loss", str(loss)]
    if robots is not None:
        argv += ["--robots", str(robots)]
    return argv


def in_process(path: Path, seed: int, loss: float | None, robots: int | None) -> dict[str, Any]:
    """`demircf run` in a child process: its summary, wall time and peak memory."""
    with tempfile.TemporaryDirectory() as folder:
        argv = [sys.executable, "-m", "demircf", "run", str(path), "--seed", str(seed)]
        argv += [*_options(loss, robots), "--out", folder, "--no-render", "--json"]
        started = time.monotonic()
        proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        out = proc.stdout.read() if proc.stdout else b""
        _, _, usage = os.wait4(proc.pid, 0)
        wall = time.monotonic() - started
    summary = json.loads(out)
    agents = len(summary["path_m"])
    return {
        "summary": summary,
        "wall_s": wall,
        "rss_per_agent_kib": usage.ru_maxrss / max(1, agents),
    }


def loopback(path: Path, seed: int, loss: float | None, robots: int | None) -> dict[str, Any]:
    """The launched run's protocol in one process: summary and decision times."""
    scenario = prepare(path, Overrides(robots=robots, loss=loss))
    link = LocalLink(scenario, seed)
    started = time.monotonic()
    summary = WorldRun(scenario, seed, link).run().summary
    wall = time.monotonic() - started
    decisions = [d for a in [*link.agents.values(), *link.killed] for d in a.decisions]
    return {"summary": summary, "wall_s": wall, "decisions": decisions}


def launched(
    path: Path, seed: int, loss: float | None, robots: int | None, check: bool = False
) -> dict[str, Any]:
    """`demircf launch`: summary, wall time and the agents' measures; with `check`, whether
    TLC accepts the merged trace."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder)
        result = Launcher(path, seed, out, _options(loss, robots), render=False).run()
        if result.world_status != 0 or result.errors:
            return {"error": "; ".join(result.errors) or f"world exit {result.world_status}"}
        summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
        stats = [json.loads(p.read_text()) for p in sorted((out / "procs").glob("*.stats.json"))]
        trace_ok = None
        if check:
            from demircf.verify.tracecheck import check_trace

            trace_ok = check_trace(out / "trace.jsonl", timeout=600).ok
    return {
        "trace_ok": trace_ok,
        "summary": summary,
        "wall_s": result.wall_s,
        "latencies": [x for s in stats for x in s["latency_samples"]],
        "decisions": [x for s in stats for x in s["decision_samples"]],
        "rss_per_agent_kib": statistics.mean(s["max_rss_kib"] for s in stats) if stats else None,
        "processes": 1 + len(result.agents),
    }


def _row(mode: str, key: dict[str, Any], got: dict[str, Any]) -> dict[str, Any]:
    if "error" in got:
        return {**key, "mode": mode, "error": got["error"]}
    s = got["summary"]
    sim = float(s["sim_time_s"])
    lat, dec = got.get("latencies", []), got.get("decisions", [])
    return {
        **key,
        "mode": mode,
        "completed": bool(s["completed"]),
        "outcome": s["outcome"]["status"],
        "sim_time_s": sim,
        "copies_sent": s["copies"]["sent"],
        "wall_s": round(got["wall_s"], 3),
        "wall_per_sim_s": round(float(s["wall_time_s"]) / sim, 5) if sim else None,
        "latency_ms_median": None if not lat else round(1e3 * statistics.median(lat), 3),
        "latency_ms_p99": None if not lat else round(1e3 * (_quantile(lat, 0.99) or 0), 3),
        "decision_ms_median": None if not dec else round(1e3 * statistics.median(dec), 4),
        "decision_ms_p99": None if not dec else round(1e3 * (_quantile(dec, 0.99) or 0), 4),
        "rss_mib_per_agent": None
        if got.get("rss_per_agent_kib") is None
        else round(got["rss_per_agent_kib"] / 1024, 1),
        "processes": got.get("processes", 1),
        "trace_ok": got.get("trace_ok"),
    }


MODES = ("in-process", "loopback", "launched")


def measure(
    cases: Sequence[tuple[str, int, float | None, int | None]],
    progress: bool = True,
    check: bool = False,
    modes: Sequence[str] = MODES,
) -> list[dict[str, Any]]:
    """Every case (scenario, seed, loss, robots) each way of `modes`; one row per way."""
    rows = []
    for name, seed, loss, robots in tqdm(cases, disable=not progress, unit="case"):
        path = SCENARIOS / f"{name}.yaml"
        key = {"scenario": name, "seed": seed, "loss": loss, "robots": robots}
        if "in-process" in modes:
            rows.append(_row("in-process", key, in_process(path, seed, loss, robots)))
        if "loopback" in modes:
            rows.append(_row("loopback", key, loopback(path, seed, loss, robots)))
        if "launched" in modes:
            rows.append(_row("launched", key, launched(path, seed, loss, robots, check)))
    return rows


def _cell(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    return f"{value:g}" if isinstance(value, float) else str(value)


COLUMNS = (
    ("scenario", "scenario"),
    ("robots", "robots"),
    ("loss", "loss"),
    ("seed", "seed"),
    ("mode", "mode"),
    ("completed", "completed"),
    ("sim_time_s", "sim s"),
    ("copies_sent", "copies"),
    ("wall_per_sim_s", "wall s / sim s"),
    ("latency_ms_median", "latency ms p50"),
    ("latency_ms_p99", "p99"),
    ("decision_ms_median", "decision ms p50"),
    ("decision_ms_p99", "p99"),
    ("rss_mib_per_agent", "MiB / agent"),
    ("trace_ok", "TLC"),
)


def render(rows: Sequence[dict[str, Any]]) -> str:
    """The rows as a markdown table, then the completion counts per mode."""
    lines = [
        "| " + " | ".join(title for _, title in COLUMNS) + " |",
        "|" + "---|" * len(COLUMNS),
    ]
    for row in rows:
        if "error" in row:
            lines.append(
                f"| {row['scenario']} | {_cell(row['robots'])} | | | {row['mode']} | "
                f"error: {row['error']} |"
            )
            continue
        lines.append("| " + " | ".join(_cell(row.get(k)) for k, _ in COLUMNS) + " |")
    lines.append("")
    for mode in MODES:
        mine = [r for r in rows if r["mode"] == mode]
        if not mine:
            continue
        done = sum(1 for r in mine if r.get("completed"))
        lines.append(f"- {mode}: {done}/{len(mine)} runs completed")
    checked = [r for r in rows if r.get("trace_ok") is not None]
    if checked:
        valid = sum(1 for r in checked if r["trace_ok"])
        lines.append(f"- launched runs whose merged trace TLC accepts: {valid}/{len(checked)}")
    return "\n".join(lines)


def plot(rows: Sequence[dict[str, Any]], path: Path) -> None:
    """Wall seconds per simulated second and latency against team size."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    team = [r for r in rows if r.get("robots") is not None and "error" not in r]
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for mode, mark in (("in-process", "o-"), ("loopback", "s--"), ("launched", "^-")):
        mine = sorted((r for r in team if r["mode"] == mode), key=lambda r: r["robots"])
        left.plot(
            [r["robots"] for r in mine], [r["wall_per_sim_s"] for r in mine], mark, label=mode
        )
    left.set_xlabel("robots (agent processes when launched)")
    left.set_ylabel("wall s per simulated s")
    left.legend()
    launched_rows = sorted((r for r in team if r["mode"] == "launched"), key=lambda r: r["robots"])
    sizes = [r["robots"] for r in launched_rows]
    right.plot(
        sizes, [r["latency_ms_median"] for r in launched_rows], "^-", label="frame latency p50"
    )
    right.plot(sizes, [r["latency_ms_p99"] for r in launched_rows], "v-", label="frame latency p99")
    right.plot(sizes, [r["decision_ms_p99"] for r in launched_rows], "x-", label="decision p99")
    right.set_xlabel("robots (agent processes)")
    right.set_ylabel("ms")
    right.set_yscale("log")
    right.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def build_parser() -> argparse.ArgumentParser:
    """Command-line options of the benchmark."""
    parser = argparse.ArgumentParser(
        description="In-process against multi-process (Zenoh) runs of the same scenarios.",
    )
    parser.add_argument(
        "--scenarios",
        nargs="+",
        metavar="NAME",
        help="scenarios of scenarios/ (default: every shipped one the world process hosts)",
    )
    parser.add_argument("--seeds", type=positive_int, default=1, help="seeds 1..N (1)")
    parser.add_argument(
        "--losses",
        nargs="+",
        default=["scenario", "0.2"],
        metavar="L",
        help="losses: 'scenario' for the scenario's own, or a probability (scenario 0.2)",
    )
    parser.add_argument(
        "--team",
        nargs="*",
        type=positive_int,
        default=[3, 6, 10, 12],
        metavar="K",
        help="team sizes for the scaling runs of --team-scenario (3 6 10 12)",
    )
    parser.add_argument("--team-scenario", default="mtrp_3x10", help="scenario of the scaling runs")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "results" / "deploy")
    parser.add_argument(
        "--modes", nargs="+", choices=MODES, default=list(MODES), help="the ways to run (all)"
    )
    parser.add_argument(
        "--check-trace", action="store_true", help="validate each launched run's trace with TLC"
    )
    parser.add_argument(
        "--quick", action="store_true", help="reference and heavy_box, team 3 and 10"
    )
    return parser


def _loss(text: str) -> float | None:
    if text == "scenario":
        return None
    value = float(text)
    if not 0.0 <= value <= 1.0:
        raise ValueError(f"loss {text} is not in [0, 1]")
    return value


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark and write its outputs."""
    args = build_parser().parse_args(argv)
    try:
        losses = [_loss(text) for text in args.losses]
    except ValueError as error:
        print(f"bench.deploy: --losses: {error}", file=sys.stderr)
        return 2
    names = args.scenarios or [
        n for n in SHIPPED if hosting_problem(prepare(SCENARIOS / f"{n}.yaml", Overrides())) is None
    ]
    if args.quick:
        names, args.team = ["reference", "heavy_box"], [3, 10]
    unknown = [n for n in [*names, args.team_scenario] if n not in SHIPPED]
    if unknown:
        print(f"bench.deploy: no scenario {', '.join(unknown)} in scenarios/", file=sys.stderr)
        return 2
    cases: list[tuple[str, int, float | None, int | None]] = [
        (n, seed, loss, None) for n in names for loss in losses for seed in range(1, args.seeds + 1)
    ]
    cases += [(args.team_scenario, 1, None, k) for k in args.team]
    rows = measure(cases, sys.stderr.isatty(), args.check_trace, args.modes)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "deploy_runs.json").write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
    table = render(rows)
    (args.out / "deploy.md").write_text(table + "\n", encoding="utf-8")
    if any(r["robots"] is not None for r in rows):
        plot(rows, args.out / "deploy.png")
    print(table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
