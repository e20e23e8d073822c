------------------------------ MODULE Demircf ------------------------------
(***************************************************************************)
(* DEMiR-CF's cooperation protocol (Sariel 2007, ch. 4): robots that pick  *)
(* tasks of a mission DAG, announce them by single-item Contract-Net       *)
(* auctions, form coalitions for multi-robot tasks and keep their beliefs  *)
(* consistent with the Plan B precautions, over a lossy radio, while       *)
(* robots crash.                                                           *)
(*                                                                         *)
(* Modelled: the task-model FSM (DemircfTaskFSM) and robot-model FSM       *)
(* (DemircfRobotFSM) of every robot, stepped only through their tables;    *)
(* roles (DemircfRoles); the belief-changing messages of Table 4.3         *)
(* (DemircfMessages); a network of lossy FIFO links, one per ordered pair  *)
(* of robots, that may drop any copy or deliver a link's head twice;       *)
(* crash failures;                                                         *)
(* timeouts that may fire early (false suspicions); the precautions of     *)
(* Tables 4.4-4.6 and the periodic re-broadcast of achieved tasks.         *)
(*                                                                         *)
(* Left out, on purpose:                                                   *)
(*  - time and geometry.  Timers fire nondeterministically; costs are a    *)
(*    fixed table of distinct constants (Cost), so every cost comparison   *)
(*    the protocol makes is decided, as it is at any instant of a run.     *)
(*  - an auction deadline shorter than a message round trip: a robot       *)
(*    closes its auction only once no copy of its AUCTION, and no BID to   *)
(*    it, is still in flight (lost copies are gone).                       *)
(*  - copies to or from a crashed robot.  A crashed robot receives        *)
(*    nothing, so the network drops a copy to it when it is sent (Carried) *)
(*    and empties its links both ways when it crashes (RobotCrash).        *)
(*  - the order of the copies one step sends on one link: they form one    *)
(*    bundle, taken in any order, behind every earlier copy on the link    *)
(*    and ahead of every later one (spec/README.md, "FIFO links").         *)
(*  - periodic messages that change nobody's belief: re-broadcasts of      *)
(*    ACHIEVED and EXECUTING heartbeats are sent to robots whose belief    *)
(*    they would change.  The others are stutter steps for task beliefs.   *)
(*    How robots know whose belief an ACHIEVED would change is the frugal  *)
(*    bucket brigade of DemircfBrigade.tla, checked on its own: it         *)
(*    delivers this service (spec/README.md, "The bucket brigade").        *)
(*  - soft dependencies order the rough schedule (DPTSS priority) but do   *)
(*    not gate any protocol step, so SoftDeps appears only in an ASSUME.   *)
(*  - DPTSS's choice among eligible tasks: any eligible task may be picked.*)
(* Fault budgets (MaxLosses, MaxDuplicates, MaxCrashes, MaxFalseSuspicions *)
(* and MaxEarlyTimeouts) bound the faults in a run; after they are spent   *)
(* the network is reliable and timeouts fire only on stale beliefs.        *)
(* Liveness is claimed under that assumption and the fairness of Fairness. *)
(*                                                                         *)
(* The module reads top-down: constants and what they must satisfy, the    *)
(* sets derived from them, the variables, Init, the actions, Next and      *)
(* Fairness.  What is claimed of it (invariants, action properties and     *)
(* liveness) is in DemircfProperties; the models are in MCDemircf.         *)
(***************************************************************************)
EXTENDS Naturals, FiniteSets, Sequences, DemircfMessages, DemircfTaskFSM, DemircfRobotFSM, DemircfRoles

CONSTANTS
    Robots,             \* robot ids
    Tasks,              \* task ids
    Capabilities,       \* capability names
    RobotCaps,          \* [Robots -> SUBSET Capabilities]
    ReqCap,             \* [Tasks -> SUBSET Capabilities], task septuple field reqcap
    ReqNo,              \* [Tasks -> Nat \ {0}], robots needed at once
    HardDeps,           \* [Tasks -> SUBSET Tasks]: H entries of deplist
    SoftDeps,           \* [Tasks -> SUBSET Tasks]: S entries of deplist
    Cost,               \* [Robots -> [Tasks -> Nat]], distinct per task
    Untraversable,      \* tasks that are in truth not achievable (§5.5.3)
    NoRobot,            \* a value that is not a robot
    MaxCrashes, MaxLosses, MaxDuplicates, MaxFalseSuspicions, MaxEarlyTimeouts,
    MaxAbandons,        \* how often robots may give a task up in a run (RobotAbandonTask)
    MaxTakeovers        \* how often robots may take a task over in a run (RobotTakeOverTask)

\* The radio's reach (issue 27): the pairs of robots that hear each other directly at the
\* start, and how often a link may go down or come up in a run (NetworkChangeLink).  By
\* default every pair hears every other, for good; a model with limited range overrides
\* both in its cfg (`InRange <- ...`), as definitions, so the other models name neither.
InRange == {{r, q} : r, q \in Robots}
MaxLinkChanges == 0
\* Every pair of robots is in range at the start.  Every model of full range keeps its
\* links for good (MaxLinkChanges 0), so that where a robot is changes no hearing
\* (NearAfter) and every live robot is joined to every other (DemircfProperties).  Only
\* the trace spec, which checks no property, lets the links of a full start change
\* (TraceDemircf): a trace brings a link up before any copy it delivers crosses it, so
\* it never needs `near`.  A constant, which TLC evaluates once.
FullRange == InRange = {{r, q} : r, q \in Robots}

-----------------------------------------------------------------------------
(* What the constants and the tables of DemircfTaskFSM and DemircfRobotFSM must be *)

ASSUME RobotsAssumption == Robots # {} /\ NoRobot \notin Robots
ASSUME CapsAssumption ==
    /\ RobotCaps \in [Robots -> SUBSET Capabilities]
    /\ ReqCap \in [Tasks -> SUBSET Capabilities]
ASSUME ReqNoAssumption == ReqNo \in [Tasks -> 1..Cardinality(Robots)]
ASSUME DepsAssumption ==
    /\ HardDeps \in [Tasks -> SUBSET Tasks] /\ SoftDeps \in [Tasks -> SUBSET Tasks]
    /\ \A t \in Tasks : t \notin HardDeps[t] \cup SoftDeps[t]
ASSUME CostAssumption ==
    /\ Cost \in [Robots -> [Tasks -> Nat]]
    /\ \A t \in Tasks : \A r, q \in Robots : r # q => Cost[r][t] # Cost[q][t]
ASSUME UntraversableAssumption == Untraversable \subseteq Tasks
ASSUME InRangeAssumption == InRange \subseteq SUBSET Robots
ASSUME BudgetAssumption ==
    {MaxCrashes, MaxLosses, MaxDuplicates, MaxFalseSuspicions, MaxEarlyTimeouts, MaxAbandons,
     MaxTakeovers, MaxLinkChanges} \subseteq Nat

\* The task table is well formed: rows sharing (from, on) use exclusive guards of one group.
ASSUME TaskTableAssumption ==
    /\ \A x \in TaskTransitions :
         /\ {x.from, x.to} \subseteq TaskStates /\ x.on \in TaskEvents
         /\ x.guard \in TaskGuards /\ x.owner \in OwnerUpdates /\ x.do \subseteq TaskEffects
         /\ \A p \in x.emit : p[1] \in ModelledMsgTypes /\ p[2] \in Recipients
    /\ \A x, y \in TaskTransitions :
         (x # y /\ x.from = y.from /\ x.on = y.on) =>
            \E G \in TaskGuardGroups : {x.guard, y.guard} \subseteq G /\ x.guard # y.guard /\ G # {"Always"}
\* RobotTimeoutTask and RobotCloseAuction fire exactly in the states whose timers say so.
TimerStates(tm) == {x.state : x \in {y \in TaskTimers : y.timer = tm}}
ASSUME TimerAssumption ==
    /\ TimerStates("HolderTimeout") = {"others_auctioned", "others_inexec"}
    /\ TimerStates("SyncTimeout") = {"self_inexec_wait_sync"}
    /\ TimerStates("CoalitionTimeout") = {"self_inexec"}
    /\ TimerStates("AuctionDeadline") = {"self_auctioned"}
ASSUME RobotTableAssumption ==
    \A x, y \in RobotTransitions :
        /\ {x.from, x.to} \subseteq RobotStates /\ x.on \in RobotEvents
        /\ (x.from = y.from /\ x.on = y.on) => x = y

-----------------------------------------------------------------------------
(* Sets and operators derived from the constants *)

\* The states of each timer, named once: TLC evaluates a constant definition without
\* arguments once, but an operator with arguments at every use.
HolderTimerStates == TimerStates("HolderTimeout")
SyncTimerStates == TimerStates("SyncTimeout")
CoalitionTimerStates == TimerStates("CoalitionTimeout")

\* The tables indexed by state, then event: constant-level, so TLC evaluates them once.
\* Nested rather than keyed by <<state, event>>: TLC looked the tuple-keyed tables up so
\* slowly that they took half of every model's time (model a1: 28 s, nested 14 s).
TaskIndex == [s \in TaskStates |-> [e \in TaskEvents |->
                {x \in TaskTransitions : x.from = s /\ x.on = e}]]
RobotIndex == [s \in RobotStates |-> [e \in RobotEvents |->
                 LET rows == {x \in RobotTransitions : x.from = s /\ x.on = e}
                 IN IF rows = {} THEN s ELSE (CHOOSE x \in rows : TRUE).to]]

Messages == [type : ModelledMsgTypes, src : Robots, dst : Robots, task : Tasks, arg : SUBSET Robots]

\* The types of the copies that can be in flight about t: a single-robot task forms no
\* coalition (CopiesOfTheirTaskTypes checks it in every model), so delivery fairness for
\* the coalition types of such a task would only ever be satisfied trivially.
CoalitionMsgTypes ==
    {"AWARD_COAL_MEMBER", "SYNCHRONIZATION", "QUERY_LEADER", "LEADER_INFO",
     "JOIN_REQUEST", "JOIN_ACCEPT", "TERMINATE_COAL", "RELEASE"}
TypesAbout(t) == IF ReqNo[t] = 1 THEN ModelledMsgTypes \ CoalitionMsgTypes ELSE ModelledMsgTypes

Others(r) == Robots \ {r}
Capable(r, t) == ReqCap[t] \subseteq RobotCaps[r]
Msg(ty, s, d, t, a) == [type |-> ty, src |-> s, dst |-> d, task |-> t, arg |-> a]
NoMsg(r, t) == Msg("NONE", r, r, t, {})
Cheapest(S, t) == CHOOSE x \in S : \A y \in S : Cost[x][t] <= Cost[y][t]
Costliest(S, t) == CHOOSE x \in S : \A y \in S : Cost[x][t] >= Cost[y][t]
Holder(m) == CHOOSE x \in m.arg : TRUE

-----------------------------------------------------------------------------
(* State *)

VARIABLES
    \* the world, and who achieved each task (what JointAchievement reads)
    alive,       \* [Robots -> BOOLEAN], FALSE once crashed
    done,        \* [Tasks -> BOOLEAN], the task is really achieved
    achievers,   \* [Tasks -> SUBSET Robots], who executed it when it was achieved
    \* each robot's beliefs: its task-model and robot-model FSMs
    tstate,      \* [Robots -> [Tasks -> TaskStates]], task-model FSMs
    owner,       \* [Robots -> [Tasks -> Robots \cup {NoRobot}]], believed holder
    rstate,      \* [Robots -> [Robots -> RobotStates]], robot-model FSMs
    \* each robot's own bookkeeping
    bids,        \* [Robots -> SUBSET Robots], bidders of the robot's open auction
    coal,        \* [Robots -> SUBSET Robots], the robot's coalition (itself included)
    synced,      \* [Robots -> SUBSET Robots], partners it heard SYNCHRONIZATION from
    \* the network: a lossy FIFO link per ordered pair of robots
    net,         \* [Robots -> [Robots -> Seq(SUBSET Messages)]]: net[s][d], the copies in
                 \* flight from s to d as one bundle per sending step, oldest first
    links,       \* SUBSET SUBSET Robots: the pairs in range of each other now (InRange)
    \* where a robot went to meet its partners (Plan B beyond the thesis: RobotCloseAuction)
    near,        \* [Robots -> SUBSET Tasks]: {t} at t's location, else {}
    \* the fault budgets spent in the run
    faults       \* [crashes, losses, dups, suspicions, early, abandons, takeovers, relinks]

worldVars == <<alive, done, achievers, links>>
beliefVars == <<tstate, owner, rstate>>
ownVars == <<bids, coal, synced, near>>
vars == <<alive, done, achievers, tstate, owner, rstate, bids, coal, synced, net, links, near, faults>>

TypeOK ==
    /\ alive \in [Robots -> BOOLEAN]
    /\ done \in [Tasks -> BOOLEAN]
    /\ achievers \in [Tasks -> SUBSET Robots]
    /\ tstate \in [Robots -> [Tasks -> TaskStates]]
    /\ owner \in [Robots -> [Tasks -> Robots \cup {NoRobot}]]
    /\ rstate \in [Robots -> [Robots -> RobotStates]]
    /\ bids \in [Robots -> SUBSET Robots]
    /\ coal \in [Robots -> SUBSET Robots]
    /\ synced \in [Robots -> SUBSET Robots]
    /\ net \in [Robots -> [Robots -> Seq(SUBSET Messages \ {{}})]]
    /\ links \subseteq SUBSET Robots
    /\ near \in [Robots -> SUBSET Tasks] /\ \A r \in Robots : Cardinality(near[r]) <= 1
    /\ faults \in [crashes : 0..MaxCrashes, losses : 0..MaxLosses, dups : 0..MaxDuplicates,
                   suspicions : 0..MaxFalseSuspicions, early : 0..MaxEarlyTimeouts,
                   abandons : 0..MaxAbandons, takeovers : 0..MaxTakeovers,
                   relinks : 0..MaxLinkChanges]

\* The initial state, given the robots' models of one another (rs): Init starts with
\* none believed failed; a trace starts with the robots an agent did not know when it
\* started (late ones) believed failed by it (TraceDemircf `InitialModels`).
InitWith(rs) ==
    /\ alive = [r \in Robots |-> TRUE]
    /\ done = [t \in Tasks |-> FALSE]
    /\ achievers = [t \in Tasks |-> {}]
    /\ tstate = [r \in Robots |-> [t \in Tasks |-> InitialTaskState]]
    /\ owner = [r \in Robots |-> [t \in Tasks |-> NoRobot]]
    /\ rstate = rs
    /\ bids = [r \in Robots |-> {}]
    /\ coal = [r \in Robots |-> {}]
    /\ synced = [r \in Robots |-> {}]
    /\ net = [s \in Robots |-> [d \in Robots |-> <<>>]]
    /\ links = InRange
    /\ near = [r \in Robots |-> {}]
    /\ faults = [crashes |-> 0, losses |-> 0, dups |-> 0, suspicions |-> 0, early |-> 0, abandons |-> 0,
                takeovers |-> 0, relinks |-> 0]

Init == InitWith([r \in Robots |-> [q \in Robots |-> InitialRobotState]])

-----------------------------------------------------------------------------
(* What a robot's state says *)

Free(r) == \A t \in Tasks : tstate[r][t] \notin ExclusiveTaskStates
DepsBelievedAchieved(r, t) == \A h \in HardDeps[t] : tstate[r][h] = "achieved"
Partners(r) == coal[r] \ {r}

\* r and q hear each other: in range, or both where they went to meet (the same task).
Hears(r, q) == {r, q} \in links \/ near[r] \cap near[q] # {}

\* The bids of r's auction from robots r does not believe failed (its own included): a
\* bidder suspected after it bid must not be awarded, for nothing would ever again tell
\* the leader that its coalition waits on a failed robot (found by the runtime fuzzer).
LiveBids(r) == {x \in bids[r] : x = r \/ rstate[r][x] # "failed"}

\* s works on t with r: a member of r's coalition, or (its EXECUTING names the holder it
\* works for) a fellow member under r's own leader.  A member does not know its fellow
\* members, so without the second case a coalition of three broke itself up.
Teammate(r, t, s, m) ==
    \/ s \in coal[r]
    \/ m.type = "EXECUTING" /\ m.arg # {} /\ owner[r][t] # NoRobot /\ Holder(m) = owner[r][t]

\* The holder a WARNING names is not r's own coalition: a stale WARNING from r's leader,
\* sent while both auctioned, must not break the coalition they have formed since.
HolderRival(r, t, m) == Holder(m) \notin coal[r] \cup {owner[r][t]}

\* The reqno cheapest live bidders of r's auction and their leader (§4.6.1).
Team(r, t) ==
    CHOOSE S \in SUBSET LiveBids(r) :
        /\ Cardinality(S) = ReqNo[t]
        /\ \A x \in S, y \in LiveBids(r) \ S : Cost[x][t] < Cost[y][t]
AuctionLeader(r, t) == Cheapest(Team(r, t), t)

\* r believes no other capable robot is alive: a one-step, direct execution (§6.4).
SoleCandidate(r, t) == \A q \in Others(r) : Capable(q, t) => rstate[r][q] = "failed"

-----------------------------------------------------------------------------
(* The guards of DemircfTaskFSM, for robot r, task t, sender s, message m. *)

TaskGuardHolds(g, r, t, s, m) ==
    CASE g = "Always"           -> TRUE
      [] g = "CanBid"           -> Capable(r, t) /\ Free(r)
      [] g = "CannotBid"        -> ~(Capable(r, t) /\ Free(r))
      [] g = "SenderCheaper"    -> Cost[s][t] < Cost[r][t]
      [] g = "SelfCheaper"      -> Cost[r][t] < Cost[s][t]
      [] g = "SelfKeeps"        -> ReqNo[t] > 1 \/ Cost[r][t] < Cost[s][t]
      [] g = "SelfYields"       -> ~(ReqNo[t] > 1 \/ Cost[r][t] < Cost[s][t])
      [] g = "SenderKeeps"      -> ReqNo[t] > 1 \/ Cost[s][t] < Cost[r][t]
      [] g = "SenderYields"     -> ~(ReqNo[t] > 1 \/ Cost[s][t] < Cost[r][t])
      [] g = "Teammate"         -> Teammate(r, t, s, m)
      [] g = "RivalCheaper"     -> ~Teammate(r, t, s, m) /\ Cost[s][t] < Cost[r][t]
      [] g = "RivalCostlier"    -> ~Teammate(r, t, s, m) /\ Cost[r][t] < Cost[s][t]
      [] g = "HolderCheaper"    -> HolderRival(r, t, m) /\ Cost[Holder(m)][t] < Cost[r][t]
      [] g = "HolderCostlier"   -> ~(HolderRival(r, t, m) /\ Cost[Holder(m)][t] < Cost[r][t])
      [] g = "Free"             -> Free(r)
      [] g = "Busy"             -> ~Free(r)
      [] g = "SingleRobot"      -> ReqNo[t] = 1
      [] g = "MultiRobot"       -> ReqNo[t] > 1
      [] g = "SenderIsOwner"    -> s = owner[r][t]
      [] g = "SenderNotOwner"   -> s # owner[r][t]
      [] g = "FromLeader"       -> s = owner[r][t] /\ s # r
      [] g = "FromMember"       -> owner[r][t] = r /\ s \in Partners(r)
      [] g = "FromOutsider"     -> ~(s = owner[r][t] /\ s # r) /\ ~(owner[r][t] = r /\ s \in Partners(r))
      [] g = "ShouldJoin"       -> ReqNo[t] > 1 /\ Capable(r, t) /\ Free(r) /\ m.arg # {}
                                   /\ Cost[r][t] < Cost[Holder(m)][t]
      [] g = "ShouldNotJoin"    -> ~(ReqNo[t] > 1 /\ Capable(r, t) /\ Free(r) /\ m.arg # {}
                                     /\ Cost[r][t] < Cost[Holder(m)][t])
      [] g = "JoinerCheaper"    -> owner[r][t] = r /\ ReqNo[t] > 1 /\ s \notin coal[r] /\ Partners(r) # {}
                                   /\ Cost[s][t] < Cost[Costliest(Partners(r), t)][t]
      [] g = "JoinerNotCheaper" -> ~(owner[r][t] = r /\ ReqNo[t] > 1 /\ s \notin coal[r] /\ Partners(r) # {}
                                     /\ Cost[s][t] < Cost[Costliest(Partners(r), t)][t])

\* Closing an auction addresses the team it chose; otherwise "members" is my coalition.
Closing(e) == e \in {"AuctionWon", "AuctionJoined", "AuctionDelegated"}

RecipientsOf(to, e, r, t, s) ==
    CASE to = "all"       -> Others(r)
      [] to = "sender"    -> {s} \ {r}
      [] to = "owner"     -> {owner[r][t]} \ {r, NoRobot}
      [] to = "leader"    -> {AuctionLeader(r, t)} \ {r}
      [] to = "members"   -> IF Closing(e) THEN Team(r, t) \ {AuctionLeader(r, t), r}
                             ELSE IF owner[r][t] = r THEN Partners(r) ELSE {}
      [] to = "costliest" -> IF Partners(r) = {} THEN {} ELSE {Costliest(Partners(r), t)}

\* The `arg` of a copy of type ty that r emits about t (MsgArgMeaning), in a step that
\* leaves o the holder of t: an EXECUTING names the holder r executes for from then on
\* (a robot that takes a task over names itself, not the holder it takes it from).
ArgOf(ty, r, t, o) ==
    CASE ty = "AWARD_COAL_LEADER" -> Team(r, t)
      [] ty = "AWARD_COAL_MEMBER" -> {AuctionLeader(r, t)}
      [] ty = "WARNING"           -> IF tstate[r][t] = "achieved" THEN {} ELSE {owner[r][t]} \ {NoRobot}
      [] ty = "LEADER_INFO"       -> IF Partners(r) = {} THEN {} ELSE {Costliest(Partners(r), t)}
      [] ty = "EXECUTING"         -> IF o = NoRobot THEN {r} ELSE {o}
      [] ty = "ACHIEVED"          -> {r}
      [] OTHER                    -> {}

NewOwner(o, r, t, s, m) ==
    CASE o = "keep"   -> owner[r][t]
      [] o = "none"   -> NoRobot
      [] o = "self"   -> r
      [] o = "sender" -> s
      [] o = "arg"    -> Holder(m)
      [] o = "leader" -> AuctionLeader(r, t)

NewBids(d, r, s) ==
    IF "OpenAuction" \in d THEN {r}
    ELSE IF "CloseAuction" \in d THEN {}
    ELSE IF "RecordBid" \in d THEN bids[r] \cup {s}
    ELSE bids[r]

NewCoal(d, r, t, s, m) ==
    IF "AdoptTeam" \in d THEN Team(r, t)
    ELSE IF "AdoptAward" \in d THEN m.arg \cup {r}
    ELSE IF "AdoptJoin" \in d THEN {s, r}
    ELSE IF "SwapMember" \in d THEN (coal[r] \ {Costliest(Partners(r), t)}) \cup {s}
    ELSE IF "ClearCoalition" \in d THEN {}
    ELSE coal[r]

NewSynced(d, r, t, s) ==
    IF d \cap {"AdoptTeam", "AdoptAward", "AdoptJoin", "ClearCoalition"} # {} THEN {}
    ELSE IF "SwapMember" \in d THEN synced[r] \ {Costliest(Partners(r), t)}
    ELSE IF "RecordSync" \in d THEN synced[r] \cup {s}
    ELSE synced[r]

\* The rows of r's task-model FSM for t that event e may take: those whose guard holds.
\* Guards of one (state, event) key are exclusive (TaskTableAssumption): at most one.
MatchingRows(r, t, e, s, m) ==
    IF e \notin TaskEvents THEN {}
    ELSE {x \in TaskIndex[tstate[r][t]][e] : TaskGuardHolds(x.guard, r, t, s, m)}

\* The copies of out that the network carries: none to a crashed robot, which would
\* never receive it, and none out of range (spec/README.md, "Modelling abstractions").
Carried(out) == {m \in out : alive[m.dst] /\ Hears(m.src, m.dst)}

(* The network: net[s][d] is the link from s to d, a sequence of bundles. *)

\* Every copy in flight, on any link.
InFlight == UNION {UNION {net[s][d][i] : i \in DOMAIN net[s][d]} : s, d \in Robots}

\* The copies d may receive now: those of the head bundle of each link into d.
Heads(d) == UNION {net[s][d][1] : s \in {x \in Robots : net[x][d] # <<>>}}

\* A link with the bundle B of one step's copies behind the copies already on it.
Enqueue(link, B) == Append(link, B)

\* The network after a step sends out (a set of copies, Carried): each link gets the
\* bundle of the copies it carries, if any.
Post(n, out) ==
    IF out = {} THEN n
    ELSE [s \in Robots |-> [d \in Robots |->
            LET B == {m \in out : m.src = s /\ m.dst = d} IN
            IF B = {} THEN n[s][d] ELSE Enqueue(n[s][d], B)]]

\* The link without the copy m of its i-th bundle (an empty bundle goes).
Without(link, i, m) ==
    IF link[i] = {m} THEN SubSeq(link, 1, i - 1) \o SubSeq(link, i + 1, Len(link))
    ELSE [link EXCEPT ![i] = @ \ {m}]

\* The copies on the link from s to d, counted (a copy sent twice counts twice).
LinkSize(n, s, d) == LET l == n[s][d] IN
    IF l = <<>> THEN 0 ELSE LET Sum[i \in DOMAIN l] == Cardinality(l[i]) + IF i = 1 THEN 0 ELSE Sum[i - 1]
                             IN Sum[Len(l)]

\* The copies of type ty that r sends about t to the robots ds.
SendTo(ty, r, t, ds, a) == {Msg(ty, r, d, t, a) : d \in ds}

\* Every copy a row's emit set sends.
Emitted(em, e, r, t, s, o) ==
    UNION {SendTo(p[1], r, t, RecipientsOf(p[2], e, r, t, s), ArgOf(p[1], r, t, o)) : p \in em}

\* One step of r's task-model FSM for t on event e (from sender s, message m): the new
\* state, owner and bookkeeping, the copies sent, and whether a row was taken at all.
TaskStep(r, t, e, s, m) ==
    LET rows == MatchingRows(r, t, e, s, m) IN
    IF rows = {}
    THEN [changed |-> FALSE, to |-> tstate[r][t], owner |-> owner[r][t], bids |-> bids[r],
          coal |-> coal[r], synced |-> synced[r], out |-> {}, meet |-> FALSE]
    ELSE LET x == CHOOSE y \in rows : TRUE IN
         LET o == NewOwner(x.owner, r, t, s, m) IN
         [changed |-> TRUE, to |-> x.to, owner |-> o,
          bids |-> NewBids(x.do, r, s), coal |-> NewCoal(x.do, r, t, s, m),
          synced |-> NewSynced(x.do, r, t, s), out |-> Emitted(x.emit, e, r, t, s, o),
          meet |-> e = "AuctionFailed" /\ ReqNo[t] > 1]

\* One step of r's robot-model FSM for q.
RobotStep(st, e) == RobotIndex[st][e]

\* Where r is after a task step for t: at t's location after a failed auction of a
\* multi-robot task (it goes where its partners will be, to auction again from there:
\* coalitions that meet, a Plan B precaution beyond the thesis, issue 27); gone from the
\* place it went to once it works on another task; else where it was.
\* With every pair in range for good, where a robot is changes no hearing, and near
\* stays {}: the models with full range keep their state spaces (and their pins).
NearAfter(r, t, res) ==
    IF FullRange THEN {}
    ELSE IF res.meet THEN {t}
    ELSE IF res.to \in ExecutionTaskStates /\ near[r] # {t} THEN {}
    ELSE near[r]

\* Apply a task step result of robot r for task t.
ApplyTaskStep(r, t, res) ==
    /\ tstate' = [tstate EXCEPT ![r][t] = res.to]
    /\ owner' = [owner EXCEPT ![r][t] = res.owner]
    /\ bids' = [bids EXCEPT ![r] = res.bids]
    /\ coal' = [coal EXCEPT ![r] = res.coal]
    /\ synced' = [synced EXCEPT ![r] = res.synced]
    /\ near' = [near EXCEPT ![r] = NearAfter(r, t, res)]

\* The task event a message raises: a WARNING with no holder says "already achieved".
MsgEvent(m) ==
    IF m.type = "WARNING"
    THEN IF m.arg = {} THEN "RecvWarningAchieved" ELSE "RecvWarningHeld"
    ELSE MsgTaskEvent[m.type]

-----------------------------------------------------------------------------
(* Robot actions: receiving messages (Tables 4.4, 4.6) *)

\* ACTION: robot r handles message m, whatever its type (the type picks the table event).
\* Any message refreshes r's model of its sender (Table 4.6 row 1).  A copy may be
\* kept in flight to be delivered again (duplication) while the budget lasts.
RobotReceive(r, m) ==
    /\ m.dst = r /\ alive[r] /\ net[m.src][r] # <<>> /\ m \in net[m.src][r][1]
    /\ \E res \in {TaskStep(r, m.task, MsgEvent(m), m.src, m)} :
       /\ ApplyTaskStep(r, m.task, res)
       /\ rstate' = [rstate EXCEPT ![r][m.src] = RobotStep(@, MsgRobotEvent[m.type])]
       /\ \E keep \in IF faults.dups < MaxDuplicates THEN BOOLEAN ELSE {FALSE} :
             /\ net' = Post(IF keep THEN net ELSE [net EXCEPT ![m.src][r] = Without(@, 1, m)],
                            Carried(res.out))
             /\ faults' = IF keep THEN [faults EXCEPT !.dups = @ + 1] ELSE faults
    /\ UNCHANGED worldVars

-----------------------------------------------------------------------------
(* Robot actions: local decisions and timers *)

\* A local event e of r's task-model FSM for t, sending what the row emits.
\* An action binds a step's result with \E over the one-element set, not LET: TLC
\* re-checks a LET value against the partly built next state at each use, and with LET
\* model f_loss took 49 s instead of 37 (the same states).
RobotLocalStep(r, t, e) ==
    \E res \in {TaskStep(r, t, e, r, NoMsg(r, t))} :
    /\ res.changed
    /\ ApplyTaskStep(r, t, res)
    /\ net' = Post(net, Carried(res.out))

\* ACTION: DPTSS decision "auction" (Alg. 2): a free, capable robot announces a task
\* whose hard predecessors it believes achieved.
RobotSelectTask(r, t) ==
    /\ tstate[r][t] \in {"available", "uncertain"}
    /\ alive[r] /\ Free(r) /\ Capable(r, t) /\ DepsBelievedAchieved(r, t)
    /\ ~(ReqNo[t] = 1 /\ SoleCandidate(r, t))
    /\ RobotLocalStep(r, t, "Select")
    /\ UNCHANGED <<worldVars, rstate, faults>>

\* ACTION: one-step execution when r believes it is the only candidate (§6.4).
RobotDirectExecute(r, t) ==
    /\ tstate[r][t] \in {"available", "uncertain"}
    /\ alive[r] /\ Free(r) /\ Capable(r, t) /\ DepsBelievedAchieved(r, t)
    /\ ReqNo[t] = 1 /\ SoleCandidate(r, t)
    /\ RobotLocalStep(r, t, "DirectExecute")
    /\ UNCHANGED <<worldVars, rstate, faults>>

\* The auction deadline has passed: no announcement of this auction, and no answer to
\* it (the types the task table answers RecvAuction with: a bid, the WARNING of a robot
\* that keeps the task, the UNACHIEVABLE of one that found it so), is in flight.
AuctionAnswers == {"BID", "WARNING", "UNACHIEVABLE"}
AuctionDeadlinePassed(r, t) ==
    ~\E m \in InFlight : m.task = t /\ \/ m.type = "AUCTION" /\ m.src = r
                                       \/ m.type \in AuctionAnswers /\ m.dst = r

AuctionOutcome(r, t) ==
    IF Cardinality(LiveBids(r)) < ReqNo[t] THEN "AuctionFailed"
    ELSE IF AuctionLeader(r, t) = r THEN "AuctionWon"
    ELSE IF r \in Team(r, t) THEN "AuctionJoined"
    ELSE "AuctionDelegated"

\* ACTION: the auctioneer clears its auction at the deadline (§4.6.1): cancel below
\* reqno bids, else award the cheapest reqno bidders, the cheapest of them leading.
RobotCloseAuction(r, t) ==
    /\ alive[r] /\ tstate[r][t] = "self_auctioned"
    /\ \/ AuctionDeadlinePassed(r, t) /\ UNCHANGED faults
       \* A deadline shorter than a slow copy's delay: an early close, within the
       \* budget of early timeouts (found by trace validation of fuzzed runs).
       \/ ~AuctionDeadlinePassed(r, t) /\ faults.early < MaxEarlyTimeouts
          /\ faults' = [faults EXCEPT !.early = @ + 1]
    /\ RobotLocalStep(r, t, AuctionOutcome(r, t))
    /\ UNCHANGED <<worldVars, rstate>>

\* ACTION: conflicting auctions of different tasks: an auctioneer that has an AUCTION in
\* flight to it for another task it can do withdraws its own auction, so that it is free
\* to bid on the other.  By GRR (§7.2.3) when the other task needs more robots; as the
\* Algorithm 5/6 response (§5.2.1) when the other is cheaper for its announcer, a cost
\* comparison across tasks the spec leaves open, so within the budget MaxAbandons.
RobotYieldAuction(r, t) ==
    /\ alive[r] /\ tstate[r][t] = "self_auctioned"
    /\ \E m \in InFlight :
         /\ m.dst = r /\ m.type = "AUCTION" /\ m.task # t /\ Capable(r, m.task)
         /\ \/ ReqNo[m.task] > ReqNo[t] /\ UNCHANGED faults
            \/ ~(ReqNo[m.task] > ReqNo[t]) /\ faults.abandons < MaxAbandons
               /\ faults' = [faults EXCEPT !.abandons = @ + 1]
    /\ RobotLocalStep(r, t, "Preempted")
    /\ UNCHANGED <<worldVars, rstate>>

\* ACTION: an awarded robot starts once it believes the hard predecessors achieved.
RobotStartTask(r, t) ==
    /\ alive[r] /\ tstate[r][t] = "awarded" /\ DepsBelievedAchieved(r, t)
    /\ RobotLocalStep(r, t, "StartExec")
    /\ UNCHANGED <<worldVars, rstate, faults>>

\* ACTION: a coalition leader that heard every member's SYNCHRONIZATION starts.
RobotSynchronizeCoalition(r, t) ==
    /\ alive[r] /\ tstate[r][t] = "self_inexec_wait_sync" /\ owner[r][t] = r
    /\ Partners(r) \subseteq synced[r]
    /\ RobotLocalStep(r, t, "Synced")
    /\ UNCHANGED <<worldVars, rstate, faults>>

\* A multi-robot task moves only when reqno live robots work on it at once (physics).
JointlyWorked(t) == Cardinality({q \in Robots : alive[q] /\ tstate[q][t] = "self_inexec"}) >= ReqNo[t]

\* ACTION: the executor (or the coalition leader) achieves the task.
RobotAchieveTask(r, t) ==
    /\ alive[r] /\ tstate[r][t] = "self_inexec" /\ t \notin Untraversable
    /\ ReqNo[t] = 1 \/ (owner[r][t] = r /\ JointlyWorked(t))
    /\ done' = [done EXCEPT ![t] = TRUE]
    /\ achievers' = [achievers EXCEPT ![t] = {q \in Robots : alive[q] /\ tstate[q][t] = "self_inexec"}]
    /\ RobotLocalStep(r, t, "Achieve")
    /\ UNCHANGED <<alive, links, rstate, faults>>

\* ACTION: the executor finds the task untraversable (§5.5.3).
RobotFindUnachievable(r, t) ==
    /\ alive[r] /\ tstate[r][t] = "self_inexec" /\ t \in Untraversable
    /\ ReqNo[t] = 1 \/ owner[r][t] = r
    /\ RobotLocalStep(r, t, "FindUnachievable")
    /\ UNCHANGED <<worldVars, rstate, faults>>

\* ACTION: a task one of whose hard predecessors r believes unachievable can never start
\* (HardDepsBeforeExecution), so r believes it unachievable too (DepUnachievable, beyond
\* the thesis: issue 27).  Nobody ever held such a task (only a robot that believed its
\* predecessors achieved could), so it is available, not even uncertain; r tells no one:
\* each robot that learns the predecessor unachievable concludes the same, down the
\* chain of dependencies.
RobotGiveUpDependent(r, t) ==
    /\ alive[r] /\ tstate[r][t] = "available"
    /\ \E p \in HardDeps[t] : tstate[r][p] = "unachievable"
    /\ RobotLocalStep(r, t, "DepUnachievable")
    /\ UNCHANGED <<worldVars, rstate, faults>>

\* ACTION: a robot gives up a task it is committed to (Abandon): its motion stalled
\* (§5.5.3: a trap, a body on the target), or as the Algorithm 5/6 response to a cheaper
\* announced task.  It tells the others (CANCEL_EXEC) so that another robot takes the
\* task over.  A decision, not a fault, but bounded by MaxAbandons: a robot that gives
\* every task up for ever achieves nothing.
RobotAbandonTask(r, t) ==
    /\ alive[r] /\ tstate[r][t] \in ExecutionTaskStates /\ faults.abandons < MaxAbandons
    /\ faults' = [faults EXCEPT !.abandons = @ + 1]
    /\ RobotLocalStep(r, t, "Abandon")
    /\ UNCHANGED <<worldVars, rstate>>

\* ACTION: task switching (§4.4): a free robot that believes a costlier robot executes a
\* single-robot task it can do takes the task over: it executes it and tells everyone
\* (EXECUTING), and the holder yields to that copy (RivalCheaper).  A decision, not a
\* fault, bounded by MaxTakeovers like RobotAbandonTask, so that the models that allow it
\* stay small; the models that do not keep their state spaces.
RobotTakeOverTask(r, t) ==
    /\ tstate[r][t] = "others_inexec"
    /\ alive[r] /\ Free(r) /\ Capable(r, t) /\ DepsBelievedAchieved(r, t) /\ ReqNo[t] = 1
    /\ owner[r][t] \in Others(r) /\ Cost[r][t] < Cost[owner[r][t]][t]
    /\ faults.takeovers < MaxTakeovers
    /\ faults' = [faults EXCEPT !.takeovers = @ + 1]
    /\ RobotLocalStep(r, t, "TakeOver")
    /\ UNCHANGED <<worldVars, rstate>>

\* The belief "o holds t" is stale: o crashed or no longer holds t.
HolderGone(r, t) ==
    LET o == owner[r][t] IN
    IF o = NoRobot THEN TRUE ELSE ~alive[o] \/ tstate[o][t] \notin ExclusiveTaskStates

\* r's leader for t no longer leads it (crashed, gave the task up, or released r), and
\* no award is on its way that would make it lead.
LeaderGone(r, t) ==
    LET o == owner[r][t] IN
    IF o \in {r, NoRobot} THEN FALSE
    ELSE /\ ~alive[o] \/ owner[o][t] # o \/ tstate[o][t] \notin ExecutionTaskStates \/ r \notin coal[o]
         /\ ~\E m \in InFlight : m.dst = o /\ m.task = t /\ m.type = "AWARD_COAL_LEADER"

\* Partner q of leader r will not work on t for r: it does not, and no award or join
\* acceptance for t is on its way to it.
MemberStuck(r, q, t) ==
    /\ ~(alive[q] /\ owner[q][t] = r /\ tstate[q][t] \in ExecutionTaskStates)
    /\ ~\E m \in InFlight : m.dst = q /\ m.task = t /\ m.type \in {"AWARD_COAL_MEMBER", "JOIN_ACCEPT"}

\* r's coalition for t cannot go on: for the leader a partner is stuck, for a member the
\* leader is gone.
CoalitionBroken(r, t) ==
    IF owner[r][t] = r THEN \E q \in Partners(r) : MemberStuck(r, q, t) ELSE LeaderGone(r, t)

\* The timer of r's state of t has nothing left to wait for (Table 4.5, §4.7).
TimerStale(r, t) ==
    CASE tstate[r][t] \in HolderTimerStates -> HolderGone(r, t)
      [] tstate[r][t] \in SyncTimerStates ->
            IF owner[r][t] = r THEN \E q \in Partners(r) \ synced[r] : MemberStuck(r, q, t)
            ELSE LeaderGone(r, t)
      [] tstate[r][t] \in CoalitionTimerStates -> CoalitionBroken(r, t)
      [] OTHER -> FALSE

\* r's state of t arms a timer that raises Timeout (a CoalitionTimeout for multi-robot
\* tasks only).
TimerArmed(r, t) ==
    \/ tstate[r][t] \in HolderTimerStates \cup SyncTimerStates
    \/ tstate[r][t] \in CoalitionTimerStates /\ ReqNo[t] > 1

\* ACTION: a task timer of Table 4.5 rows 2-3 or §4.7 fires; early (on a belief that is
\* still true) only while the budget of early timeouts lasts.
RobotTimeoutTask(r, t) ==
    /\ alive[r] /\ TimerArmed(r, t)
    /\ \/ TimerStale(r, t) /\ UNCHANGED faults
       \/ ~TimerStale(r, t) /\ faults.early < MaxEarlyTimeouts
          /\ faults' = [faults EXCEPT !.early = @ + 1]
    /\ RobotLocalStep(r, t, "Timeout")
    /\ UNCHANGED <<worldVars, rstate>>

\* The task event r's belief that q failed raises for t (Table 4.5 row 1).
FailureEvent(r, q, t) ==
    IF owner[r][t] = q THEN "OwnerFailed"
    ELSE IF owner[r][t] = r /\ q \in Partners(r) /\ tstate[r][t] \in ExecutionTaskStates THEN "MemberFailed"
    ELSE "None"

\* ACTION: r has not heard from q past the threshold: q is believed failed and the
\* tasks r believed q held become uncertain.  False suspicions of a robot in range use
\* the budget; a live robot out of range is silent, and suspected at no cost.
RobotSuspectRobot(r, q) ==
    /\ alive[r] /\ q # r /\ rstate[r][q] # "failed"
    /\ \/ ~(alive[q] /\ Hears(r, q)) /\ UNCHANGED faults
       \/ alive[q] /\ Hears(r, q) /\ faults.suspicions < MaxFalseSuspicions
          /\ faults' = [faults EXCEPT !.suspicions = @ + 1]
    /\ \E res \in {[t \in Tasks |-> TaskStep(r, t, FailureEvent(r, q, t), q, NoMsg(r, t))]} :
       \* At most one of r's tasks is exclusive; it alone touches r's own auction and
       \* coalition bookkeeping.
       LET held == {t \in Tasks : res[t].changed /\ tstate[r][t] \in ExecutionTaskStates}
       IN /\ tstate' = [tstate EXCEPT ![r] = [t \in Tasks |-> res[t].to]]
          /\ owner' = [owner EXCEPT ![r] = [t \in Tasks |-> res[t].owner]]
          /\ IF held # {}
             THEN LET t == CHOOSE u \in held : TRUE IN
                  /\ bids' = [bids EXCEPT ![r] = res[t].bids]
                  /\ coal' = [coal EXCEPT ![r] = res[t].coal]
                  /\ synced' = [synced EXCEPT ![r] = res[t].synced]
                  /\ UNCHANGED near
             ELSE UNCHANGED ownVars
          /\ net' = Post(net, Carried(UNION {res[t].out : t \in Tasks}))
    /\ rstate' = [rstate EXCEPT ![r][q] = RobotStep(@, "Silence")]
    /\ UNCHANGED worldVars

\* ACTION: bucket brigade (§4.8.2): re-broadcast a known-achieved task to a robot
\* that does not know it yet (DemircfBrigade: how r comes to know whom to send it to).
RobotRebroadcastAchieved(r, t) ==
    /\ alive[r] /\ tstate[r][t] = "achieved"
    /\ \E q \in Others(r) :
         /\ alive[q] /\ Hears(r, q) /\ tstate[q][t] # "achieved"
         /\ Msg("ACHIEVED", r, q, t, {r}) \notin InFlight
         /\ net' = Post(net, {Msg("ACHIEVED", r, q, t, {r})})
    /\ UNCHANGED <<worldVars, beliefVars, ownVars, faults>>

\* ACTION: periodic EXECUTING (§4.8.2) to a robot that believes the task free or still in
\* auction, or r failed (trace validation: the heartbeat reaches a bidder whose first
\* EXECUTING was lost).
RobotBroadcastExecuting(r, t) ==
    /\ alive[r] /\ tstate[r][t] \in {"self_inexec_wait_sync", "self_inexec"}
    /\ \E q \in Others(r) :
         /\ alive[q] /\ Hears(r, q)
         /\ tstate[q][t] \in {"available", "uncertain", "others_auctioned"} \/ rstate[q][r] = "failed"
         /\ Msg("EXECUTING", r, q, t, {owner[r][t]}) \notin InFlight
         /\ net' = Post(net, {Msg("EXECUTING", r, q, t, {owner[r][t]})})
    /\ UNCHANGED <<worldVars, beliefVars, ownVars, faults>>

\* ACTION: the coalition leader's periodic LEADER_INFO (§4.7: the leader announces the
\* highest member cost in each execution step), to a robot whose belief it would change:
\* one that believes the task free, or one that would ask to join.
RobotBroadcastLeaderInfo(r, t) ==
    /\ alive[r] /\ tstate[r][t] = "self_inexec" /\ owner[r][t] = r /\ ReqNo[t] > 1
    /\ Partners(r) # {}
    /\ \E q \in Others(r) \ coal[r] :
         /\ alive[q] /\ Hears(r, q)
         /\ \/ tstate[q][t] \in {"available", "uncertain"}
            \/ tstate[q][t] = "others_inexec" /\ Free(q) /\ Capable(q, t)
               /\ Cost[q][t] < Cost[Costliest(Partners(r), t)][t]
         /\ Msg("LEADER_INFO", r, q, t, {Costliest(Partners(r), t)}) \notin InFlight
         /\ net' = Post(net, {Msg("LEADER_INFO", r, q, t, {Costliest(Partners(r), t)})})
    /\ UNCHANGED <<worldVars, beliefVars, ownVars, faults>>

\* ACTION: a waiting coalition member asks its leader (QUERY_LEADER, Table 4.3);
\* the leader counts it as the member's synchronization and answers once started.
RobotQueryLeader(r, t) ==
    /\ alive[r] /\ tstate[r][t] = "self_inexec_wait_sync" /\ owner[r][t] \notin {r, NoRobot}
    /\ Msg("QUERY_LEADER", r, owner[r][t], t, {}) \notin InFlight
    /\ Msg("SYNCHRONIZATION", owner[r][t], r, t, {}) \notin InFlight
    /\ net' = Post(net, Carried({Msg("QUERY_LEADER", r, owner[r][t], t, {})}))
    /\ UNCHANGED <<worldVars, beliefVars, ownVars, faults>>

-----------------------------------------------------------------------------
(* Environment actions: faults *)

\* ACTION: the radio loses one copy, anywhere on its link: copy m of the link's i-th bundle.
NetworkDropMessage(m, i) ==
    /\ faults.losses < MaxLosses
    /\ net' = [net EXCEPT ![m.src][m.dst] = Without(@, i, m)]
    /\ faults' = [faults EXCEPT !.losses = @ + 1]
    /\ UNCHANGED <<worldVars, beliefVars, ownVars>>

\* ACTION: a robot crashes (fail-stop); its beliefs freeze, and its links are emptied
\* both ways: the copies in flight to it are never received, those from it never sent.
RobotCrash(r) ==
    /\ alive[r] /\ faults.crashes < MaxCrashes
    /\ alive' = [alive EXCEPT ![r] = FALSE]
    /\ faults' = [faults EXCEPT !.crashes = @ + 1]
    /\ net' = [s \in Robots |-> [d \in Robots |-> IF r \in {s, d} THEN <<>> ELSE net[s][d]]]
    /\ UNCHANGED <<done, achievers, links, beliefVars, ownVars>>

\* ACTION: the radio link between r and q goes down (out of range) or comes up again,
\* within the budget MaxLinkChanges (a model of full range has none).  A link that goes
\* down loses what is in flight on it both ways, unless the two are together where they
\* went to meet.
NetworkChangeLink(r, q) ==
    /\ r # q /\ faults.relinks < MaxLinkChanges
    /\ faults' = [faults EXCEPT !.relinks = @ + 1]
    /\ IF {r, q} \in links
       THEN /\ links' = links \ {{r, q}}
            /\ net' = IF near[r] \cap near[q] # {} THEN net
                      ELSE [s \in Robots |-> [d \in Robots |-> IF {s, d} = {r, q} THEN <<>> ELSE net[s][d]]]
       ELSE /\ links' = links \cup {{r, q}}
            /\ UNCHANGED net
    /\ UNCHANGED <<alive, done, achievers, beliefVars, ownVars>>

-----------------------------------------------------------------------------
(* The next-state relation *)

\* Every action is its own disjunct, so that TLC names (and covers) each on its own.
\* Each action tests its task state first, which keeps the disabled ones cheap.
RobotTaskAction(r, t) ==
    \/ RobotSelectTask(r, t)
    \/ RobotDirectExecute(r, t)
    \/ RobotCloseAuction(r, t)
    \/ RobotYieldAuction(r, t)
    \/ RobotStartTask(r, t)
    \/ RobotSynchronizeCoalition(r, t)
    \/ RobotQueryLeader(r, t)
    \/ RobotAchieveTask(r, t)
    \/ RobotFindUnachievable(r, t)
    \/ RobotGiveUpDependent(r, t)
    \/ RobotAbandonTask(r, t)
    \/ RobotTakeOverTask(r, t)
    \/ RobotTimeoutTask(r, t)
    \/ RobotBroadcastExecuting(r, t)
    \/ RobotBroadcastLeaderInfo(r, t)
    \/ RobotRebroadcastAchieved(r, t)

Next ==
    \/ \E r \in Robots : \E m \in Heads(r) : RobotReceive(r, m)
    \/ \E r \in Robots, t \in Tasks : RobotTaskAction(r, t)
    \/ \E r \in Robots, q \in Robots : RobotSuspectRobot(r, q)
    \/ \E x, d \in Robots : \E i \in DOMAIN net[x][d] : \E m \in net[x][d][i] :
         NetworkDropMessage(m, i)
    \/ \E r \in Robots : RobotCrash(r)
    \/ \E r, q \in Robots : NetworkChangeLink(r, q)

-----------------------------------------------------------------------------
(* Fairness, and the specifications *)

\* Fair-lossy, bounded-fault environment: every robot action that stays enabled is
\* eventually taken, the head of every link is eventually delivered (drops are bounded),
\* and a crash is eventually suspected.  Faults are never forced.
\* RobotYieldAuction (GRR), RobotTakeOverTask (task switching) and RobotBroadcastLeaderInfo
\* (joins) only improve a schedule; progress does not rest on them, so they get no
\* fairness: liveness holds without it.
\* Fairness per link suffices: a link delivers in order, so a copy waits only behind the
\* finitely many copies sent before it on its link.
RobotReceiveFrom(r, s) ==
    net[s][r] # <<>> /\ \E m \in net[s][r][1] : RobotReceive(r, m)

\* WF_vars(RobotReceiveFrom(r, s)), written out with a state predicate for its ENABLED
\* and a cheaper action for its steps; TLC evaluates both for every state and step of
\* every branch of a liveness check.  The two are equivalent:
\*  - LinkWaiting is ENABLED <<RobotReceiveFrom(r, s)>>_vars: every copy in flight is
\*    between live robots (CopiesBetweenLiveRobots), RobotReceive is enabled for each
\*    copy of a head bundle, and a delivery that does not keep its copy removes it
\*    (DeliveryEnabledExact checks this in every reachable state);
\*  - every delivery step is a LinkLeaves step (DeliveryStepsLeave), and a LinkLeaves
\*    step that is not a delivery spends a loss, a duplicate or a crash, so it happens
\*    finitely often and []<> sees only deliveries.
LinkWaiting(r, s) == net[s][r] # <<>>
LinkLeaves(r, s) == LinkSize(net', s, r) < LinkSize(net, s, r) \/ faults'.dups > faults.dups
FairLink(r, s) == []<>~LinkWaiting(r, s) \/ []<><<LinkLeaves(r, s)>>_vars

RobotTimeoutStaleTask(r, t) == TimerStale(r, t) /\ RobotTimeoutTask(r, t)
\* A crashed robot, and a live one out of range, is silent: r comes to suspect it.
RobotSuspectSilent(r, q) == ~(alive[q] /\ Hears(r, q)) /\ RobotSuspectRobot(r, q)

\* Every link's head is eventually delivered (a cfg of the set network overrides this).
DeliveryFairness == \A r \in Robots : \A s \in Others(r) : FairLink(r, s)

Fairness ==
    /\ \A r \in Robots, t \in Tasks :
         /\ WF_vars(RobotSelectTask(r, t)) /\ WF_vars(RobotDirectExecute(r, t))
         /\ WF_vars(RobotCloseAuction(r, t)) /\ WF_vars(RobotStartTask(r, t))
         /\ WF_vars(RobotSynchronizeCoalition(r, t)) /\ WF_vars(RobotAchieveTask(r, t))
         /\ WF_vars(RobotFindUnachievable(r, t)) /\ WF_vars(RobotTimeoutStaleTask(r, t))
         /\ WF_vars(RobotGiveUpDependent(r, t))
         /\ WF_vars(RobotRebroadcastAchieved(r, t)) /\ WF_vars(RobotBroadcastExecuting(r, t))
         /\ WF_vars(RobotQueryLeader(r, t))
    /\ DeliveryFairness
    /\ \A r, q \in Robots : WF_vars(RobotSuspectSilent(r, q))

Spec == Init /\ [][Next]_vars
LivenessSpec == Spec /\ Fairness
=============================================================================
