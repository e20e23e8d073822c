------------------------- MODULE DemircfProperties -------------------------
(***************************************************************************)
(* What is claimed of Demircf (spec/README.md, "Properties"): the safety   *)
(* invariants (INV), the action properties (PROPERTY) and the liveness     *)
(* properties (LIVENESS), which hold under Fairness (LivenessSpec).  The   *)
(* models (MCDemircf, models/*.cfg) name which of them each model checks.  *)
(***************************************************************************)
EXTENDS Demircf

\* The tasks each invariant is about, named once (constants, which TLC evaluates once):
\* the invariants then skip the tasks they say nothing of (model b without faults, on one
\* core: 20.7 -> 19.3 s, the same states; g, the largest model of make check: 178 -> 171 s).
DependentTasks == {t \in Tasks : HardDeps[t] # {}}
IncapableTasks == [r \in Robots |-> {t \in Tasks : ~Capable(r, t)}]
MultiRobotTasks == {t \in Tasks : ReqNo[t] > 1}
TaskMsgTypes == [t \in Tasks |-> TypesAbout(t)]

-----------------------------------------------------------------------------
(* Safety invariants *)

\* INV: a robot believes a task achieved only if it really is.
BelievedAchievedIsDone == \A t \in Tasks : done[t] \/ \A r \in Robots : tstate[r][t] # "achieved"

\* INV: at most one of auctioneer / coalition leader / coalition member per robot (§4.6.3).
OneExclusiveRole ==
    \A r \in Robots : Cardinality({t \in Tasks : tstate[r][t] \in ExclusiveTaskStates}) <= 1

\* INV: nobody starts a task before its hard predecessors are really achieved.
HardDepsBeforeExecution ==
    \A t \in DependentTasks : (\E h \in HardDeps[t] : ~done[h]) =>
        \A r \in Robots : tstate[r][t] \notin {"self_inexec_wait_sync", "self_inexec"}

\* INV: a robot only works on a task it has the capabilities for.
ExecutorsCapable == \A r \in Robots : \A t \in IncapableTasks[r] : tstate[r][t] \notin ExecutionTaskStates

\* INV: a multi-robot task is achieved only while reqno robots execute it together.
JointAchievement == \A t \in Tasks : done[t] => Cardinality(achievers[t]) >= ReqNo[t]

\* INV: a coalition robot executes only after hearing its partners' synchronization.
SyncBeforeJointExecution ==
    \A r \in Robots, t \in MultiRobotTasks :
        tstate[r][t] = "self_inexec" =>
            IF owner[r][t] = r THEN Partners(r) \subseteq synced[r] ELSE owner[r][t] \in coal[r]

\* INV: a robot committed to a task (awarded, waiting or executing) for another robot has
\* that holder in its coalition (AdoptAward, AdoptTeam and AdoptJoin put it there, and
\* ClearCoalition comes only with leaving the execution states).  So HolderRival's
\* `owner[r][t]` adds nothing to `coal[r]` wherever HolderCheaper is read, and the mutant
\* that drops it is equivalent (spec/README.md, "Equivalent mutants").
HolderInCoalition ==
    \A r \in Robots, t \in Tasks :
        tstate[r][t] \in ExecutionTaskStates /\ owner[r][t] # r => owner[r][t] \in coal[r]

\* INV: copies about a single-robot task are of no coalition type (TypesAbout).
CopiesOfTheirTaskTypes == \A m \in InFlight : m.type \in TaskMsgTypes[m.task]

\* INV: no copy in flight is to or from a crashed robot (Carried, RobotCrash).
CopiesBetweenLiveRobots == \A m \in InFlight : alive[m.src] /\ alive[m.dst]

\* INV: LinkWaiting is exactly the enabledness of a delivery from the link (FairLink):
\* ENABLED <<RobotReceiveFrom(r, s)>>_vars <=> LinkWaiting(r, s) for every link, put copy
\* by copy of the head bundle (ENABLED of an \E is the \E of the ENABLEDs).
DeliveryEnabledExact ==
    \A r \in Robots : \A s \in Others(r) :
        LinkWaiting(r, s) <=> /\ net[s][r] # <<>>
                              /\ \A m \in net[s][r][1] : ENABLED <<RobotReceive(r, m)>>_vars

\* PROPERTY: every delivery step is a LinkLeaves step (FairLink), copy by copy.
DeliveryStepsLeave ==
    [][\A r \in Robots : \A m \in Heads(r) : RobotReceive(r, m) => LinkLeaves(r, m.src)]_vars

\* The copy m leaves the head bundle of its link in this step (by delivery, by a loss or
\* by a crash at either end); only a duplicated delivery keeps it there.
HeadLeaves(m) ==
    LET l == net[m.src][m.dst]
        l2 == net'[m.src][m.dst]
    IN /\ l # <<>> /\ m \in l[1]
       /\ IF l[1] = {m} THEN l2 = Tail(l)
          ELSE l2 # <<>> /\ l2[1] = l[1] \ {m} /\ Tail(l2) = Tail(l)

\* The copies at the heads of all links.
AllHeads == UNION {Heads(d) : d \in Robots}

Safety ==
    /\ TypeOK /\ BelievedAchievedIsDone /\ OneExclusiveRole /\ HardDepsBeforeExecution
    /\ ExecutorsCapable /\ JointAchievement /\ SyncBeforeJointExecution

-----------------------------------------------------------------------------
(* Action properties *)

\* PROPERTY: achieved is absorbing, in the world and in every belief.
AchievedIsAbsorbing ==
    [][\A t \in Tasks : /\ done[t] => done'[t]
                        /\ \A r \in Robots : tstate[r][t] = "achieved" => tstate'[r][t] = "achieved"]_vars

\* PROPERTY: Table 4.4 row 4 at the step it applies: a robot executing a single-robot
\* task that is delivered an EXECUTING from a cheaper robot outside its coalition stops
\* executing it in that step.  (A copy leaves the head of its link by delivery, by a loss,
\* which spends the budget, or by a crash at either end; a duplicated delivery keeps the
\* copy and is not judged here.)
CostlierExecutorYields ==
    [][\A m \in AllHeads :
         (/\ m.type = "EXECUTING" /\ HeadLeaves(m) /\ faults'.losses = faults.losses
          /\ alive'[m.src] /\ alive'[m.dst] /\ ReqNo[m.task] = 1 /\ tstate[m.dst][m.task] = "self_inexec"
          /\ Cost[m.src][m.task] < Cost[m.dst][m.task] /\ m.src \notin coal[m.dst])
         => tstate'[m.dst][m.task] # "self_inexec"]_vars

\* PROPERTY: coalition maintenance (§4.7): a robot working on a multi-robot task that is
\* delivered an EXECUTING sent on behalf of its own leader (the holder the copy names)
\* does not leave for others_inexec in that step.  A member does not know its fellow
\* members, and without this a coalition of three broke itself up (finding 3).
TeammatesAreNotRivals ==
    [][\A m \in AllHeads :
         (/\ m.type = "EXECUTING" /\ HeadLeaves(m) /\ faults'.losses = faults.losses
          /\ alive'[m.src] /\ alive'[m.dst] /\ ReqNo[m.task] > 1 /\ m.arg # {}
          /\ tstate[m.dst][m.task] \in ExecutionTaskStates
          /\ owner[m.dst][m.task] \in Robots /\ Holder(m) = owner[m.dst][m.task])
         => tstate'[m.dst][m.task] # "others_inexec"]_vars

\* PROPERTY: coalition maintenance (§4.7, HolderRival): a robot working on a multi-robot
\* task that is delivered a WARNING naming its own leader or a member of its coalition as
\* the holder (a stale one, sent while both auctioned) does not leave for others_inexec in
\* that step: the coalition they formed since is not broken by it.
WarnedTeammatesStay ==
    [][\A m \in AllHeads :
         (/\ m.type = "WARNING" /\ m.arg # {} /\ HeadLeaves(m) /\ faults'.losses = faults.losses
          /\ alive'[m.src] /\ alive'[m.dst] /\ ReqNo[m.task] > 1
          /\ tstate[m.dst][m.task] \in ExecutionTaskStates
          /\ Holder(m) \in coal[m.dst] \cup {owner[m.dst][m.task]})
         => tstate'[m.dst][m.task] # "others_inexec"]_vars
\* PROPERTY: task switching goes to a cheaper robot (§4.4): a robot that believed another
\* robot executes a task starts executing it itself only when it is cheaper than that one.
TakeoversGoCheaper ==
    [][\A r \in Robots, t \in Tasks :
         (tstate[r][t] = "others_inexec" /\ tstate'[r][t] = "self_inexec")
            => owner[r][t] \in Robots /\ Cost[r][t] < Cost[owner[r][t]][t]]_vars

-----------------------------------------------------------------------------
(* Liveness *)

\* A task can still be achieved: it is traversable, and enough live robots of one group
\* joined by the radio can do it and each of its hard predecessors (issue 27: liveness
\* relative to connectivity; with every pair in range, enough live robots).
RECURSIVE HardPreds(_)
HardPreds(t) == HardDeps[t] \cup UNION {HardPreds(h) : h \in HardDeps[t]}
\* The live robots r is joined to by a path of live robots that hear each other
\* (Hears: in range, or met at a task's location), r included.
Joined(r) ==
    LET Reach[n \in 0 .. Cardinality(Robots)] ==
          IF n = 0 THEN {r}
          ELSE Reach[n - 1] \cup {q \in Robots : alive[q] /\ \E p \in Reach[n - 1] : Hears(p, q)}
    IN Reach[Cardinality(Robots)]
\* The groups of live robots so joined; every live robot is in one of them (all live
\* robots, in a model where every pair is in range).
Groups ==
    IF FullRange THEN {{x \in Robots : alive[x]}} ELSE {Joined(r) : r \in {x \in Robots : alive[x]}}
\* t can be done by the group G: it is traversable and enough robots of G can do it.
DoableBy(t, G) == t \notin Untraversable /\ Cardinality({r \in G : Capable(r, t)}) >= ReqNo[t]
Achievable(t) == \E G \in Groups : DoableBy(t, G) /\ \A h \in HardPreds(t) : DoableBy(h, G)

\* Two live robots execute the same single-robot task.
ParallelExecution(t) ==
    ReqNo[t] = 1 /\ Cardinality({r \in Robots : alive[r] /\ tstate[r][t] = "self_inexec"}) > 1

\* Joined live robots agree on the achieved tasks (with full range, all live robots).
AgreeOnAchieved ==
    \A r, q \in Robots : (alive[r] /\ alive[q] /\ (FullRange \/ Hears(r, q) \/ q \in Joined(r))) =>
        \A t \in Tasks : (tstate[r][t] = "achieved") <=> (tstate[q][t] = "achieved")

\* LIVENESS: every achievable task is eventually achieved.
AchievableTasksAchieved == \A t \in Tasks : <>(done[t] \/ ~Achievable(t))

\* LIVENESS: parallel executions of a single-robot task are transient (Table 4.4 row 4).
ParallelExecutionTransient == \A t \in Tasks : ParallelExecution(t) ~> ~ParallelExecution(t)

\* LIVENESS: joined live robots eventually agree, for good, on the achieved tasks.
LiveRobotsAgree == <>[]AgreeOnAchieved

\* The team has settled: the live robots agree on the achieved tasks, every task that
\* can still be achieved is, no live robot holds a role in one that can (auctioneer,
\* awarded, leader, member), none is committed to one that can no longer be achieved,
\* and none leaves open a task whose hard predecessor it believes unachievable.
Settled ==
    /\ AgreeOnAchieved
    /\ \A t \in Tasks : done[t] \/ ~Achievable(t)
    /\ \A r \in Robots, t \in Tasks :
         alive[r] => tstate[r][t] \notin IF Achievable(t) THEN ExclusiveTaskStates ELSE ExecutionTaskStates
    /\ \A r \in Robots, t \in Tasks :
         alive[r] /\ (\E p \in HardDeps[t] : tstate[r][p] = "unachievable") => tstate[r][t] = "unachievable"

\* LIVENESS: the team settles for good.  Settles implies AchievableTasksAchieved,
\* LiveRobotsAgree, ParallelExecutionTransient and CommitmentsEnd, and AuctionsClose
\* for every task that stays achievable (spec/README.md, "Properties"); TLC checks it as
\* one branch, where those five take one branch per robot and task each.
Settles == <>[]Settled

\* LIVENESS: every auction of a live auctioneer closes (§4.6.1).
AuctionsClose ==
    \A r \in Robots, t \in Tasks :
        tstate[r][t] = "self_auctioned" ~> (~alive[r] \/ tstate[r][t] # "self_auctioned")

\* LIVENESS: no live robot stays committed to a task for ever: it achieves it, finds it
\* unachievable, yields it or leaves its coalition.
CommitmentsEnd ==
    \A r \in Robots, t \in Tasks :
        tstate[r][t] \in ExecutionTaskStates ~> (~alive[r] \/ tstate[r][t] \notin ExecutionTaskStates)

=============================================================================
