"""Random feasible missions and worlds, drawn the way a user would write them.

`draw_scenario(seed)` gives a scenario document (plain data, `to_yaml` writes it) of 2-8
robots and 4-20 tasks of the types the simulator executes: VISIT (goto), SEARCH
(spiral), CLEAN (cover), MOVE (push a box, by a coalition of `reqno` robots when heavy)
and PICKUP + DELIVER pairs (carry an item), with acyclic hard and soft dependencies, in a
walled world with rectangular obstacles. Half the draws limit the radio's range, half
give no `timing` block, some crash a robot or withhold a task until the operator adds
it. The same seed gives the same document.

Feasible by construction: every task has `reqno` capable robots among those that never
crash; obstacles keep a corridor from each other and from the walls, so the free space
is connected and every goal reachable; every body and goal keeps clear of the obstacles,
the walls and the other bodies; a box's straight way to its destination is clear and
its mass needs exactly `reqno` robots' motors; a withheld task has no dependents. The
project's own checks judge the result (`problems`): loading (`sim.scenario`), the
warnings of `sim.lint`, the campaign's `feasibility` and the path planner.
"""

from __future__ import annotations

import math
import random
from typing import Any

import yaml

from demircf.mission.model import Point
from sim.bodies import GRAVITY
from sim.fault_campaign import feasibility
from sim.lint import lint
from sim.pathplan import GridPlanner
from sim.run_state import build_world
from sim.scenario import Body, Scenario

FAMILIES = ("visit", "search", "clean", "push", "carry")
"""The kinds of task a draw mixes: their types are VISIT, SEARCH, CLEAN, MOVE and
PICKUP + DELIVER (a carry is two tasks)."""

CAPABILITY = {"search": "SCANNER", "clean": "BRUSH", "push": "BUMPER", "carry": "GRIPPER"}
"""The capability each family's tasks require (a VISIT requires none or one of these)."""

ROBOTS = (2, 8)
TASKS = (4, 20)
"""The team's size and the task count, each drawn uniformly in its closed range."""

BODY = Body()
"""Every robot's body: the defaults, which the documents leave out."""

WALL_GAP = 0.6
"""Free corridor (m) between obstacles, and between an obstacle and the wall."""

PAD = 4 * BODY.radius
"""Clearance (m) a robot start, a goal or an item keeps from everything else."""

SHARE = {"radio": 0.5, "timing": 0.5, "crash": 0.3, "withheld": 0.3}
"""The share of draws with a limited radio range, a `timing` block, a crash, a
withheld task."""


class Crowded(Exception):
    """No free place for a body in the world drawn; the draw starts over."""


# ---- geometry: capsules (segments with a radius) and axis-aligned rectangles ----

Rect = tuple[float, float, float, float]
Capsule = tuple[Point, Point, float]


def _point_segment(p: Point, a: Point, b: Point) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    length = dx * dx + dy * dy
    t = (
        0.0
        if length == 0
        else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length))
    )
    return math.dist(p, (a[0] + t * dx, a[1] + t * dy))


def _crosses(a: Point, b: Point, c: Point, d: Point) -> bool:
    def side(p: Point, q: Point, r: Point) -> float:
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])

    return side(a, b, c) * side(a, b, d) < 0 and side(c, d, a) * side(c, d, b) < 0


def _segments(a: Point, b: Point, c: Point, d: Point) -> float:
    """The distance between segments ab and cd."""
    if _crosses(a, b, c, d):
        return 0.0
    return min(
        _point_segment(a, c, d),
        _point_segment(b, c, d),
        _point_segment(c, a, b),
        _point_segment(d, a, b),
    )


def _edges(rect: Rect) -> list[tuple[Point, Point]]:
    x0, y0, x1, y1 = rect
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    return [(corners[k], corners[(k + 1) % 4]) for k in range(4)]


def _inside(p: Point, rect: Rect) -> bool:
    return rect[0] <= p[0] <= rect[2] and rect[1] <= p[1] <= rect[3]


def _rect_segment(rect: Rect, a: Point, b: Point) -> float:
    if _inside(a, rect) or _inside(b, rect):
        return 0.0
    return min(_segments(a, b, c, d) for c, d in _edges(rect))


