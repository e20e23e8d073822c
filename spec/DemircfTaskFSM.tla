--------------------------- MODULE DemircfTaskFSM ---------------------------
(***************************************************************************)
(* The task-model FSM of DEMiR-CF (thesis §4.8.1, Fig. 4.7 single-robot    *)
(* and Fig. 4.8 multi-robot task models; Tables 4.4-4.6).                  *)
(*                                                                         *)
(* Every robot keeps one instance per task: its belief of that task.  The  *)
(* figures are not in the thesis text, so the transitions are designed     *)
(* here from the state list and the precaution tables.  The table is data: *)
(* Demircf.tla steps through exactly TaskTransitions, and codegen renders  *)
(* exactly this set into Python.                                           *)
(*                                                                         *)
(* A row R(from, on, guard, to, owner, emit, do) reads: in state `from`,   *)
(* on event `on`, if guard `guard` holds, go to `to`, set the believed     *)
(* holder of the task as `owner` says, send the messages `emit` (pairs     *)
(* <<type, recipient>>) and apply the bookkeeping effects `do`.            *)
(* A (state, event) pair with no row whose guard holds is ignored: the     *)
(* belief does not change and nothing is sent (TaskDefault).               *)
(***************************************************************************)

TaskStates == {
    "available",              \* neither in execution nor in auction
    "uncertain",              \* information lost; treated as available
    "self_auctioned",         \* this robot runs the auction for it
    "others_auctioned",       \* another robot runs the auction for it
    "awarded",                \* this robot won it (or selected itself)
    "self_inexec_wait_sync",  \* executing in a coalition, not yet synchronized
    "self_inexec",            \* executing (synchronized, or alone)
    "others_inexec",          \* other robots execute it
    "achieved",               \* final: done
    "unachievable"}           \* found not traversable/achievable

InitialTaskState == "available"

\* States in which the task gives its robot an exclusive role (§4.6.3).
ExclusiveTaskStates == {"self_auctioned", "awarded", "self_inexec_wait_sync", "self_inexec"}

\* States in which the robot works on (or is committed to) the task.
ExecutionTaskStates == {"awarded", "self_inexec_wait_sync", "self_inexec"}

\* States from which the robot may select the task: nobody holds it.
OpenTaskStates == {"available", "uncertain"}

\* States in which another robot auctions or executes the task.
HeldByOthersTaskStates == {"others_auctioned", "others_inexec"}

\* States in which the robot itself executes the task.
SelfInexecTaskStates == {"self_inexec_wait_sync", "self_inexec"}

\* States in which some robot executes the task: T_ie of DPTSS (§4.4).
InExecTaskStates == SelfInexecTaskStates \cup {"others_inexec"}

\* States in which no robot works on the task any more.
SettledTaskStates == {"achieved", "unachievable"}

\* Local events: decisions and timers of the robot itself.
LocalTaskEvents == {
    "Select", "DirectExecute", "AuctionWon", "AuctionJoined", "AuctionDelegated",
    "AuctionFailed", "Preempted", "StartExec", "Synced", "Achieve", "FindUnachievable",
    "Timeout", "OwnerFailed", "MemberFailed", "Abandon", "TakeOver", "DepUnachievable"}

\* Message events: one per modelled message type; WARNING splits in two.
MessageTaskEvents == {
    "RecvAuction", "RecvBid", "RecvAwardLeader", "RecvAwardMember", "RecvConfirm",
    "RecvCancelAuction", "RecvExecuting", "RecvAchieved", "RecvCancelExec",
    "RecvUnachievable", "RecvWarningAchieved", "RecvWarningHeld", "RecvLeaderInfo",
    "RecvJoinRequest", "RecvJoinAccept", "RecvRelease", "RecvTerminateCoal",
    "RecvSynchronization", "RecvQueryLeader"}

TaskEvents == LocalTaskEvents \cup MessageTaskEvents

