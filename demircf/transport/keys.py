"""The Zenoh key space of a launched run (README, "Running as processes").

Every key starts with ``demircf/<run>/``, the run id, so that two launches on one
machine never see each other's traffic:

| key | who puts it | what |
|---|---|---|
| ``demircf/<run>/copy/<robot>`` | the agent | its COPY frames (`demircf.transport.wire`) |
| ``demircf/<run>/clock`` | the world | a CONTROL frame a tick: sim time, bodies, perception |
| ``demircf/<run>/report/<robot>`` | the agent | its tick: beliefs, command, counts, events |
| ``demircf/<run>/hello/<robot>`` | the agent | "I am up": asks for its start |
| ``demircf/<run>/start/<robot>`` | the world | the agent's mission when it joins |
| ``demircf/<run>/control`` | the world | ``stop``: the run is over |
| ``demircf/<run>/alive/<robot>`` | the agent | its liveliness token |
| ``demircf/<run>/alive/world`` | the world | the world's liveliness token |
"""

from __future__ import annotations

import re
from dataclasses import dataclass

RUN_ID = re.compile(r"^[A-Za-z0-9_-]{1,64}$")
ROBOT_ID = re.compile(r"^[A-Za-z0-9_.-]{1,64}$")


@dataclass(frozen=True)
class KeySpace:
    """The keys of run `run`; `ValueError` when the run id is not a key chunk."""

    run: str

    def __post_init__(self) -> None:
        if not RUN_ID.match(self.run):
            raise ValueError(f"run id {self.run!r}: use 1-64 letters, digits, '_' or '-'")

    @property
    def root(self) -> str:
        """The prefix of every key of the run."""
        return f"demircf/{self.run}"

    def copy(self, robot: str = "*") -> str:
        """Where `robot` puts its COPY frames (``*``: every robot's)."""
        return f"{self.root}/copy/{robot}"

    @property
    def clock(self) -> str:
        """The world's clock."""
        return f"{self.root}/clock"

    def report(self, robot: str = "*") -> str:
        """Where `robot`'s agent reports each tick."""
        return f"{self.root}/report/{robot}"

    def hello(self, robot: str = "*") -> str:
        """Where `robot`'s agent says it is up."""
        return f"{self.root}/hello/{robot}"

    def start(self, robot: str) -> str:
        """Where the world hands `robot`'s agent its mission."""
        return f"{self.root}/start/{robot}"

    @property
    def control(self) -> str:
        """The world's run-wide commands (stop)."""
        return f"{self.root}/control"

    def alive(self, name: str = "*") -> str:
        """The liveliness token of `name` (a robot or ``world``)."""
        return f"{self.root}/alive/{name}"

    def name_of(self, key: str) -> str:
        """The last chunk of `key`: the robot a per-robot key is about."""
        return key.rsplit("/", 1)[-1]