def _rects(r: Rect, s: Rect) -> float:
    dx = max(0.0, s[0] - r[2], r[0] - s[2])
    dy = max(0.0, s[1] - r[3], r[1] - s[3])
    return math.hypot(dx, dy)


class Layout:
    """What a world drawn so far holds: obstacles, reserved areas and capsules."""

    def __init__(self, rng: random.Random, width: float, height: float) -> None:
        self.rng = rng
        self.width = width
        self.height = height
        self.obstacles: list[Rect] = []
        self.areas: list[Rect] = []
        self.capsules: list[Capsule] = []

    def _wall(self, a: Point, b: Point) -> float:
        return min(min(p[0], self.width - p[0], p[1], self.height - p[1]) for p in (a, b))

    def clearance(self, a: Point, b: Point) -> float:
        """How far segment ab keeps from the walls and from everything taken."""
        gaps = [self._wall(a, b)]
        gaps += [_rect_segment(r, a, b) for r in self.obstacles + self.areas]
        gaps += [_segments(a, b, c, d) - radius for c, d, radius in self.capsules]
        return min(gaps)

    def _uniform(self, margin: float) -> Point:
        x = round(self.rng.uniform(margin, self.width - margin), 2)
        y = round(self.rng.uniform(margin, self.height - margin), 2)
        return (x, y)

    def point(self, radius: float, pad: float = PAD) -> Point:
        """A free point for a disc of `radius`, `pad` clear of everything; taken."""
        for _ in range(200):
            p = self._uniform(radius + pad)
            if self.clearance(p, p) >= radius + pad:
                self.capsules.append((p, p, radius))
                return p
        raise Crowded

    def way(self, radius: float, low: float, high: float) -> tuple[Point, Point]:
        """A free straight way between `low` and `high` m long for a disc of `radius`."""
        for _ in range(200):
            a = self._uniform(radius + PAD)
            angle = self.rng.uniform(0.0, 2.0 * math.pi)
            length = self.rng.uniform(low, high)
            b = (
                round(a[0] + length * math.cos(angle), 2),
                round(a[1] + length * math.sin(angle), 2),
            )
            if self.clearance(a, b) >= radius + PAD:
                self.capsules.append((a, b, radius))
                return a, b
        raise Crowded

    def rect(self, low: float, high: float, gap: float, area: bool) -> Rect:
        """A free rectangle of sides in [low, high] `gap` clear of everything; taken as an
        area (kept clear of bodies) or an obstacle."""
        for _ in range(200):
            w, h = self.rng.uniform(low, high), self.rng.uniform(low, high)
            if not area and self.rng.random() < 0.5:
                w, h = (w, min(h, 0.25)) if self.rng.random() < 0.5 else (min(w, 0.25), h)
            x0, y0 = self._uniform(gap)
            r = (x0, y0, round(x0 + w, 2), round(y0 + h, 2))
            inside = r[2] <= self.width - gap and r[3] <= self.height - gap
            others = [_rects(r, s) for s in self.obstacles + self.areas]
            bodies = [_rect_segment(r, c, d) - radius for c, d, radius in self.capsules]
            if inside and min([gap, *others]) >= gap and min([gap, *bodies]) >= gap:
                (self.areas if area else self.obstacles).append(r)
                return r
        raise Crowded


# ---- drawing ----


def draw_scenario(seed: int, time_limit: float | None = None) -> dict[str, Any]:
    """The scenario document of draw `seed` (its own time limit unless `time_limit`)."""
    rng = random.Random(f"user-mission:{seed}")
    while True:
        try:
            return _draw(rng, seed, time_limit)
        except Crowded:
            continue


