"""Pictures of a run: `paths.png` (paths, targets, areas, dependencies, obstacles,
failures, titled with how the run ended) and a GIF or MP4."""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import numpy.typing as npt
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, Polygon, Rectangle

from demircf.mission.model import DepKind, Point, Task
from sim.runner import Result


def _scene(ax: Axes, result: Result) -> None:
    """Obstacles, boxes, task locations and failure marks."""
    scenario, world = result.scenario, result.world
    width, height = scenario.size
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_aspect("equal")
    for vertices in scenario.obstacles:
        ax.add_patch(Polygon(vertices, closed=True, color="0.35"))
    for box in scenario.boxes:
        x, y = box.at
        w, h = box.size
        ax.add_patch(Rectangle((x - w / 2, y - h / 2), w, h, fill=False, ls="--", ec="tab:brown"))
        bx, by = world.position(box.id)
        ax.add_patch(Rectangle((bx - w / 2, by - h / 2), w, h, color="tab:brown", alpha=0.6))
    unachievable = set(result.summary["tasks_unachievable"])
    for task in scenario.mission.tasks:
        if task.relinfo.area:
            outline = Polygon(task.relinfo.area, closed=True, fill=False, ls=":", ec="tab:green")
            ax.add_patch(outline)
    _dependencies(ax, scenario.mission.tasks)
    for task in scenario.mission.tasks:
        where = _where(task)
        if where is None:
            continue
        style = "kx" if task.id in unachievable else "b^"
        ax.plot(*where, style, ms=7)
        ax.annotate(str(task.id), where, textcoords="offset points", xytext=(4, 4), fontsize=7)
    for mark in result.marks:
        if mark["kind"] == "crash":
            ax.plot(*mark["at"], "o", color="red", ms=10, label=f"{mark['robot']} fails")
        elif mark["kind"] == "trap":
            ax.plot(*mark["at"], "s", color="orange", ms=8, label=f"{mark['robot']} trapped")


def _where(task: Task) -> Point | None:
    """Where a task is drawn: its location, else the centre of its area."""
    info = task.relinfo
    if info.location is not None:
        return info.location
    if info.area:
        xs, ys = zip(*info.area, strict=True)
        return (sum(xs) / len(xs), sum(ys) / len(ys))
    return None


def _dependencies(ax: Axes, tasks: tuple[Task, ...] | list[Task]) -> None:
    """An arrow from each predecessor to its dependent: solid for a hard dependency,
    dashed for a soft one (§4.2)."""
    where = {task.id: _where(task) for task in tasks}
    for task in tasks:
        for dep in task.deplist:
            start, end = where.get(dep.task), where[task.id]
            if start is None or end is None:
                continue
            style = "-" if dep.kind is DepKind.HARD else "--"
            arrow = FancyArrowPatch(
                start, end, arrowstyle="->", mutation_scale=8, ls=style, color="0.5", lw=0.7
            )
            ax.add_patch(arrow)


def render_paths(result: Result, path: Path) -> None:
    """Write the robots' paths over the scene to `path` (PNG)."""
    fig = Figure(figsize=(6, 6), dpi=120)
    ax = fig.add_subplot()
    _scene(ax, result)
    for robot, points in sorted(result.world.paths().items()):
        if robot in result.world.robots:
            xs, ys = zip(*points, strict=True)
            ax.plot(xs, ys, lw=1.2, label=robot)
            ax.plot(xs[0], ys[0], "k.", ms=5)
    summary = result.summary
    ax.set_title(
        f"{summary['scenario']} seed {summary['seed']}: {summary['outcome']['status']} "
        f"at {summary['sim_time_s']:.1f} s\n{summary['tasks_achieved']}/"
        f"{summary['tasks_total']} tasks achieved, {summary['total_path_m']:.1f} m",
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="upper right")
    fig.savefig(path, bbox_inches="tight")


def record(result: Result, path: Path, fps: int = 10) -> None:
    """Write the recorded robot positions as an animation: GIF or MP4 by `path`'s suffix."""
    fig = Figure(figsize=(4, 4), dpi=80)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    images: list[npt.ArrayLike] = []
    trail: dict[str, list[tuple[float, float]]] = {}
    for frame in result.frames:
        ax.clear()
        _scene(ax, result)
        for robot, where in sorted(frame.items()):
            trail.setdefault(robot, []).append(where)
            xs, ys = zip(*trail[robot], strict=True)
            ax.plot(xs, ys, lw=0.8)
            ax.plot(*where, "o", ms=4)
        canvas.draw()
        images.append(np.asarray(canvas.buffer_rgba())[..., :3].copy())
    if not images:
        return
    if path.suffix == ".mp4":
        imageio.mimsave(path, images, fps=fps, macro_block_size=1)
    else:
        imageio.mimsave(path, images, duration=1.0 / fps, loop=0)
