---------------------------- MODULE TraceDemircf ----------------------------
(***************************************************************************)
(* Trace validation (Cirstea, Kuppe, Merz et al. 2024): is a recorded run  *)
(* of the real agents a behaviour of Demircf?                              *)
(*                                                                         *)
(* The run is the file named by the environment variable DEMIRCF_TRACE     *)
(* (docs/trace-format.md), read with ndJsonDeserialize: a header with the  *)
(* team and the mission, then one line per spec action an agent took; the  *)
(* header alone is also in the file named by DEMIRCF_TRACE_HEADER.         *)
(* `demircf check-trace` writes the cfg that sets Demircf's constants from *)
(* the header.  Cost is the exception: the runtime's costs move with the  *)
(* robots, so each line carries the order of the costs its robot read,    *)
(* and the variable Cost holds that order while the line is matched.      *)
(* Demircf is instantiated with its constant Cost set to that table       *)
(* (Core), and each step reads the table of its line, so every            *)
(* comparison the spec makes is the one the robot made.                   *)
(*                                                                         *)
(* Line l is matched by the spec action of the same name, with the logged  *)
(* robot, task and copy as parameters and the logged outcome as            *)
(* constraints: the task-model and robot-model states and owners after     *)
(* it, the robot's bids, coalition and synced sets, and the copies it      *)
(* sent.  What no robot logs is left to the search, kept deterministic by  *)
(* the annotations of the trace: a copy never delivered is dropped         *)
(* (NetworkDropMessage) right after the line that sent it, and so is a     *)
(* copy the spec sends to a late robot that the runtime did not send; a    *)
(* copy delivered twice stays in flight after its first delivery           *)
(* (duplication).  Every other copy is delivered by a later line: one      *)
(* still in flight when its auction closes is late, and the close is an    *)
(* early one (RobotCloseAuction within MaxEarlyTimeouts).  Any other       *)
(* choice (dropping a late copy, then receiving it as an extra copy) would *)
(* be a second behaviour for the same lines, and TLC would search both.    *)
(*                                                                         *)
(* Where the spec abstracts the runtime's periodic messages ("sent only to *)
(* robots whose belief it would change"), a periodic copy the spec's       *)
(* action does not send must come from a sender in the sending state; it   *)
(* is put in flight, or with StrictPeriodic it is a stutter step.  A copy  *)
(* delivered that the spec does not have in flight (already delivered, or  *)
(* late) must change no task belief and only refreshes the receiver's      *)
(* model of its sender (ExtraCopy), as do geometry copies (Hear lines).    *)
(* Where the radio cut a pair (range, a partition, a blackout), the trace  *)
(* takes the spec's link down and up again in lines of their own          *)
(* (NetworkChangeLink, LinkLine), and the cfg sets MaxLinkChanges to their *)
(* number (TraceLinkChanges).                                              *)
(***************************************************************************)
EXTENDS Naturals, FiniteSets, Sequences, Json, IOUtils, TLC

\* Demircf's constants but Cost, set by the cfg and passed on to Demircf by name.
CONSTANTS
    Robots, Tasks, Capabilities, RobotCaps, ReqCap, ReqNo, HardDeps, SoftDeps, Untraversable,
    NoRobot, MaxCrashes, MaxLosses, MaxDuplicates, MaxFalseSuspicions, MaxEarlyTimeouts,
    MaxAbandons, MaxTakeovers

\* Demircf's variables, passed on by name.
VARIABLES alive, done, achievers, tstate, owner, rstate, bids, coal, synced, net, links, near, faults

VARIABLES
    Cost,       \* [Robots -> [Tasks -> Nat]]: the cost orders the line being matched read
    l,          \* the next trace line to match
    pending     \* copies the last matched line sent that are never delivered

traceVars == <<l, pending, Cost>>

\* Demircf under the cost table c.  SANY allows only a constant-level expression for a
\* constant parameter, so a step binds c to the current Cost (\E c \in {Cost}): within
\* the step, c is the fixed table Demircf assumes.
Core(c) == INSTANCE Demircf WITH Cost <- c

\* The run: its lines, read once (TLC evaluates a constant definition when it starts),
\* and its header, which check-trace also writes alone to DEMIRCF_TRACE_HEADER: the
\* cfg's substitutions read it before TLC caches anything, so they read the small file.
TraceLines == Tail(ndJsonDeserialize(IOEnv.DEMIRCF_TRACE))
Header == JsonDeserialize(IOEnv.DEMIRCF_TRACE_HEADER)

\* Trace line i (the file's line i + 1), and whether there is one.
Trace(i) == TraceLines[i]
InTrace(i) == i \in 1 .. Len(TraceLines)

ToSet(s) == {s[i] : i \in DOMAIN s}

(* The constants the cfg substitutes into Demircf. *)
TraceRobots == ToSet(Header.robots)
TraceTasks == ToSet(Header.tasks)
TraceRobotCaps == [r \in TraceRobots |-> ToSet(Header.robot_caps[r])]
TraceReqCap == [t \in TraceTasks |-> ToSet(Header.reqcap[t])]
TraceCapabilities ==
    ToSet(Header.capabilities) \cup UNION {TraceRobotCaps[r] : r \in TraceRobots}
                             \cup UNION {TraceReqCap[t] : t \in TraceTasks}
TraceReqNo == [t \in TraceTasks |-> Header.reqno[t]]
TraceHardDeps == [t \in TraceTasks |-> ToSet(Header.hard[t])]
TraceSoftDeps == [t \in TraceTasks |-> ToSet(Header.soft[t])]
TraceUntraversable == ToSet(Header.untraversable)
Late == ToSet(Header.late)
\* How often the run's links changed: Demircf's MaxLinkChanges, set by the cfg.  A run
\* whose radio cut no pair has none: its links stay up, as in a model of full range.
TraceLinkChanges == IF "link_changes" \in DOMAIN Header THEN Header.link_changes ELSE 0

\* Ranks no logged cost order uses, distinct per robot, for costs no robot read.
DefaultCost == [r \in Robots |-> [t \in Tasks |->
                  1000 + CHOOSE i \in DOMAIN Header.robots : Header.robots[i] = r]]

\* The cost orders line i read, over those of the line before.
LineCost(i, old) ==
    IF ~InTrace(i) THEN old
    ELSE LET c == Trace(i).costs IN
         IF DOMAIN c = {} THEN old
         ELSE [r \in Robots |->
                 [t \in DOMAIN c |-> IF r \in DOMAIN c[t] THEN c[t][r] ELSE DefaultCost[r][t]]
                 @@ old[r]]

PeriodicNames ==
    {"RobotBroadcastExecuting", "RobotRebroadcastAchieved", "RobotQueryLeader",
     "RobotBroadcastLeaderInfo"}

\* Demircf's network operators, which read no cost: the links, their heads, sending.
Links == INSTANCE Demircf WITH Cost <- DefaultCost
InFlight == Links!InFlight

CopyOf(c) == [type |-> c.type, src |-> c.src, dst |-> c.dst, task |-> c.task, arg |-> ToSet(c.arg)]
Copies(s) == {CopyOf(s[i]) : i \in DOMAIN s}

-----------------------------------------------------------------------------
(* What a matched line's outcome must be. *)

\* Each logged task-model step: from the state the spec holds to the logged one.
StepsMatch(e) ==
    \A i \in DOMAIN e.steps :
        LET s == e.steps[i] IN
        /\ tstate[e.robot][s.task] = s.from
        /\ tstate'[e.robot][s.task] = s.to
        /\ owner'[e.robot][s.task] = s.owner

HeardMatch(e) == \A i \in DOMAIN e.heard : rstate'[e.robot][e.heard[i].about] = e.heard[i].to

OwnMatch(e) ==
    /\ bids'[e.robot] = ToSet(e.own.bids)
    /\ coal'[e.robot] = ToSet(e.own.coal)
    /\ synced'[e.robot] = ToSet(e.own.synced)

\* The copies logged are in flight after the step (but for a periodic copy the spec
\* does not send, and a copy to a crashed robot or to one the sender does not hear, which
\* the network drops: Carried), and every new copy is one of them (or to a late robot,
\* which the runtime does not know of before it hears it).
SentMatch(e) ==
    LET S == Copies(e.sent) IN
    /\ e.action \notin PeriodicNames =>
          {c \in S : alive'[c.dst] /\ Links!Hears(c.src, c.dst)} \subseteq InFlight'
    /\ \A c \in InFlight' \ InFlight : c \in S \/ c.dst \in Late

Matches(e) ==
    /\ StepsMatch(e)
    /\ "heard" \in DOMAIN e => HeardMatch(e)
    /\ "own" \in DOMAIN e => OwnMatch(e)
    /\ SentMatch(e)

-----------------------------------------------------------------------------
(* Lines that are not one Demircf action by themselves; c is the line's cost table. *)

\* A delivered copy the spec does not have in flight: the runtime's extra periodic
\* copies and late copies.  It must change no task belief; it refreshes the
\* receiver's model of the sender, as any copy does (Table 4.6 row 1).
ExtraCopy(c, r, m) ==
    /\ alive[r]
    /\ LET res == Core(c)!TaskStep(r, m.task, Core(c)!MsgEvent(m), m.src, m) IN
       /\ res.to = tstate[r][m.task] /\ res.owner = owner[r][m.task]
       /\ res.bids = bids[r] /\ res.coal = coal[r] /\ res.synced = synced[r]
       /\ res.out \subseteq InFlight
    /\ rstate' = [rstate EXCEPT ![r][m.src] = Core(c)!RobotStep(@, Core(c)!MsgRobotEvent[m.type])]
    /\ UNCHANGED <<alive, done, achievers, tstate, owner, bids, coal, synced, net, links, near, faults>>

\* A copy the spec has in flight is delivered from the head of its link: FIFO.  A
\* duplicated delivery leaves the link as it was.
ReceiveLine(c, e) ==
    LET m == CopyOf(e.msg) IN
    \/ /\ m \in Links!Heads(e.robot) /\ Core(c)!RobotReceive(e.robot, m)
       /\ IF e.dup THEN net'[m.src][e.robot] = net[m.src][e.robot]
                   ELSE net'[m.src][e.robot] # net[m.src][e.robot]
    \/ m \notin InFlight /\ ExtraCopy(c, e.robot, m)

\* The radio's link between two robots goes down or comes up (issue 27, NetworkChangeLink).
\* The trace puts a link down only where the spec has no copy in flight on it either way
\* (demircf.runtime.trace), so the step loses nothing the runtime delivered.
LinkLine(e) ==
    LET r == e.robot
        q == e.other
    IN
    /\ e.up \/ (net[r][q] = <<>> /\ net[q][r] = <<>>)
    /\ Links!NetworkChangeLink(r, q)
    /\ ({r, q} \in links') = e.up

\* A geometry copy (or one about a task the robot cannot learn): the robot model only.
HearLine(c, e) ==
    /\ alive[e.robot]
    /\ rstate' = [rstate EXCEPT ![e.robot][e.msg.src] = Core(c)!RobotStep(@, e.heard[1].on)]
    /\ UNCHANGED <<alive, done, achievers, tstate, owner, bids, coal, synced, net, links, near, faults>>

\* The sender-side condition of each periodic action: the runtime sends copy x in that
\* state.
Sends(c, e, x) ==
    LET r == e.robot
        t == e.task
    IN
    /\ alive[r] /\ x.src = r /\ x.task = t
    /\ CASE e.action = "RobotBroadcastExecuting" ->
              x.type = "EXECUTING" /\ tstate[r][t] \in {"self_inexec_wait_sync", "self_inexec"}
         [] e.action = "RobotRebroadcastAchieved" ->
              x.type = "ACHIEVED" /\ tstate[r][t] = "achieved"
         [] e.action = "RobotQueryLeader" ->
              /\ x.type = "QUERY_LEADER" /\ tstate[r][t] = "self_inexec_wait_sync"
              /\ owner[r][t] = x.dst /\ x.dst \notin {r, NoRobot}
         [] e.action = "RobotBroadcastLeaderInfo" ->
              /\ x.type = "LEADER_INFO" /\ tstate[r][t] = "self_inexec" /\ owner[r][t] = r
              /\ ReqNo[t] > 1 /\ Core(c)!Partners(r) # {} /\ x.dst \notin coal[r]
              /\ x.arg = {Core(c)!Costliest(Core(c)!Partners(r), t)}

PeriodicAction(c, e) ==
    LET r == e.robot
        t == e.task
    IN
    \/ e.action = "RobotBroadcastExecuting" /\ Core(c)!RobotBroadcastExecuting(r, t)
    \/ e.action = "RobotRebroadcastAchieved" /\ Core(c)!RobotRebroadcastAchieved(r, t)
    \/ e.action = "RobotQueryLeader" /\ Core(c)!RobotQueryLeader(r, t)
    \/ e.action = "RobotBroadcastLeaderInfo" /\ Core(c)!RobotBroadcastLeaderInfo(r, t)

\* The spec's periodic action of line e sends copy x now.
SpecSends(c, e, x) == ENABLED (PeriodicAction(c, e) /\ net' = Links!Post(net, {x}))

\* One periodic broadcast: its copies, each a step of the spec's periodic action when
\* that action sends it now (the steps commute: each only adds its copy).  A copy the
\* action does not send must come from a sender in the sending state; it is put in
\* flight (the runtime sends periodic copies to every robot, not only to those the
\* spec's receiver conditions name), or, with StrictPeriodic, not (a stutter step).
CONSTANT StrictPeriodic

PeriodicLine(c, e) ==
    LET C == Copies(e.sent) IN
    /\ \A x \in C : Sends(c, e, x)
    /\ net' = Links!Post(net, IF StrictPeriodic THEN {x \in C : SpecSends(c, e, x)}
                             ELSE Core(c)!Carried(C))
    /\ UNCHANGED <<alive, done, achievers, tstate, owner, rstate, bids, coal, synced, links, near, faults>>

-----------------------------------------------------------------------------
(* A trace line, by the name of its action. *)

LineAction(c, e) ==
    LET r == e.robot IN
    \/ e.action = "RobotReceive" /\ ReceiveLine(c, e)
    \/ e.action = "Hear" /\ HearLine(c, e)
    \/ e.action = "RobotSelectTask" /\ Core(c)!RobotSelectTask(r, e.task)
    \/ e.action = "RobotDirectExecute" /\ Core(c)!RobotDirectExecute(r, e.task)
    \/ e.action = "RobotCloseAuction" /\ Core(c)!RobotCloseAuction(r, e.task)
    \/ e.action = "RobotYieldAuction" /\ Core(c)!RobotYieldAuction(r, e.task)
    \/ e.action = "RobotStartTask" /\ Core(c)!RobotStartTask(r, e.task)
    \/ e.action = "RobotSynchronizeCoalition" /\ Core(c)!RobotSynchronizeCoalition(r, e.task)
    \/ e.action = "RobotAchieveTask" /\ Core(c)!RobotAchieveTask(r, e.task)
    \/ e.action = "RobotFindUnachievable" /\ Core(c)!RobotFindUnachievable(r, e.task)
    \/ e.action = "RobotGiveUpDependent" /\ Core(c)!RobotGiveUpDependent(r, e.task)
    \/ e.action = "RobotAbandonTask" /\ Core(c)!RobotAbandonTask(r, e.task)
    \/ e.action = "RobotTakeOverTask" /\ Core(c)!RobotTakeOverTask(r, e.task)
    \/ e.action = "RobotTimeoutTask" /\ Core(c)!RobotTimeoutTask(r, e.task)
    \/ e.action = "RobotSuspectRobot" /\ Core(c)!RobotSuspectRobot(r, e.other)
    \/ e.action = "RobotCrash" /\ Core(c)!RobotCrash(r)
    \/ e.action = "NetworkChangeLink" /\ LinkLine(e)
    \/ e.action \in PeriodicNames /\ PeriodicLine(c, e)

\* The copies line e sends that are never delivered: those the trace marks lost, and
\* those the spec sends to a late robot that the runtime, not knowing it yet, did not.
Undelivered(e) ==
    (IF "lost" \in DOMAIN e THEN Copies(e.lost) ELSE {})
        \cup {x \in InFlight' \ InFlight : x.dst \in Late /\ x \notin Copies(e.sent)}

\* Match line l under its cost table; the copies it sent that are never delivered are
\* dropped next.
MatchLine ==
    /\ pending = {} /\ InTrace(l)
    /\ \E c \in {Cost} : LineAction(c, Trace(l))
    /\ Matches(Trace(l))
    /\ l' = l + 1
    /\ pending' = Undelivered(Trace(l))
    /\ Cost' = LineCost(l + 1, Cost)

\* The links without the copies P of their newest bundles (an empty bundle goes).
WithoutNewest(n, P) ==
    [s \in Robots |-> [d \in Robots |->
        LET k == n[s][d] IN
        IF k = <<>> THEN k
        ELSE IF k[Len(k)] \subseteq P THEN SubSeq(k, 1, Len(k) - 1)
        ELSE [k EXCEPT ![Len(k)] = @ \ P]]]

\* The copies the trace says were never delivered leave the network: one
\* NetworkDropMessage step for each of them still in flight, taken together.  The line
\* before sent them, so each is in the newest bundle of its link.
DropLost ==
    /\ pending # {}
    /\ net' = WithoutNewest(net, pending)
    /\ faults' = [faults EXCEPT !.losses = @ + Cardinality(pending \cap InFlight)]
    /\ pending' = {}
    /\ UNCHANGED <<alive, done, achievers, tstate, owner, rstate, bids, coal, synced, links, near, l, Cost>>

\* The cost table of line 1; Demircf's Init reads no cost.
InitialCost == LineCost(1, DefaultCost)

\* The robots each robot's agent did not know when it started (the runtime builds an
\* agent with the robots present then, unless the mission needs the late ones too).
Unknown(r) == IF "unknown" \in DOMAIN Header THEN ToSet(Header.unknown[r]) ELSE {}

\* A robot knows of another only once it hears it: until then the other is, to it, as
\* one believed failed (SoleCandidate, RobotSuspectRobot); a message heals that belief.
InitialModels ==
    [r \in Robots |-> [q \in Robots |-> IF q \in Unknown(r) THEN "failed" ELSE Links!InitialRobotState]]

TraceInit ==
    /\ Core(InitialCost)!InitWith(InitialModels)
    /\ l = 1
    /\ pending = {}
    /\ Cost = InitialCost

TraceNext == MatchLine \/ DropLost

-----------------------------------------------------------------------------
(* What check-trace asks of TLC. *)

\* The spec actions of robot r enabled now under the cost table c, with their parameters.
TaskActionNames ==
    {"RobotSelectTask", "RobotDirectExecute", "RobotCloseAuction", "RobotYieldAuction",
     "RobotStartTask", "RobotSynchronizeCoalition", "RobotQueryLeader", "RobotAchieveTask",
     "RobotFindUnachievable", "RobotGiveUpDependent", "RobotAbandonTask", "RobotTakeOverTask", "RobotTimeoutTask",
     "RobotBroadcastExecuting", "RobotBroadcastLeaderInfo", "RobotRebroadcastAchieved"}

TaskActionEnabled(c, n, r, t) ==
    CASE n = "RobotSelectTask" -> ENABLED Core(c)!RobotSelectTask(r, t)
      [] n = "RobotDirectExecute" -> ENABLED Core(c)!RobotDirectExecute(r, t)
      [] n = "RobotCloseAuction" -> ENABLED Core(c)!RobotCloseAuction(r, t)
      [] n = "RobotYieldAuction" -> ENABLED Core(c)!RobotYieldAuction(r, t)
      [] n = "RobotStartTask" -> ENABLED Core(c)!RobotStartTask(r, t)
      [] n = "RobotSynchronizeCoalition" -> ENABLED Core(c)!RobotSynchronizeCoalition(r, t)
      [] n = "RobotQueryLeader" -> ENABLED Core(c)!RobotQueryLeader(r, t)
      [] n = "RobotAchieveTask" -> ENABLED Core(c)!RobotAchieveTask(r, t)
      [] n = "RobotFindUnachievable" -> ENABLED Core(c)!RobotFindUnachievable(r, t)
      [] n = "RobotGiveUpDependent" -> ENABLED Core(c)!RobotGiveUpDependent(r, t)
      [] n = "RobotAbandonTask" -> ENABLED Core(c)!RobotAbandonTask(r, t)
      [] n = "RobotTakeOverTask" -> ENABLED Core(c)!RobotTakeOverTask(r, t)
      [] n = "RobotTimeoutTask" -> ENABLED Core(c)!RobotTimeoutTask(r, t)
      [] n = "RobotBroadcastExecuting" -> ENABLED Core(c)!RobotBroadcastExecuting(r, t)
      [] n = "RobotBroadcastLeaderInfo" -> ENABLED Core(c)!RobotBroadcastLeaderInfo(r, t)
      [] n = "RobotRebroadcastAchieved" -> ENABLED Core(c)!RobotRebroadcastAchieved(r, t)

EnabledFor(c, r) ==
    {<<"RobotReceive", m.type, m.src, m.task>> : m \in {x \in Links!Heads(r) : ENABLED Core(c)!RobotReceive(r, x)}}
    \cup {p \in TaskActionNames \X Tasks : TaskActionEnabled(c, p[1], r, p[2])}
    \cup {<<"RobotSuspectRobot", q>> : q \in {x \in Robots : ENABLED Core(c)!RobotSuspectRobot(r, x)}}

\* Register 1 holds the deepest line reached: Len(TraceLines) + 1 when every line matched,
\* the first line no behaviour matches otherwise.
ASSUME TLCSet(1, 0)

\* CONSTRAINT: print each line reached for the first time, and at line ReportAt (a
\* second run, after a failure) what the line's robot could have done instead.
CONSTANT ReportAt

Progress ==
    /\ IF pending = {} /\ l > TLCGet(1)
       THEN TLCSet(1, l) /\ PrintT(<<"TRACE-REACHED", l>>)
       ELSE TRUE
    /\ IF pending = {} /\ l = ReportAt /\ InTrace(l)
       THEN LET r == Trace(l).robot IN
            /\ \E c \in {Cost} : PrintT(<<"TRACE-ENABLED", l, EnabledFor(c, r)>>)
            /\ PrintT(<<"TRACE-STATE", [tstate |-> tstate[r], owner |-> owner[r],
                        bids |-> bids[r], coal |-> coal[r], synced |-> synced[r],
                        inbox |-> [s \in Robots |-> net[s][r]]]>>)
       ELSE TRUE
=============================================================================