def _draw(rng: random.Random, seed: int, time_limit: float | None) -> dict[str, Any]:
    robots = rng.randint(*ROBOTS)
    count = rng.randint(*TASKS)
    crash = rng.random() < SHARE["crash"]
    withhold = rng.random() < SHARE["withheld"]
    side = math.sqrt(1.0 + 0.6 * count + 0.3 * robots)
    width = round(rng.uniform(0.8, 1.3) * side + 1.0, 1)
    height = round(rng.uniform(0.8, 1.3) * side + 1.0, 1)
    layout = Layout(rng, width, height)
    for _ in range(rng.choice((0, 1, 2, 2, 3, 4))):
        layout.rect(0.3, 1.2, WALL_GAP, area=False)
    families = _families(rng, count)
    spare = 1 if crash else 0
    most = max(1, min(3, robots - spare))
    world: dict[str, list[dict[str, Any]]] = {"boxes": [], "items": []}
    tasks: list[dict[str, Any]] = []
    work = 0.0
    for family in families:
        made = _tasks(rng, layout, family, len(tasks), most, world)
        work += _work(made, family)
        tasks += made
    _depend(rng, tasks)
    speeds = [rng.choice((0.1, 0.15, 0.2)) for _ in range(robots)]
    starts = [layout.point(BODY.radius) for _ in range(robots)]
    team = _team(rng, robots, tasks, spare)
    travel = 0.5 * math.hypot(width, height) * len(tasks)
    limit = time_limit or _limit(work + travel, robots, min(speeds))
    mission: dict[str, Any] = {
        "version": 1,
        "name": f"user-{seed}",
        "world": {"width": width, "height": height},
        "robots": [
            {"id": f"R{k + 1}", "capabilities": caps, "speed": speed, "start": list(start)}
            for k, (caps, speed, start) in enumerate(zip(team, speeds, starts, strict=True))
        ],
        "tasks": tasks,
    }
    document: dict[str, Any] = {
        "scenario": 1,
        "name": f"user-{seed}",
        "description": f"a random user mission (sim.mission_draw, seed {seed})",
        "mission": mission,
    }
    shapes = {
        "obstacles": [{"rect": list(r)} for r in layout.obstacles],
        **{k: v for k, v in world.items() if v},
    }
    if any(shapes.values()):
        document["world"] = {k: v for k, v in shapes.items() if v}
    if rng.random() < SHARE["radio"]:
        diagonal = math.hypot(width, height)
        document["radio"] = {"range_m": round(rng.uniform(0.3, 0.8) * diagonal, 1)}
    if rng.random() < SHARE["timing"]:
        beacon = rng.choice((1, 2, 4))
        document["timing"] = {
            "beacon": beacon,
            "silence": rng.choice((5, 8)) * beacon,
            "holder_timeout": rng.choice((12, 20)),
        }
    faults = _faults(rng, mission, crash, withhold, limit)
    if faults:
        document["faults"] = faults
    document["time_limit"] = limit
    return document


def _families(rng: random.Random, count: int) -> list[str]:
    """Families whose tasks add up to `count` (a carry is two tasks)."""
    chosen = rng.sample(FAMILIES, rng.randint(1, len(FAMILIES)))
    families: list[str] = []
    while sum(2 if f == "carry" else 1 for f in families) < count:
        left = count - sum(2 if f == "carry" else 1 for f in families)
        fits = [f for f in chosen if f != "carry" or left >= 2] or ["visit"]
        families.append(rng.choice(fits))
    return families


