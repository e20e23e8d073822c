--------------------------- MODULE DemircfBrigade ---------------------------
(***************************************************************************)
(* The frugal bucket brigade (§4.8.2): how robots spread the news that a   *)
(* task is achieved over a lossy radio without re-sending it for ever.     *)
(*                                                                         *)
(* Demircf.tla abstracts the brigade as a service: RobotRebroadcastAchieved *)
(* sends ACHIEVED to a live robot that does not believe the task achieved, *)
(* one copy in flight at a time.  This module is the protocol that         *)
(* delivers that service without reading other robots' minds:             *)
(*  - each robot keeps, per task it believes achieved, the robots it knows *)
(*    to believe it too (agreed), itself included;                         *)
(*  - an ACHIEVED copy names the sender's agreed set;                      *)
(*  - a robot re-sends a task only to robots outside its agreed set that   *)
(*    it does not believe failed;                                          *)
(*  - a copy that tells the receiver less than the receiver then knows is  *)
(*    answered with what it knows (the acknowledgement);                   *)
(*  - a WARNING that the task is achieved (Table 4.6 row 2) tells the      *)
(*    receiver that its sender agrees.                                     *)
(* Beliefs about failure follow Table 4.5 row 1: silence makes a robot     *)
(* believed failed, any copy or beacon from it makes it believed alive.    *)
(* Task beliefs other than "achieved" do not matter here, so a robot's     *)
(* task model is just the set of tasks it believes achieved.              *)
(*                                                                         *)
(* How it relates to Demircf.tla, whose RobotRebroadcastAchieved it        *)
(* implements (spec/README.md, "The bucket brigade"):                      *)
(*  - known[r] is Demircf's {t : tstate[r][t] = "achieved"} and failed[r]  *)
(*    its {q : rstate[r][q] = "failed"}; alive, msgs (the ACHIEVED and     *)
(*    WARNING copies only) and faults are Demircf's; agreed has no         *)
(*    counterpart there: it is what lets a robot know whom to send to.     *)
(*  - RobotAchieveTask is Demircf's RobotAchieveTask (its Achieve row:     *)
(*    ACHIEVED to all, naming the achiever).                               *)
(*  - RobotReceive is Demircf's RobotReceive of an ACHIEVED (the           *)
(*    RecvAchieved rows) or of a WARNING naming no holder                  *)
(*    (RecvWarningAchieved); its answer (Reply) is one more ACHIEVED that  *)
(*    Demircf's RobotRebroadcastAchieved stands for, and the runtime logs  *)
(*    it as a RobotRebroadcastAchieved line.                               *)
(*  - RobotRebroadcastAchieved is Demircf's RobotRebroadcastAchieved:      *)
(*    there to a live robot that does not believe the task achieved, here  *)
(*    to a robot outside agreed that the sender does not believe failed.   *)
(*  - RobotWarnAuctioneer is Demircf's RobotReceive of an AUCTION of a     *)
(*    task the receiver believes achieved (the achieved/RecvAuction row:   *)
(*    WARNING to the sender); the AUCTION is left to the environment.      *)
(*  - RobotSuspectRobot is Demircf's RobotSuspectRobot (Silence);          *)
(*    RobotHearRobot is the robot-model step of any copy Demircf's         *)
(*    RobotReceive takes from q (Table 4.6 row 1), and of a beacon;        *)
(*    NetworkDropMessage and RobotCrash are Demircf's.                     *)
(*  - LiveRobotsAgree is Demircf's LiveRobotsAgree over known; with        *)
(*    BrigadeQuiet it is the service Demircf's Fairness assumes of         *)
(*    WF_vars(RobotRebroadcastAchieved): a live robot that does not know   *)
(*    is eventually sent a copy, and the sending stops.                    *)
(***************************************************************************)
EXTENDS Naturals, FiniteSets

CONSTANTS
    Robots,             \* robot ids
    Tasks,              \* task ids
    Executors,          \* [Tasks -> SUBSET Robots]: the robots that may achieve each task
    MaxLosses, MaxDuplicates, MaxCrashes, MaxFalseSuspicions, MaxWarnings

ASSUME ExecutorsAssumption == Executors \in [Tasks -> SUBSET Robots]
ASSUME BudgetAssumption ==
    {MaxLosses, MaxDuplicates, MaxCrashes, MaxFalseSuspicions, MaxWarnings} \subseteq Nat

BrigadeMsgTypes == {"ACHIEVED", "WARNING"}

Messages == [type : BrigadeMsgTypes, src : Robots, dst : Robots, task : Tasks, arg : SUBSET Robots]

VARIABLES
    alive,      \* world: [Robots -> BOOLEAN]
    known,      \* belief: [Robots -> SUBSET Tasks], the tasks the robot believes achieved
    agreed,     \* belief: [Robots -> [Tasks -> SUBSET Robots]], robots known to believe it
    failed,     \* belief: [Robots -> SUBSET Robots], robots believed failed
    msgs,       \* network: SUBSET Messages, copies in flight
    faults      \* aux: budgets used

vars == <<alive, known, agreed, failed, msgs, faults>>

TypeOK ==
    /\ alive \in [Robots -> BOOLEAN]
    /\ known \in [Robots -> SUBSET Tasks]
    /\ agreed \in [Robots -> [Tasks -> SUBSET Robots]]
    /\ failed \in [Robots -> SUBSET Robots]
    /\ msgs \subseteq Messages
    /\ faults \in [losses : 0..MaxLosses, dups : 0..MaxDuplicates, crashes : 0..MaxCrashes,
                   suspicions : 0..MaxFalseSuspicions, warnings : 0..MaxWarnings]

Others(r) == Robots \ {r}
Msg(ty, s, d, t, a) == [type |-> ty, src |-> s, dst |-> d, task |-> t, arg |-> a]

\* The network holds one copy per (type, sender, receiver, task): a newer copy supersedes
\* the older one still in flight (spec/README.md, "The bucket brigade", argues why
\* this hides no behaviour: a newer copy tells all an older one tells).  As in
\* Demircf.tla (Carried), a copy to a crashed robot is dropped: it would never arrive.
Slot(m) == <<m.type, m.src, m.dst, m.task>>
Post(M, C) == LET D == {c \in C : alive[c.dst]} IN {m \in M : \A c \in D : Slot(m) # Slot(c)} \cup D

Init ==
    /\ alive = [r \in Robots |-> TRUE]
    /\ known = [r \in Robots |-> {}]
    /\ agreed = [r \in Robots |-> [t \in Tasks |-> {}]]
    /\ failed = [r \in Robots |-> {}]
    /\ msgs = {}
    /\ faults = [losses |-> 0, dups |-> 0, crashes |-> 0, suspicions |-> 0, warnings |-> 0]

-----------------------------------------------------------------------------
(* Robot actions *)

\* ACTION: an executor achieves t and tells every other robot (the Achieve row of
\* DemircfTaskFSM: ACHIEVED to "all", naming itself).
RobotAchieveTask(r, t) ==
    /\ alive[r] /\ r \in Executors[t] /\ t \notin known[r]
    /\ known' = [known EXCEPT ![r] = @ \cup {t}]
    /\ agreed' = [agreed EXCEPT ![r][t] = {r}]
    /\ msgs' = Post(msgs, {Msg("ACHIEVED", r, q, t, {r}) : q \in Others(r)})
    /\ UNCHANGED <<alive, failed, faults>>

\* Whom an ACHIEVED or a WARNING that t is achieved tells r agrees: its sender, and the
\* robots an ACHIEVED names.
Told(m) == IF m.type = "ACHIEVED" THEN {m.src} \cup m.arg ELSE {m.src}

\* An ACHIEVED that tells r less than r knows after it is answered with what r knows.
Reply(r, m, k) == IF m.type = "ACHIEVED" /\ k # m.arg THEN {Msg("ACHIEVED", r, m.src, m.task, k)} ELSE {}

\* ACTION: r handles a copy: it believes the task achieved, merges whom it is told agrees,
\* answers if the copy told less than it knows, and believes the sender alive.  A copy
\* may stay in flight to be delivered again (duplication) while the budget lasts.
RobotReceive(r, m) ==
    /\ m \in msgs /\ m.dst = r /\ alive[r]
    /\ LET k == agreed[r][m.task] \cup {r} \cup Told(m) IN
       /\ known' = [known EXCEPT ![r] = @ \cup {m.task}]
       /\ agreed' = [agreed EXCEPT ![r][m.task] = k]
       /\ failed' = [failed EXCEPT ![r] = @ \ {m.src}]
       /\ \E keep \in IF faults.dups < MaxDuplicates THEN BOOLEAN ELSE {FALSE} :
             /\ msgs' = Post(IF keep THEN msgs ELSE msgs \ {m}, Reply(r, m, k))
             /\ faults' = IF keep THEN [faults EXCEPT !.dups = @ + 1] ELSE faults
    /\ UNCHANGED alive

\* ACTION: the brigade's periodic re-send: t to a robot r does not know to agree and does
\* not believe failed, unless that very copy is still in flight.
RobotRebroadcastAchieved(r, t) ==
    /\ alive[r] /\ t \in known[r]
    /\ \E q \in Others(r) \ (agreed[r][t] \cup failed[r]) :
         /\ Msg("ACHIEVED", r, q, t, agreed[r][t]) \notin msgs
         /\ msgs' = Post(msgs, {Msg("ACHIEVED", r, q, t, agreed[r][t])})
    /\ UNCHANGED <<alive, known, agreed, failed, faults>>

\* ACTION: r answers q's AUCTION of a task r believes achieved with a WARNING naming no
\* holder (Table 4.6 row 2); q's AUCTION is the environment here, within a budget.
RobotWarnAuctioneer(r, q, t) ==
    /\ alive[r] /\ alive[q] /\ q # r /\ t \in known[r] /\ t \notin known[q]
    /\ faults.warnings < MaxWarnings
    /\ msgs' = Post(msgs, {Msg("WARNING", r, q, t, {})})
    /\ faults' = [faults EXCEPT !.warnings = @ + 1]
    /\ UNCHANGED <<alive, known, agreed, failed>>

\* ACTION: r has not heard from q past the silence threshold (Table 4.5 row 1); a live q
\* is suspected only within the budget of false suspicions.
RobotSuspectRobot(r, q) ==
    /\ alive[r] /\ q # r /\ q \notin failed[r]
    /\ \/ ~alive[q] /\ UNCHANGED faults
       \/ alive[q] /\ faults.suspicions < MaxFalseSuspicions
          /\ faults' = [faults EXCEPT !.suspicions = @ + 1]
    /\ failed' = [failed EXCEPT ![r] = @ \cup {q}]
    /\ UNCHANGED <<alive, known, agreed, msgs>>

\* ACTION: a beacon or any other copy of a live q reaches r, which believes q alive again
\* (Table 4.6 row 1; the copies of the rest of the protocol, abstracted).
RobotHearRobot(r, q) ==
    /\ alive[r] /\ alive[q] /\ q \in failed[r]
    /\ failed' = [failed EXCEPT ![r] = @ \ {q}]
    /\ UNCHANGED <<alive, known, agreed, msgs, faults>>

-----------------------------------------------------------------------------
(* Environment actions: faults *)

\* ACTION: the radio loses one copy.
NetworkDropMessage(m) ==
    /\ m \in msgs /\ faults.losses < MaxLosses
    /\ msgs' = msgs \ {m}
    /\ faults' = [faults EXCEPT !.losses = @ + 1]
    /\ UNCHANGED <<alive, known, agreed, failed>>

\* ACTION: a robot crashes (fail-stop); the copies in flight to it are gone.
RobotCrash(r) ==
    /\ alive[r] /\ faults.crashes < MaxCrashes
    /\ alive' = [alive EXCEPT ![r] = FALSE]
    /\ faults' = [faults EXCEPT !.crashes = @ + 1]
    /\ msgs' = {m \in msgs : m.dst # r}
    /\ UNCHANGED <<known, agreed, failed>>

Next ==
    \/ \E r \in Robots, t \in Tasks : RobotAchieveTask(r, t) \/ RobotRebroadcastAchieved(r, t)
    \/ \E m \in msgs : RobotReceive(m.dst, m) \/ NetworkDropMessage(m)
    \/ \E r, q \in Robots, t \in Tasks : RobotWarnAuctioneer(r, q, t)
    \/ \E r, q \in Robots : RobotSuspectRobot(r, q) \/ RobotHearRobot(r, q)
    \/ \E r \in Robots : RobotCrash(r)

\* Every copy to a live robot is eventually delivered (drops are bounded), the brigade
\* re-sends while it has something to send, a crash is eventually suspected and a live
\* robot is eventually heard again.  Achieving, warning and faults are never forced.
RobotReceiveCopy(r, s, t, ty) ==
    \E m \in msgs : m.src = s /\ m.task = t /\ m.type = ty /\ RobotReceive(r, m)
RobotSuspectCrashed(r, q) == ~alive[q] /\ RobotSuspectRobot(r, q)

Fairness ==
    /\ \A r \in Robots, t \in Tasks : WF_vars(RobotRebroadcastAchieved(r, t))
    /\ \A r \in Robots, s \in Robots, t \in Tasks, ty \in BrigadeMsgTypes :
         WF_vars(RobotReceiveCopy(r, s, t, ty))
    /\ \A r, q \in Robots : WF_vars(RobotSuspectCrashed(r, q)) /\ WF_vars(RobotHearRobot(r, q))

Spec == Init /\ [][Next]_vars
LivenessSpec == Spec /\ Fairness

-----------------------------------------------------------------------------
(* Properties *)

\* INV: the brigade's knowledge is true: a robot knows others to agree only about a task
\* it believes achieved, and every robot it knows to agree does.
AgreedIsTrue ==
    \A r \in Robots, t \in Tasks :
        /\ agreed[r][t] # {} => t \in known[r] /\ r \in agreed[r][t]
        /\ \A q \in agreed[r][t] : t \in known[q]

\* INV: only achieved tasks are believed achieved (an ACHIEVED names a task some executor
\* believes achieved).
KnownWasAchieved == \A r \in Robots : \A t \in known[r] : \E e \in Executors[t] : t \in known[e]

\* PROPERTY: beliefs and knowledge only grow.
KnowledgeGrows ==
    [][\A r \in Robots : known[r] \subseteq known'[r] /\ \A t \in Tasks : agreed[r][t] \subseteq agreed'[r][t]]_vars

AgreeOnAchieved == \A r, q \in Robots : alive[r] /\ alive[q] => known[r] = known[q]

\* LIVENESS: all live robots eventually agree, for good, on the achieved tasks.
LiveRobotsAgree == <>[]AgreeOnAchieved

\* The brigade has nothing left to send: no ACHIEVED to a live robot is in flight and
\* every live robot knows, of each task it believes achieved, that every robot it does
\* not believe failed agrees.
Quiet ==
    /\ ~\E m \in msgs : m.type = "ACHIEVED"
    /\ \A r \in Robots : alive[r] => \A t \in known[r] : Others(r) \ agreed[r][t] \subseteq failed[r]

\* LIVENESS: the brigade goes quiet for good: the radio is not spent on ACHIEVED for ever.
BrigadeQuiet == <>[]Quiet
=============================================================================
