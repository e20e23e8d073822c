-------------------------- MODULE DemircfRobotFSM --------------------------
(***************************************************************************)
(* The robot-model FSM of DEMiR-CF (thesis §4.8.1; Tables 4.5, 4.6): what  *)
(* a robot believes of each other robot.  Any message is evidence that its *)
(* sender runs (Table 4.6 "any type"); silence past a threshold makes it   *)
(* `failed` (Table 4.5 row 1).  Pairs with no row keep the state.          *)
(***************************************************************************)

RobotStates == {"idle", "executing", "auctioneer", "failed"}

InitialRobotState == "idle"

RobotEvents == {"HeardAuction", "HeardExecuting", "HeardStopped", "HeardOther", "Silence"}

\* The robot-model event a received message raises for its sender.
MsgRobotEvent == [
    AUCTION           |-> "HeardAuction",
    EXECUTING         |-> "HeardExecuting",
    SYNCHRONIZATION   |-> "HeardExecuting",
    LEADER_INFO       |-> "HeardExecuting",
    QUERY_LEADER      |-> "HeardExecuting",
    ACHIEVED          |-> "HeardStopped",
    CANCEL_EXEC       |-> "HeardStopped",
    CANCEL_AUCTION    |-> "HeardStopped",
    UNACHIEVABLE      |-> "HeardStopped",
    TERMINATE_COAL    |-> "HeardStopped",
    BID               |-> "HeardOther",
    AWARD_COAL_LEADER |-> "HeardOther",
    AWARD_COAL_MEMBER |-> "HeardOther",
    CONFIRM           |-> "HeardOther",
    WARNING           |-> "HeardOther",
    JOIN_REQUEST      |-> "HeardOther",
    JOIN_ACCEPT       |-> "HeardOther",
    RELEASE           |-> "HeardOther"]

RobotDefault == "keep"

RR(f, e, t) == [from |-> f, on |-> e, to |-> t]

RobotTransitions == {
    RR("idle", "HeardAuction", "auctioneer"),
    RR("executing", "HeardAuction", "auctioneer"),
    RR("failed", "HeardAuction", "auctioneer"),
    RR("idle", "HeardExecuting", "executing"),
    RR("auctioneer", "HeardExecuting", "executing"),
    RR("failed", "HeardExecuting", "executing"),
    RR("executing", "HeardStopped", "idle"),
    RR("auctioneer", "HeardStopped", "idle"),
    RR("failed", "HeardStopped", "idle"),
    RR("failed", "HeardOther", "idle"),
    RR("idle", "Silence", "failed"),
    RR("executing", "Silence", "failed"),
    RR("auctioneer", "Silence", "failed")}
=============================================================================