def _tasks(
    rng: random.Random,
    layout: Layout,
    family: str,
    first: int,
    most: int,
    world: dict[str, list[dict[str, Any]]],
) -> list[dict[str, Any]]:
    """The task(s) of one `family`, numbered from `first`, their bodies put in `world`."""
    cap = CAPABILITY.get(family)
    reqcap = [cap] if cap else rng.choice(([], [], [rng.choice(list(CAPABILITY.values()))]))
    if family == "visit":
        where = layout.point(0.0)
        return [{"id": first, "type": "VISIT", "reqcap": reqcap, "relinfo": {"location": [*where]}}]
    if family == "search":
        where = layout.point(0.3)
        return [
            {"id": first, "type": "SEARCH", "reqcap": reqcap, "relinfo": {"location": [*where]}}
        ]
    if family == "clean":
        x0, y0, x1, y1 = layout.rect(0.6, 1.4, PAD, area=True)
        area = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
        return [{"id": first, "type": "CLEAN", "reqcap": reqcap, "relinfo": {"area": area}}]
    if family == "push":
        reqno = rng.choice([1, 1, 2, 2, 3][: 2 + 2 * (most >= 2) + (most >= 3)])
        size = {1: 0.15, 2: 0.2, 3: 0.3}[reqno]
        name = f"box{len(world['boxes']) + 1}"
        reach = 0.5 * size * math.sqrt(2.0) + 4.0 * BODY.radius
        start, goal = layout.way(reach, 0.8, 2.2)
        friction = BODY.max_force * (reqno - 0.5)
        mass = round(friction / (0.5 * GRAVITY), 3)
        world["boxes"].append(
            {"id": name, "at": [*start], "size": [size, size], "mass": mass, "mu": 0.5}
        )
        task: dict[str, Any] = {"id": first, "type": "MOVE", "reqcap": reqcap}
        if reqno > 1:
            task["reqno"] = reqno
        task["relinfo"] = {"object": name, "location": [*start], "destination": [*goal]}
        return [task]
    name = f"item{len(world['items']) + 1}"
    at, goal = layout.point(0.05), layout.point(0.05)
    world["items"].append({"id": name, "at": [*at]})
    return [
        {
            "id": first,
            "type": "PICKUP",
            "reqcap": reqcap,
            "relinfo": {"object": name, "location": [*at]},
        },
        {
            "id": first + 1,
            "type": "DELIVER",
            "reqcap": list(reqcap),
            "deplist": [f"H{first}"],
            "relinfo": {"object": name, "destination": [*goal]},
        },
    ]


def _work(tasks: list[dict[str, Any]], family: str) -> float:
    """A rough length (m) of the work the tasks of one family take, travel excluded."""
    info = tasks[0]["relinfo"]
    if family == "push":
        return 4.0 * math.dist(info["location"], info["destination"]) * tasks[0].get("reqno", 1)
    if family == "carry":
        return math.dist(info["location"], tasks[1]["relinfo"]["destination"])
    if family == "clean":
        (x0, y0), _, (x1, y1), _ = info["area"]
        return (x1 - x0) * (y1 - y0) / (2.0 * BODY.sensor_range) + 2.0
    if family == "search":
        return 12.0
    return 0.0


def _limit(work: float, robots: int, speed: float) -> float:
    """A time limit ample for `work` m of driving shared by the robots at `speed`:
    three times that duration and 300 s more, in 600..3000 s."""
    return float(min(3000, max(600, round(3.0 * work / (speed * robots) + 300, -2))))


def _depend(rng: random.Random, tasks: list[dict[str, Any]]) -> None:
    """Give some tasks hard or soft dependencies on earlier tasks (acyclic)."""
    for index, task in enumerate(tasks):
        if index == 0 or rng.random() > 0.35:
            continue
        own = {int(d[1:]) for d in task.get("deplist", [])}
        earlier = [t["id"] for t in tasks[:index] if t["id"] not in own]
        for dep in rng.sample(earlier, min(len(earlier), rng.randint(1, 2))):
            kind = "H" if rng.random() < 0.6 else "S"
            task.setdefault("deplist", []).append(f"{kind}{dep}")


def _team(
    rng: random.Random, robots: int, tasks: list[dict[str, Any]], spare: int
) -> list[list[str]]:
    """Each robot's capabilities: at random, then enough robots for every capability's
    largest reqno, and `spare` more."""
    needed = sorted({c for t in tasks for c in t["reqcap"]})
    caps = [{c for c in needed if rng.random() < 0.5} for _ in range(robots)]
    for cap in needed:
        want = max(t.get("reqno", 1) for t in tasks if cap in t["reqcap"]) + spare
        lacking = [k for k in range(robots) if cap not in caps[k]]
        rng.shuffle(lacking)
        while sum(1 for c in caps if cap in c) < min(want, robots):
            caps[lacking.pop()].add(cap)
    return [sorted(c) for c in caps]