\* The task event a received message raises (WARNING: see Demircf.tla).
MsgTaskEvent == [
    AUCTION           |-> "RecvAuction",
    BID               |-> "RecvBid",
    AWARD_COAL_LEADER |-> "RecvAwardLeader",
    AWARD_COAL_MEMBER |-> "RecvAwardMember",
    CONFIRM           |-> "RecvConfirm",
    CANCEL_AUCTION    |-> "RecvCancelAuction",
    EXECUTING         |-> "RecvExecuting",
    ACHIEVED          |-> "RecvAchieved",
    CANCEL_EXEC       |-> "RecvCancelExec",
    UNACHIEVABLE      |-> "RecvUnachievable",
    LEADER_INFO       |-> "RecvLeaderInfo",
    JOIN_REQUEST      |-> "RecvJoinRequest",
    JOIN_ACCEPT       |-> "RecvJoinAccept",
    RELEASE           |-> "RecvRelease",
    TERMINATE_COAL    |-> "RecvTerminateCoal",
    SYNCHRONIZATION   |-> "RecvSynchronization",
    QUERY_LEADER      |-> "RecvQueryLeader"]

(***************************************************************************)
(* Guards, by name.  The runtime implements each; Demircf.tla defines them *)
(* (TaskGuardHolds).  Guards of rows that share (from, on) come from one   *)
(* group, whose members are mutually exclusive and cover every case.       *)
(***************************************************************************)
TaskGuardGroups == {
    {"Always"},
    {"CanBid", "CannotBid"},               \* capable and free of exclusive roles
    {"SenderCheaper", "SelfCheaper"},      \* cost of the sender vs own cost
    {"SelfKeeps", "SelfYields"},           \* own execution vs sender's auction
    {"SenderKeeps", "SenderYields"},       \* sender's execution vs own auction
    {"Teammate", "RivalCheaper", "RivalCostlier"},   \* an EXECUTING from someone
    {"HolderCheaper", "HolderCostlier"},   \* the holder named by a WARNING
    {"Free", "Busy"},                      \* no exclusive role on any task
    {"SingleRobot", "MultiRobot"},         \* reqno = 1 or > 1
    {"SenderIsOwner", "SenderNotOwner"},   \* sender is the believed holder
    {"FromLeader", "FromMember", "FromOutsider"},    \* sender's place in my coalition
    {"ShouldJoin", "ShouldNotJoin"},       \* cheaper than the costliest member
    {"JoinerCheaper", "JoinerNotCheaper"}} \* a join request worth accepting

TaskGuards == UNION TaskGuardGroups

\* How a row sets the believed holder (owner) of the task.
OwnerUpdates == {"keep", "none", "self", "sender", "arg", "leader"}

\* Bookkeeping effects a row may apply (defined in Demircf.tla).
TaskEffects == {"OpenAuction", "RecordBid", "CloseAuction", "AdoptTeam", "AdoptAward",
                "AdoptJoin", "RecordSync", "SwapMember", "ClearCoalition"}

TaskDefault == "ignore"

