"""Clearing a single-item CNP auction (§4.6.1; spec `Team`, `AuctionLeader`, `AuctionOutcome`).

The auctioneer ranks the live bids it recorded (spec `LiveBids`: not from robots it
believes failed), its own included, by `(cost, robot id)`:
the `reqno` cheapest bidders form the coalition and the cheapest of them leads it.
With fewer than `reqno` bids by the deadline the auction is cancelled.
"""

from __future__ import annotations

from collections.abc import Callable, Set

from generated.task_fsm import LocalTaskEvent

CostOf = Callable[[str], float]
"""A bidder's cost for the auctioned task."""


def ranked(bidders: Set[str], cost: CostOf) -> list[str]:
    """The bidders, cheapest first, ties broken by id."""
    return sorted(bidders, key=lambda robot: (cost(robot), robot))


def team(bidders: Set[str], reqno: int, cost: CostOf) -> frozenset[str]:
    """Spec `Team(r, t)`: the `reqno` cheapest bidders (all of them when fewer bid)."""
    return frozenset(ranked(bidders, cost)[:reqno])


def leader(bidders: Set[str], reqno: int, cost: CostOf) -> str | None:
    """Spec `AuctionLeader(r, t)`: the cheapest member of the team; None without bids."""
    chosen = ranked(team(bidders, reqno, cost), cost)
    return chosen[0] if chosen else None


def outcome(me: str, bidders: Set[str], reqno: int, cost: CostOf) -> LocalTaskEvent:
    """Spec `AuctionOutcome(r, t)`: the local event the auction deadline raises."""
    if len(bidders) < reqno:
        return LocalTaskEvent.AUCTION_FAILED
    if leader(bidders, reqno, cost) == me:
        return LocalTaskEvent.AUCTION_WON
    if me in team(bidders, reqno, cost):
        return LocalTaskEvent.AUCTION_JOINED
    return LocalTaskEvent.AUCTION_DELEGATED
