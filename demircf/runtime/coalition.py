"""Coalition bookkeeping of a robot (§4.7; spec `NewBids`, `NewCoal`, `NewSynced`).

A robot keeps three sets of its own: the bidders of the auction it runs, its coalition
(itself included) and the partners it heard SYNCHRONIZATION from. A row's effects
rewrite them exactly as the spec's operators do, from the beliefs before the step.
"""

from __future__ import annotations

from collections.abc import Callable, Set
from dataclasses import dataclass

from generated.task_fsm import TaskEffect

CostOf = Callable[[str], float]
"""A robot's cost for the coalition's task."""

_RESETS_SYNC = frozenset(
    {
        TaskEffect.ADOPT_TEAM,
        TaskEffect.ADOPT_AWARD,
        TaskEffect.ADOPT_JOIN,
        TaskEffect.CLEAR_COALITION,
    }
)


def costliest(robots: Set[str], cost: CostOf) -> str:
    """Spec `Costliest(S, t)`: the member with the highest cost, ties broken by id."""
    return max(robots, key=lambda robot: (cost(robot), robot))


@dataclass(frozen=True)
class Bookkeeping:
    """The robot's own sets: bids, coal and synced (spec variables of the same names)."""

    bids: frozenset[str] = frozenset()
    coal: frozenset[str] = frozenset()
    synced: frozenset[str] = frozenset()

    def partners(self, me: str) -> frozenset[str]:
        """Spec `Partners(r)`."""
        return self.coal - {me}

    def after(
        self,
        effects: Set[TaskEffect],
        me: str,
        sender: str,
        arg: Set[str],
        team: Callable[[], frozenset[str]],
        cost: CostOf,
    ) -> Bookkeeping:
        """The sets after a row with `effects` (spec `NewBids`, `NewCoal`, `NewSynced`).

        `team` computes the auction's team (spec `Team`) on demand; `arg` is the handled
        message's arg.
        """
        bids = self.bids
        if TaskEffect.OPEN_AUCTION in effects:
            bids = frozenset({me})
        elif TaskEffect.CLOSE_AUCTION in effects:
            bids = frozenset()
        elif TaskEffect.RECORD_BID in effects:
            bids = self.bids | {sender}

        partners = self.partners(me)
        coal = self.coal
        if TaskEffect.ADOPT_TEAM in effects:
            coal = team()
        elif TaskEffect.ADOPT_AWARD in effects:
            coal = frozenset(arg) | {me}
        elif TaskEffect.ADOPT_JOIN in effects:
            coal = frozenset({sender, me})
        elif TaskEffect.SWAP_MEMBER in effects:
            coal = (self.coal - {costliest(partners, cost)}) | {sender}
        elif TaskEffect.CLEAR_COALITION in effects:
            coal = frozenset()

        synced = self.synced
        if effects & _RESETS_SYNC:
            synced = frozenset()
        elif TaskEffect.SWAP_MEMBER in effects:
            synced = self.synced - {costliest(partners, cost)}
        elif TaskEffect.RECORD_SYNC in effects:
            synced = self.synced | {sender}
        return Bookkeeping(bids, coal, synced)