\* Timers a task state arms (Table 4.5 rows 2-3; the auction deadline of §4.6.1; the
\* coalition's synchronization period and its watch on its own members, §4.7).
\* On expiry the runtime raises the outcome of the auction (AuctionWon/Joined/Delegated/
\* Failed) for an AuctionDeadline, and "Timeout" for the others.  A HolderTimeout
\* restarts whenever the holder is heard about the task, a CoalitionTimeout whenever
\* every partner has been heard working on it (a member's partner is its leader); a
\* SyncTimeout runs once from entering the state.  CoalitionTimeout: multi-robot only.
TaskTimers == {
    [state |-> "self_auctioned", timer |-> "AuctionDeadline"],
    [state |-> "others_auctioned", timer |-> "HolderTimeout"],
    [state |-> "others_inexec", timer |-> "HolderTimeout"],
    [state |-> "self_inexec_wait_sync", timer |-> "SyncTimeout"],
    [state |-> "self_inexec", timer |-> "CoalitionTimeout"]}

R(f, e, g, t, o, em, d) ==
    [from |-> f, on |-> e, guard |-> g, to |-> t, owner |-> o, emit |-> em, do |-> d]

TaskTransitions == {
    \* ---- local decisions (DPTSS, §4.4; auctions, §4.6.1) ----
    R("available", "Select", "Always", "self_auctioned", "self", {<<"AUCTION", "all">>}, {"OpenAuction"}),
    R("uncertain", "Select", "Always", "self_auctioned", "self", {<<"AUCTION", "all">>}, {"OpenAuction"}),
    R("available", "DirectExecute", "Always", "self_inexec", "self", {<<"EXECUTING", "all">>}, {}),
    R("uncertain", "DirectExecute", "Always", "self_inexec", "self", {<<"EXECUTING", "all">>}, {}),
    R("self_auctioned", "AuctionWon", "Always", "awarded", "self",
      {<<"AWARD_COAL_MEMBER", "members">>}, {"CloseAuction", "AdoptTeam"}),
    R("self_auctioned", "AuctionJoined", "Always", "awarded", "leader",
      {<<"AWARD_COAL_LEADER", "leader">>, <<"AWARD_COAL_MEMBER", "members">>},
      {"CloseAuction", "AdoptTeam"}),
    R("self_auctioned", "AuctionDelegated", "Always", "others_auctioned", "leader",
      {<<"AWARD_COAL_LEADER", "leader">>, <<"AWARD_COAL_MEMBER", "members">>}, {"CloseAuction"}),
    R("self_auctioned", "AuctionFailed", "Always", "available", "none",
      {<<"CANCEL_AUCTION", "all">>}, {"CloseAuction"}),
    \* GRR (§7.2.3): an auction of another task with a greater reqno preempts this one.
    R("self_auctioned", "Preempted", "Always", "available", "none",
      {<<"CANCEL_AUCTION", "all">>}, {"CloseAuction"}),
    R("awarded", "StartExec", "SingleRobot", "self_inexec", "keep", {<<"EXECUTING", "all">>}, {}),
    R("awarded", "StartExec", "MultiRobot", "self_inexec_wait_sync", "keep",
      {<<"EXECUTING", "all">>, <<"SYNCHRONIZATION", "owner">>}, {}),
    R("self_inexec_wait_sync", "Synced", "Always", "self_inexec", "keep",
      {<<"SYNCHRONIZATION", "members">>, <<"LEADER_INFO", "all">>}, {}),
    R("self_inexec", "Achieve", "Always", "achieved", "none", {<<"ACHIEVED", "all">>}, {"ClearCoalition"}),
    R("self_inexec", "FindUnachievable", "Always", "unachievable", "none",
      {<<"UNACHIEVABLE", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    \* ---- a hard predecessor believed unachievable: the task can never start (issue 27,  ----
    \* ---- beyond the thesis); each robot concludes it from what it knows, sending nothing ----
    R("available", "DepUnachievable", "Always", "unachievable", "none", {}, {}),
    \* ---- giving a task up: a stalled motion (§5.5.3), or the Algorithm 5/6 response ----
    \* ---- to a cheaper announced task (§5.2.1): the others may take it over        ----
    R("awarded", "Abandon", "Always", "available", "none",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "Abandon", "Always", "available", "none",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("self_inexec", "Abandon", "Always", "available", "none",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    \* ---- task switching (§4.4): a cheaper robot takes over a task another executes; ----
    \* ---- the holder yields to its EXECUTING (RivalCheaper)                         ----
    R("others_inexec", "TakeOver", "Always", "self_inexec", "self", {<<"EXECUTING", "all">>}, {}),
    \* ---- timers (Table 4.5) ----
    R("others_auctioned", "Timeout", "Always", "uncertain", "none", {}, {}),
    R("others_inexec", "Timeout", "Always", "uncertain", "none", {}, {}),
    \* §4.7: a coalition not synchronized within its period, or that lost a partner while
    \* executing, is given up (leader and members alike): the others may form it again.
    R("self_inexec_wait_sync", "Timeout", "Always", "available", "none",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("self_inexec", "Timeout", "MultiRobot", "available", "none",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("others_auctioned", "OwnerFailed", "Always", "uncertain", "none", {}, {}),
    R("others_inexec", "OwnerFailed", "Always", "uncertain", "none", {}, {}),
    R("awarded", "OwnerFailed", "Always", "uncertain", "none", {<<"CANCEL_EXEC", "all">>}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "OwnerFailed", "Always", "uncertain", "none",
      {<<"CANCEL_EXEC", "all">>}, {"ClearCoalition"}),
    R("self_inexec", "OwnerFailed", "Always", "uncertain", "none", {<<"CANCEL_EXEC", "all">>}, {"ClearCoalition"}),
    R("awarded", "MemberFailed", "Always", "uncertain", "none",
      {<<"TERMINATE_COAL", "members">>, <<"CANCEL_EXEC", "all">>}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "MemberFailed", "Always", "uncertain", "none",
      {<<"TERMINATE_COAL", "members">>, <<"CANCEL_EXEC", "all">>}, {"ClearCoalition"}),
    R("self_inexec", "MemberFailed", "Always", "uncertain", "none",
      {<<"TERMINATE_COAL", "members">>, <<"CANCEL_EXEC", "all">>}, {"ClearCoalition"}),
    \* ---- AUCTION (CNP announce; Table 4.4 rows 3-4) ----
    R("available", "RecvAuction", "CanBid", "others_auctioned", "sender", {<<"BID", "sender">>}, {}),
    R("available", "RecvAuction", "CannotBid", "others_auctioned", "sender", {}, {}),
    R("uncertain", "RecvAuction", "CanBid", "others_auctioned", "sender", {<<"BID", "sender">>}, {}),
    R("uncertain", "RecvAuction", "CannotBid", "others_auctioned", "sender", {}, {}),
    R("others_auctioned", "RecvAuction", "CanBid", "others_auctioned", "sender", {<<"BID", "sender">>}, {}),
    R("others_auctioned", "RecvAuction", "CannotBid", "others_auctioned", "sender", {}, {}),
    \* An AUCTION is newer news than a believed execution: its sender believes the task free.
    R("others_inexec", "RecvAuction", "CanBid", "others_auctioned", "sender", {<<"BID", "sender">>}, {}),
    R("others_inexec", "RecvAuction", "CannotBid", "others_auctioned", "sender", {}, {}),
    R("self_auctioned", "RecvAuction", "SenderCheaper", "others_auctioned", "sender",
      {<<"CANCEL_AUCTION", "all">>, <<"BID", "sender">>}, {"CloseAuction"}),
    R("self_auctioned", "RecvAuction", "SelfCheaper", "self_auctioned", "keep", {<<"WARNING", "sender">>}, {}),
    R("awarded", "RecvAuction", "SelfKeeps", "awarded", "keep", {<<"WARNING", "sender">>}, {}),
    R("awarded", "RecvAuction", "SelfYields", "others_auctioned", "sender",
      {<<"CANCEL_EXEC", "all">>, <<"BID", "sender">>}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "RecvAuction", "Always", "self_inexec_wait_sync", "keep",
      {<<"WARNING", "sender">>}, {}),
    R("self_inexec", "RecvAuction", "SelfKeeps", "self_inexec", "keep", {<<"WARNING", "sender">>}, {}),
    R("self_inexec", "RecvAuction", "SelfYields", "others_auctioned", "sender",
      {<<"CANCEL_EXEC", "all">>, <<"BID", "sender">>}, {"ClearCoalition"}),
    R("achieved", "RecvAuction", "Always", "achieved", "keep", {<<"WARNING", "sender">>}, {}),
    R("unachievable", "RecvAuction", "Always", "unachievable", "keep", {<<"UNACHIEVABLE", "sender">>}, {}),
    \* ---- BID, CONFIRM, CANCEL_AUCTION ----
    R("self_auctioned", "RecvBid", "Always", "self_auctioned", "keep", {}, {"RecordBid"}),
    R("others_auctioned", "RecvConfirm", "SenderIsOwner", "others_inexec", "keep", {}, {}),
    R("others_auctioned", "RecvCancelAuction", "SenderIsOwner", "available", "none", {}, {}),
    \* ---- AWARD_COAL_LEADER / AWARD_COAL_MEMBER ----
    R("available", "RecvAwardLeader", "Free", "awarded", "self", {<<"CONFIRM", "sender">>}, {"AdoptAward"}),
    R("available", "RecvAwardLeader", "Busy", "available", "none", {<<"CANCEL_EXEC", "all">>}, {}),
    R("uncertain", "RecvAwardLeader", "Free", "awarded", "self", {<<"CONFIRM", "sender">>}, {"AdoptAward"}),
    R("uncertain", "RecvAwardLeader", "Busy", "available", "none", {<<"CANCEL_EXEC", "all">>}, {}),
    R("others_auctioned", "RecvAwardLeader", "Free", "awarded", "self", {<<"CONFIRM", "sender">>}, {"AdoptAward"}),
    R("others_auctioned", "RecvAwardLeader", "Busy", "available", "none", {<<"CANCEL_EXEC", "all">>}, {}),
    R("others_inexec", "RecvAwardLeader", "Free", "awarded", "self", {<<"CONFIRM", "sender">>}, {"AdoptAward"}),
    R("others_inexec", "RecvAwardLeader", "Busy", "others_inexec", "keep", {<<"CANCEL_EXEC", "all">>}, {}),
    \* Awarded in another auction of the task it is auctioning: it takes the award.
    \* Awarded a coalition role in another auction of the task it is auctioning itself:
    \* it takes the role, so that the coalition formed does not wait for it in vain.
    R("self_auctioned", "RecvAwardLeader", "MultiRobot", "awarded", "self",
      {<<"CONFIRM", "sender">>, <<"CANCEL_AUCTION", "all">>}, {"CloseAuction", "AdoptAward"}),
    R("achieved", "RecvAwardLeader", "Always", "achieved", "keep", {<<"WARNING", "sender">>}, {}),
    R("unachievable", "RecvAwardLeader", "Always", "unachievable", "keep", {<<"UNACHIEVABLE", "sender">>}, {}),
    R("available", "RecvAwardMember", "Free", "awarded", "arg", {<<"CONFIRM", "sender">>}, {"AdoptAward"}),
    R("available", "RecvAwardMember", "Busy", "available", "none", {<<"CANCEL_EXEC", "all">>}, {}),
    R("uncertain", "RecvAwardMember", "Free", "awarded", "arg", {<<"CONFIRM", "sender">>}, {"AdoptAward"}),
    R("uncertain", "RecvAwardMember", "Busy", "available", "none", {<<"CANCEL_EXEC", "all">>}, {}),
    R("others_auctioned", "RecvAwardMember", "Free", "awarded", "arg", {<<"CONFIRM", "sender">>}, {"AdoptAward"}),
    R("others_auctioned", "RecvAwardMember", "Busy", "available", "none", {<<"CANCEL_EXEC", "all">>}, {}),
    R("others_inexec", "RecvAwardMember", "Free", "awarded", "arg", {<<"CONFIRM", "sender">>}, {"AdoptAward"}),
    R("others_inexec", "RecvAwardMember", "Busy", "others_inexec", "keep", {<<"CANCEL_EXEC", "all">>}, {}),
    R("self_auctioned", "RecvAwardMember", "MultiRobot", "awarded", "arg",
      {<<"CONFIRM", "sender">>, <<"CANCEL_AUCTION", "all">>}, {"CloseAuction", "AdoptAward"}),
    R("achieved", "RecvAwardMember", "Always", "achieved", "keep", {<<"WARNING", "sender">>}, {}),
    R("unachievable", "RecvAwardMember", "Always", "unachievable", "keep", {<<"UNACHIEVABLE", "sender">>}, {}),
    \* ---- EXECUTING (Table 4.4 rows 3-4, Table 4.6 row 3) ----
    R("available", "RecvExecuting", "Always", "others_inexec", "sender", {}, {}),
    R("uncertain", "RecvExecuting", "Always", "others_inexec", "sender", {}, {}),
    R("others_auctioned", "RecvExecuting", "Always", "others_inexec", "sender", {}, {}),
    R("self_auctioned", "RecvExecuting", "SenderKeeps", "others_inexec", "sender",
      {<<"CANCEL_AUCTION", "all">>}, {"CloseAuction"}),
    R("self_auctioned", "RecvExecuting", "SenderYields", "self_auctioned", "keep", {<<"WARNING", "sender">>}, {}),
    R("awarded", "RecvExecuting", "Teammate", "awarded", "keep", {}, {}),
    R("awarded", "RecvExecuting", "RivalCheaper", "others_inexec", "sender",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("awarded", "RecvExecuting", "RivalCostlier", "awarded", "keep", {<<"WARNING", "sender">>}, {}),
    R("self_inexec_wait_sync", "RecvExecuting", "Teammate", "self_inexec_wait_sync", "keep", {}, {}),
    R("self_inexec_wait_sync", "RecvExecuting", "RivalCheaper", "others_inexec", "sender",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "RecvExecuting", "RivalCostlier", "self_inexec_wait_sync", "keep",
      {<<"WARNING", "sender">>}, {}),
    R("self_inexec", "RecvExecuting", "Teammate", "self_inexec", "keep", {}, {}),
    R("self_inexec", "RecvExecuting", "RivalCheaper", "others_inexec", "sender",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("self_inexec", "RecvExecuting", "RivalCostlier", "self_inexec", "keep", {<<"WARNING", "sender">>}, {}),
    R("achieved", "RecvExecuting", "Always", "achieved", "keep", {<<"WARNING", "sender">>}, {}),
    R("unachievable", "RecvExecuting", "Always", "unachievable", "keep", {<<"UNACHIEVABLE", "sender">>}, {}),
    \* ---- ACHIEVED, and a WARNING that the task is achieved (Table 4.6 row 2) ----
    R("available", "RecvAchieved", "Always", "achieved", "none", {}, {}),
    R("uncertain", "RecvAchieved", "Always", "achieved", "none", {}, {}),
    R("others_auctioned", "RecvAchieved", "Always", "achieved", "none", {}, {}),
    R("others_inexec", "RecvAchieved", "Always", "achieved", "none", {}, {}),
    R("unachievable", "RecvAchieved", "Always", "achieved", "none", {}, {}),
    R("self_auctioned", "RecvAchieved", "Always", "achieved", "none", {<<"CANCEL_AUCTION", "all">>}, {"CloseAuction"}),
    R("awarded", "RecvAchieved", "Always", "achieved", "none", {}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "RecvAchieved", "Always", "achieved", "none", {}, {"ClearCoalition"}),
    R("self_inexec", "RecvAchieved", "Always", "achieved", "none", {}, {"ClearCoalition"}),
    R("available", "RecvWarningAchieved", "Always", "achieved", "none", {}, {}),
    R("uncertain", "RecvWarningAchieved", "Always", "achieved", "none", {}, {}),
    R("others_auctioned", "RecvWarningAchieved", "Always", "achieved", "none", {}, {}),
    R("others_inexec", "RecvWarningAchieved", "Always", "achieved", "none", {}, {}),
    R("unachievable", "RecvWarningAchieved", "Always", "achieved", "none", {}, {}),
    R("self_auctioned", "RecvWarningAchieved", "Always", "achieved", "none",
      {<<"CANCEL_AUCTION", "all">>}, {"CloseAuction"}),
    R("awarded", "RecvWarningAchieved", "Always", "achieved", "none", {}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "RecvWarningAchieved", "Always", "achieved", "none", {}, {"ClearCoalition"}),
    R("self_inexec", "RecvWarningAchieved", "Always", "achieved", "none", {}, {"ClearCoalition"}),
    \* ---- a WARNING that a cheaper robot holds the task (Table 4.4 row 4) ----
    R("self_auctioned", "RecvWarningHeld", "Always", "others_inexec", "arg",
      {<<"CANCEL_AUCTION", "all">>}, {"CloseAuction"}),
    R("awarded", "RecvWarningHeld", "HolderCheaper", "others_inexec", "arg",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "RecvWarningHeld", "HolderCheaper", "others_inexec", "arg",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("self_inexec", "RecvWarningHeld", "HolderCheaper", "others_inexec", "arg",
      {<<"CANCEL_EXEC", "all">>, <<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    \* ---- CANCEL_EXEC (Table 4.4 rows 5-6) ----
    R("others_inexec", "RecvCancelExec", "SenderIsOwner", "available", "none", {}, {}),
    R("others_auctioned", "RecvCancelExec", "SenderIsOwner", "available", "none", {}, {}),
    R("awarded", "RecvCancelExec", "FromLeader", "available", "none", {}, {"ClearCoalition"}),
    R("awarded", "RecvCancelExec", "FromMember", "available", "none",
      {<<"TERMINATE_COAL", "members">>, <<"CANCEL_EXEC", "all">>}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "RecvCancelExec", "FromLeader", "available", "none", {}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "RecvCancelExec", "FromMember", "available", "none",
      {<<"TERMINATE_COAL", "members">>, <<"CANCEL_EXEC", "all">>}, {"ClearCoalition"}),
    R("self_inexec", "RecvCancelExec", "FromLeader", "available", "none", {}, {"ClearCoalition"}),
    R("self_inexec", "RecvCancelExec", "FromMember", "available", "none",
      {<<"TERMINATE_COAL", "members">>, <<"CANCEL_EXEC", "all">>}, {"ClearCoalition"}),
    \* ---- UNACHIEVABLE ----
    R("available", "RecvUnachievable", "Always", "unachievable", "none", {}, {}),
    R("uncertain", "RecvUnachievable", "Always", "unachievable", "none", {}, {}),
    R("others_auctioned", "RecvUnachievable", "Always", "unachievable", "none", {}, {}),
    R("others_inexec", "RecvUnachievable", "Always", "unachievable", "none", {}, {}),
    R("self_auctioned", "RecvUnachievable", "Always", "unachievable", "none",
      {<<"CANCEL_AUCTION", "all">>}, {"CloseAuction"}),
    R("awarded", "RecvUnachievable", "Always", "unachievable", "none",
      {<<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "RecvUnachievable", "Always", "unachievable", "none",
      {<<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    R("self_inexec", "RecvUnachievable", "Always", "unachievable", "none",
      {<<"TERMINATE_COAL", "members">>}, {"ClearCoalition"}),
    \* ---- coalition synchronization (§4.6.3, §4.7) ----
    R("self_inexec_wait_sync", "RecvSynchronization", "FromLeader", "self_inexec", "keep", {}, {}),
    R("self_inexec_wait_sync", "RecvSynchronization", "FromMember", "self_inexec_wait_sync", "keep",
      {}, {"RecordSync"}),
    R("self_inexec", "RecvSynchronization", "FromMember", "self_inexec", "keep",
      {<<"SYNCHRONIZATION", "sender">>}, {"RecordSync"}),
    R("self_inexec_wait_sync", "RecvQueryLeader", "FromMember", "self_inexec_wait_sync", "keep",
      {}, {"RecordSync"}),
    R("self_inexec", "RecvQueryLeader", "FromMember", "self_inexec", "keep",
      {<<"SYNCHRONIZATION", "sender">>, <<"LEADER_INFO", "sender">>}, {"RecordSync"}),
    R("achieved", "RecvQueryLeader", "Always", "achieved", "keep", {<<"WARNING", "sender">>}, {}),
    \* ---- coalition maintenance: join, release, terminate (§4.7) ----
    R("available", "RecvLeaderInfo", "ShouldJoin", "others_inexec", "sender", {<<"JOIN_REQUEST", "sender">>}, {}),
    R("available", "RecvLeaderInfo", "ShouldNotJoin", "others_inexec", "sender", {}, {}),
    R("uncertain", "RecvLeaderInfo", "ShouldJoin", "others_inexec", "sender", {<<"JOIN_REQUEST", "sender">>}, {}),
    R("uncertain", "RecvLeaderInfo", "ShouldNotJoin", "others_inexec", "sender", {}, {}),
    R("others_inexec", "RecvLeaderInfo", "ShouldJoin", "others_inexec", "keep", {<<"JOIN_REQUEST", "sender">>}, {}),
    R("achieved", "RecvLeaderInfo", "Always", "achieved", "keep", {<<"WARNING", "sender">>}, {}),
    \* A swap changes the coalition: the leader waits for the joiner's synchronization again.
    R("self_inexec", "RecvJoinRequest", "JoinerCheaper", "self_inexec_wait_sync", "keep",
      {<<"JOIN_ACCEPT", "sender">>, <<"RELEASE", "costliest">>}, {"SwapMember"}),
    R("achieved", "RecvJoinRequest", "Always", "achieved", "keep", {<<"WARNING", "sender">>}, {}),
    R("available", "RecvJoinAccept", "Free", "awarded", "sender", {}, {"AdoptJoin"}),
    R("uncertain", "RecvJoinAccept", "Free", "awarded", "sender", {}, {"AdoptJoin"}),
    R("others_inexec", "RecvJoinAccept", "Free", "awarded", "sender", {}, {"AdoptJoin"}),
    R("others_inexec", "RecvJoinAccept", "Busy", "others_inexec", "keep", {<<"CANCEL_EXEC", "sender">>}, {}),
    R("awarded", "RecvRelease", "SenderIsOwner", "others_inexec", "keep", {}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "RecvRelease", "SenderIsOwner", "others_inexec", "keep", {}, {"ClearCoalition"}),
    R("self_inexec", "RecvRelease", "SenderIsOwner", "others_inexec", "keep", {}, {"ClearCoalition"}),
    R("awarded", "RecvTerminateCoal", "SenderIsOwner", "available", "none", {}, {"ClearCoalition"}),
    R("self_inexec_wait_sync", "RecvTerminateCoal", "SenderIsOwner", "available", "none", {}, {"ClearCoalition"}),
    R("self_inexec", "RecvTerminateCoal", "SenderIsOwner", "available", "none", {}, {"ClearCoalition"})}
=============================================================================