def _faults(
    rng: random.Random, mission: dict[str, Any], crash: bool, withhold: bool, limit: float
) -> list[dict[str, Any]]:
    """A crash that leaves every task covered, and a withheld task with no dependents."""
    faults: list[dict[str, Any]] = []
    tasks, robots = mission["tasks"], mission["robots"]
    if crash:
        spared = [
            r["id"]
            for r in robots
            if all(
                sum(1 for o in robots if o is not r and set(t["reqcap"]) <= set(o["capabilities"]))
                >= t.get("reqno", 1)
                for t in tasks
            )
        ]
        if spared:
            victim = rng.choice(spared)
            if rng.random() < 0.5:
                faults.append({"kind": "crash", "robot": victim, "at": _soon(rng, limit)})
            else:
                faults.append({"kind": "crash", "robot": victim, "after_tasks": rng.randint(1, 2)})
    if withhold:
        needed = {int(d[1:]) for t in tasks for d in t.get("deplist", [])}
        sinks = [t["id"] for t in tasks if t["id"] not in needed]
        faults.append({"kind": "task", "task": rng.choice(sinks), "at": _soon(rng, limit)})
    return faults


def _soon(rng: random.Random, limit: float) -> float:
    """A time in the first tenth of the run, from 5 s on."""
    return round(rng.uniform(5.0, max(6.0, 0.1 * limit)), 1)


def to_yaml(document: dict[str, Any]) -> str:
    """The document as a scenario YAML file, with a line saying where it came from."""
    head = f"# {document['description']}; run with `demircf run FILE`\n"
    body = yaml.safe_dump(document, sort_keys=False, default_flow_style=None, width=100)
    return head + body


# ---- what the draw came to ----


def factors(document: dict[str, Any]) -> dict[str, Any]:
    """The factors completion is reported by: radio range limited or not, whether the
    team's starts are linked by it, timing given or not, crash or not, withheld task or
    not, the task types, the team's size and the task count."""
    mission = document["mission"]
    faults = document.get("faults", [])
    radio = document.get("radio", {}).get("range_m")
    starts = [r["start"] for r in mission["robots"]]
    return {
        "radio": "limited" if radio else "unlimited",
        "start_links": "all" if radio is None or _linked(starts, radio) else "split",
        "timing": "given" if "timing" in document else "default",
        "crash": "yes" if any(f["kind"] == "crash" for f in faults) else "no",
        "withheld": "yes" if any(f["kind"] == "task" for f in faults) else "no",
        "coalition": "yes" if any(t.get("reqno", 1) > 1 for t in mission["tasks"]) else "no",
        "obstacles": "yes" if document.get("world", {}).get("obstacles") else "no",
        "team": _band(len(mission["robots"]), ((2, 3), (4, 5), (6, 8))),
        "tasks": _band(len(mission["tasks"]), ((4, 9), (10, 14), (15, 20))),
        "types": sorted({t["type"] for t in mission["tasks"]}),
    }


def _band(value: int, bands: tuple[tuple[int, int], ...]) -> str:
    """The band ``LOW-HIGH`` of `bands` that holds `value`."""
    low, high = next(band for band in bands if band[0] <= value <= band[1])
    return f"{low}-{high}"


def _linked(points: list[list[float]], reach: float) -> bool:
    """Whether the points form one connected graph of links at most `reach` long."""
    seen, todo = {0}, [0]
    while todo:
        here = todo.pop()
        for k, p in enumerate(points):
            if k not in seen and math.dist(points[here], p) <= reach:
                seen.add(k)
                todo.append(k)
    return len(seen) == len(points)


def problems(scenario: Scenario) -> list[str]:
    """What the project's checks find wrong with a drawn scenario (empty: none): the
    warnings of `sim.lint`, a feasibility other than ``feasible``, and goals the path
    planner cannot reach from every robot's start (loading has already checked the rest)."""
    found = [p.render() for p in lint(scenario)]
    judged = feasibility(scenario)
    if judged != "feasible":
        found.append(f"feasibility: {judged}")
    grid = GridPlanner(build_world(scenario, 1), BODY.radius)
    goals = [r.start for r in scenario.mission.robots]
    for task in scenario.mission.tasks:
        info = task.relinfo
        goals += [p for p in (info.location, info.destination) if p is not None]
        goals += list(info.area or ())[:1]
    for goal in goals[1:]:
        if grid.plan(goals[0], goal) is None:
            found.append(f"no path from {list(goals[0])} to {list(goal)}")
    return found
