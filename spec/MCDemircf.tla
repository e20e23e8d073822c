----------------------------- MODULE MCDemircf -----------------------------
(***************************************************************************)
(* Checking scaffolding: the constants of the models in models/*.cfg.      *)
(* Robots and tasks are strings so TLC and tla-checker read the same cfg.  *)
(* Each model picks its constants with `Name <- MC_x_Name` substitutions.  *)
(***************************************************************************)
EXTENDS DemircfProperties

\* The "sometimes" checks: each is an invariant that must be VIOLATED (the goal is reachable).
NeverAchieved == ~\E t \in Tasks : done[t]
NeverCoalitionAchieves == ~\E t \in Tasks : ReqNo[t] > 1 /\ done[t]
NeverCoalitionAchievesAfterLoss == ~(faults.losses > 0 /\ \E t \in Tasks : ReqNo[t] > 1 /\ done[t])
NeverAchievedAfterCrash ==
    ~\E r \in Robots, t \in Tasks :
        ~alive[r] /\ tstate[r][t] \in ExecutionTaskStates /\ done[t] /\ r \notin achievers[t]
NeverFalseFailureRepaired ==
    ~(faults.suspicions > 0 /\ \A r, q \in Robots : alive[r] /\ alive[q] => rstate[r][q] # "failed")
NeverParallelExecution == ~\E t \in Tasks : ParallelExecution(t)
NeverMemberJoins == ~\E m \in InFlight : m.type = "JOIN_ACCEPT"
NeverUnachievableFound == ~\E r \in Robots, t \in Tasks : tstate[r][t] = "unachievable"
NeverDirectExecution ==
    ~\E r \in Robots, t \in Tasks : tstate[r][t] = "self_inexec" /\ ReqNo[t] = 1 /\ bids[r] = {}
                                     /\ \A q \in Others(r) : tstate[q][t] # "others_auctioned"
NeverAbandonRecovered == ~(faults.abandons > 0 /\ \E t \in Tasks : done[t])
NeverTakenOverAchieved ==
    ~(faults.takeovers > 0 /\ \E t \in Tasks : done[t] /\ achievers[t] = {Cheapest(Robots, t)})
NeverMissionComplete == ~\A t \in Tasks : done[t] \/ ~Achievable(t)

\* A robot in an execution state is delivered a WARNING that names, as the holder, a
\* partner of its coalition that is cheaper than it and not its leader: the one case
\* where HolderRival's coal[r] alone keeps the coalition (model f_joiner_rival).
NeverWarnedOfCheaperPartner ==
    ~\E m \in AllHeads :
        /\ m.type = "WARNING" /\ m.arg # {} /\ tstate[m.dst][m.task] \in ExecutionTaskStates
        /\ Holder(m) \in Partners(m.dst) \ {owner[m.dst][m.task]}
        /\ Cost[Holder(m)][m.task] < Cost[m.dst][m.task]

NeverLeaderStartsAlone ==
    ~\E r \in Robots, t \in Tasks : ReqNo[t] > 1 /\ owner[r][t] = r /\ tstate[r][t] = "self_inexec"

\* VIEW of every model: a robot's model of another robot matters to the protocol only
\* as "failed or not" (SoleCandidate, RobotSuspectRobot, RobotBroadcastExecuting), and
\* RobotStep preserves that quotient, so states that differ only in idle / executing /
\* auctioneer beliefs are bisimilar and explored once.  Every predicate of Fairness and
\* of the properties reads the view only, so the liveness jobs run on it too
\* (spec/README.md, "Liveness on the quotient"; tests/test_spec_view.py).
ModelView ==
    <<alive, done, achievers, tstate, owner,
      [r \in Robots |-> [q \in Robots |-> rstate[r][q] = "failed"]],
      bids, coal, synced, net, faults>>

\* The view leaves links and near out: in a model where every pair is in range (InRange
\* by default, FullRange) no link changes and Hears is always true, so nothing reads them
\* but NearAfter, and states that differ only there are bisimilar.  VIEW of the models
\* with limited range (models l_*), which read them:
RadioView == <<ModelView, links, near>>

\* VIEW of the models with a crash among three robots: ModelView with the own variables
\* of a crashed robot erased.  A crashed robot takes no step and its variables freeze
\* (CrashedRobotsFrozen), and no step reads them but behind ~alive (tests/test_spec_view.py),
\* so states that differ only there are bisimilar; each invariant of those models reads
\* a robot's variables only in a way a freeze keeps true (spec/README.md, "Crashed
\* robots in the view").  For safety only: liveness jobs keep ModelView.
CrashView ==
    LET Live(f) == [r \in Robots |-> IF alive[r] THEN f[r] ELSE "crashed"]
    IN <<alive, done, achievers, Live(tstate), Live(owner),
         Live([r \in Robots |-> [q \in Robots |-> rstate[r][q] = "failed"]]),
         Live(bids), Live(coal), Live(synced), net, faults>>

\* PROPERTY of the models under CrashView: a crashed robot's own variables never change
\* (its models of the others as failed-or-not, all the views keep of them).
CrashedRobotsFrozen ==
    [][\A r \in Robots :
         ~alive[r] => /\ tstate'[r] = tstate[r] /\ owner'[r] = owner[r]
                      /\ bids'[r] = bids[r] /\ coal'[r] = coal[r] /\ synced'[r] = synced[r]
                      /\ \A q \in Robots : (rstate'[r][q] = "failed") = (rstate[r][q] = "failed")]_vars

\* ModelView with robots and tasks renamed by P (a permutation of the robot and task ids,
\* NoRobot fixed): the view of the state in which robot P[r] plays r and task P[t] plays t.
Renamed(P) ==
    <<[r \in Robots |-> alive[P[r]]], [t \in Tasks |-> done[P[t]]],
      [t \in Tasks |-> {P[x] : x \in achievers[P[t]]}],
      [r \in Robots |-> [t \in Tasks |-> tstate[P[r]][P[t]]]],
      [r \in Robots |-> [t \in Tasks |-> P[owner[P[r]][P[t]]]]],
      [r \in Robots |-> [q \in Robots |-> rstate[P[r]][P[q]] = "failed"]],
      [r \in Robots |-> {P[x] : x \in bids[P[r]]}],
      [r \in Robots |-> {P[x] : x \in coal[P[r]]}],
      [r \in Robots |-> {P[x] : x \in synced[P[r]]}],
      [s \in Robots |-> [d \in Robots |->
         LET l == net[P[s]][P[d]] IN
         [i \in DOMAIN l |-> {[type |-> m.type, src |-> P[m.src], dst |-> P[m.dst], task |-> P[m.task],
                               arg |-> {P[x] : x \in m.arg}] : m \in l[i]}]]],
      faults>>

\* VIEW of model a2 (spec/README.md, "Symmetry of model a2"): swapping r1 with r2 and t1
\* with t2 at once maps the model onto itself (each task's cheaper robot is the other
\* task's costlier one, and soft dependencies gate nothing), so a state and its swap are
\* explored once: the view is the pair of their views.
A2Ids == {"r1", "r2", "t1", "t2", NoRobot}
A2Swap == [x \in A2Ids |-> CASE x = "r1" -> "r2" [] x = "r2" -> "r1"
                              [] x = "t1" -> "t2" [] x = "t2" -> "t1" [] OTHER -> x]
A2View == {ModelView, Renamed(A2Swap)}

\* INV of model a2: Renamed is a faithful renaming (with the identity it is ModelView).
RenamedIsModelView == Renamed([x \in A2Ids |-> x]) = ModelView

\* Bounds on the copies in flight, for the models too large to explore without one (see
\* spec/README.md, "Bounded models"): a state with more copies in flight is not explored.
RECURSIVE CopiesOn(_)
CopiesOn(L) == IF L = {} THEN 0
               ELSE LET x == CHOOSE y \in L : TRUE IN LinkSize(net, x[1], x[2]) + CopiesOn(L \ {x})
CopiesInFlight == CopiesOn(Robots \X Robots)
InFlight3 == CopiesInFlight <= 3
InFlight4 == CopiesInFlight <= 4
InFlight5 == CopiesInFlight <= 5
InFlight6 == CopiesInFlight <= 6

(***************************************************************************)
(* Guides: state constraints that steer a breadth-first search towards a   *)
(* deep goal.  A guided search only prunes, so the goal state it reports   *)
(* is reachable in the unguided model too; the counterexample is the      *)
(* witness trace.  Each names the robots and tasks of model b.             *)
(***************************************************************************)

\* r1 alone announces t1; t2 waits.
GuideOneAuctioneer ==
    /\ \A r \in Robots : tstate[r]["t2"] = "available"
    /\ \A r \in Robots \ {"r1"} : tstate[r]["t1"] # "self_auctioned"

\* GuideOneAuctioneer, with no faults.
GuideCoalition == faults.losses = 0 /\ faults.crashes = 0 /\ GuideOneAuctioneer

\* GuideOneAuctioneer, and the radio may lose a copy (so r2 may miss the award).
GuideJoin == faults.crashes = 0 /\ GuideOneAuctioneer

\* GuideOneAuctioneer, and r2 crashes once awarded t1, before t1 is achieved: the
\* leader must notice, drop the coalition and re-form it with r3.
GuideCrashRecovery ==
    /\ faults.losses = 0 /\ alive["r1"] /\ alive["r3"]
    /\ ~alive["r2"] => tstate["r2"]["t1"] = "awarded"
    /\ alive["r2"] => ~done["t1"]
    /\ GuideOneAuctioneer

\* Model f with two early timeouts (costs r3 1, r1 2, r2 3), steered to a coalition that
\* r3 joins and then leaves while its leader r1 still counts it in: the one place where
\* HolderRival's coal[r] keeps a coalition (spec/README.md, "A guided model"; the mutant
\* holder_rival_ignores_coalition).  A guide only prunes: every behaviour it keeps is one
\* of the unguided model's.  The story it keeps:
\*  - nobody but r1 auctions or times out to uncertain until r3 is in r1's coalition, and
\*    r2 never does (r1 leads r2, r3 joins in r2's place, then may auction t1 itself);
\*  - the first early timeout is the close of r1's auction (r1 then has a coalition and
\*    stays in it, as its leader, or is driven out to others_inexec), the second the
\*    close of r3's with r2 (r3 then leads r2);
\*  - r2 works only for r1, r3 only as the leader of its own award, short of starting;
\*  - t1 is not achieved.
GuideJoinerRival ==
    /\ ~done["t1"]
    /\ tstate["r1"]["t1"] # "uncertain"
    /\ tstate["r2"]["t1"] \notin {"self_auctioned", "uncertain"}
    /\ tstate["r3"]["t1"] \in {"self_auctioned", "uncertain"} => "r3" \in coal["r1"]
    /\ faults.early = 1 => coal["r1"] # {}
    /\ faults.early = 2 => coal["r3"] = {"r2", "r3"}
    /\ faults.early > 0 => tstate["r1"]["t1"] \in ExecutionTaskStates \cup {"others_inexec"}
    /\ coal["r1"] # {} => tstate["r1"]["t1"] \in ExecutionTaskStates /\ owner["r1"]["t1"] = "r1"
    /\ tstate["r2"]["t1"] \in ExecutionTaskStates => owner["r2"]["t1"] = "r1"
    /\ tstate["r3"]["t1"] \in ExecutionTaskStates =>
          tstate["r3"]["t1"] = "awarded" /\ owner["r3"]["t1"] = "r3"

\* ---- model a: 2 robots, 3 single-robot tasks, t3 hard-depends on t1, t2 soft on t1; loss ----
MC_a_Robots == {"r1", "r2"}
MC_a_Tasks == {"t1", "t2", "t3"}
MC_a_Caps == {"BUMPER"}
MC_a_RobotCaps == [r \in MC_a_Robots |-> {"BUMPER"}]
MC_a_ReqCap == [t \in MC_a_Tasks |-> {"BUMPER"}]
MC_a_ReqNo == [t \in MC_a_Tasks |-> 1]
MC_a_HardDeps == [t \in MC_a_Tasks |-> IF t = "t3" THEN {"t1"} ELSE {}]
MC_a_SoftDeps == [t \in MC_a_Tasks |-> IF t = "t2" THEN {"t1"} ELSE {}]
MC_a_Cost == [r \in MC_a_Robots |-> [t \in MC_a_Tasks |->
                 CASE r = "r1" /\ t = "t1" -> 1 [] r = "r2" /\ t = "t1" -> 4
                   [] r = "r1" /\ t = "t2" -> 5 [] r = "r2" /\ t = "t2" -> 2
                   [] r = "r1" /\ t = "t3" -> 3 [] r = "r2" /\ t = "t3" -> 6]]

\* ---- model b: 3 robots; t1 needs a 2-robot coalition, t2 (one robot) hard-depends on t1 ----
MC_b_Robots == {"r1", "r2", "r3"}
MC_b_Tasks == {"t1", "t2"}
MC_b_Caps == {"BUMPER"}
MC_b_RobotCaps == [r \in MC_b_Robots |-> {"BUMPER"}]
MC_b_ReqCap == [t \in MC_b_Tasks |-> {"BUMPER"}]
MC_b_ReqNo == [t \in MC_b_Tasks |-> IF t = "t1" THEN 2 ELSE 1]
MC_b_HardDeps == [t \in MC_b_Tasks |-> IF t = "t2" THEN {"t1"} ELSE {}]
MC_b_SoftDeps == [t \in MC_b_Tasks |-> {}]
MC_b_Cost == [r \in MC_b_Robots |-> [t \in MC_b_Tasks |->
                 CASE r = "r1" /\ t = "t1" -> 1 [] r = "r2" /\ t = "t1" -> 2
                   [] r = "r3" /\ t = "t1" -> 3 [] r = "r1" /\ t = "t2" -> 6
                   [] r = "r2" /\ t = "t2" -> 4 [] r = "r3" /\ t = "t2" -> 5]]

\* ---- model k: 2 robots, b's tasks with no dependency: t1 needs both, t2 either ----
\* (a robot busy with t2 when the award of the coalition task t1 reaches it)
MC_k_Deps == [t \in MC_b_Tasks |-> {}]
MC_k_Cost == [r \in MC_a_Robots |-> [t \in MC_b_Tasks |->
                 CASE r = "r1" /\ t = "t1" -> 1 [] r = "r2" /\ t = "t1" -> 2
                   [] r = "r1" /\ t = "t2" -> 3 [] r = "r2" /\ t = "t2" -> 1]]

\* ---- model c: heterogeneous; only r1 has the BRUSH that t1 needs; t2 hard-depends on t1 ----
MC_c_Robots == {"r1", "r2"}
MC_c_Tasks == {"t1", "t2"}
MC_c_Caps == {"BUMPER", "BRUSH"}
MC_c_RobotCaps == [r \in MC_c_Robots |-> IF r = "r1" THEN {"BUMPER", "BRUSH"} ELSE {"BUMPER"}]
MC_c_ReqCap == [t \in MC_c_Tasks |-> IF t = "t1" THEN {"BRUSH"} ELSE {"BUMPER"}]
MC_c_ReqNo == [t \in MC_c_Tasks |-> 1]
MC_c_HardDeps == [t \in MC_c_Tasks |-> IF t = "t2" THEN {"t1"} ELSE {}]
MC_c_SoftDeps == [t \in MC_c_Tasks |-> {}]
MC_c_Cost == [r \in MC_c_Robots |-> [t \in MC_c_Tasks |->
                 CASE r = "r1" /\ t = "t1" -> 2 [] r = "r2" /\ t = "t1" -> 1
                   [] r = "r1" /\ t = "t2" -> 3 [] r = "r2" /\ t = "t2" -> 4]]
\* ---- model d: 2 robots, 1 single-robot task, no faults: small enough to exhaust ----
MC_d_Robots == {"r1", "r2"}
MC_d_Tasks == {"t1"}
MC_d_RobotCaps == [r \in MC_d_Robots |-> {"BUMPER"}]
MC_d_ReqCap == [t \in MC_d_Tasks |-> {"BUMPER"}]
MC_d_ReqNo == [t \in MC_d_Tasks |-> 1]
MC_d_Deps == [t \in MC_d_Tasks |-> {}]
MC_d_Cost == [r \in MC_d_Robots |-> [t \in MC_d_Tasks |-> IF r = "r1" THEN 2 ELSE 1]]
\* ---- model a1 / a2: model a's robots on two of its tasks (t1 and t3, hard; t1 and t2, soft) ----
MC_a1_Tasks == {"t1", "t3"}
MC_a2_Tasks == {"t1", "t2"}
MC_a1_ReqCap == [t \in MC_a1_Tasks |-> {"BUMPER"}]
MC_a2_ReqCap == [t \in MC_a2_Tasks |-> {"BUMPER"}]
MC_a1_ReqNo == [t \in MC_a1_Tasks |-> 1]
MC_a2_ReqNo == [t \in MC_a2_Tasks |-> 1]
MC_a1_HardDeps == [t \in MC_a1_Tasks |-> IF t = "t3" THEN {"t1"} ELSE {}]
MC_a2_HardDeps == [t \in MC_a2_Tasks |-> {}]
MC_a1_SoftDeps == [t \in MC_a1_Tasks |-> {}]
MC_a2_SoftDeps == [t \in MC_a2_Tasks |-> IF t = "t2" THEN {"t1"} ELSE {}]
MC_a1_Cost == [r \in MC_a_Robots |-> [t \in MC_a1_Tasks |-> MC_a_Cost[r][t]]]
MC_a2_Cost == [r \in MC_a_Robots |-> [t \in MC_a2_Tasks |-> MC_a_Cost[r][t]]]

\* ---- model e: 2 robots, 1 task that needs both (a 2-robot coalition) ----
MC_e_ReqNo == [t \in MC_d_Tasks |-> 2]

\* ---- model f: 3 robots, 1 task that needs 2 of them ----
MC_f_Robots == {"r1", "r2", "r3"}
MC_f_RobotCaps == [r \in MC_f_Robots |-> {"BUMPER"}]
MC_f_ReqNo == [t \in MC_d_Tasks |-> 2]
MC_f_Cost == [r \in MC_f_Robots |-> [t \in MC_d_Tasks |-> CASE r = "r1" -> 2 [] r = "r2" -> 3 [] r = "r3" -> 1]]

\* ---- model h: model d where only r1 can do the task (r2 learns of it only by messages) ----
MC_h_RobotCaps == [r \in MC_d_Robots |-> IF r = "r1" THEN {"BUMPER"} ELSE {}]

\* ---- model g: 3 robots, 1 task that needs all three ----
MC_g_ReqNo == [t \in MC_d_Tasks |-> 3]

\* ---- models l: limited radio range (issue 27), three robots in a line r1 - r2 - r3 ----
\* r1 and r3 are out of each other's range; each hears r2.
MC_l_Robots == {"r1", "r2", "r3"}
MC_l_InRange == {{"r1"}, {"r2"}, {"r3"}, {"r1", "r2"}, {"r2", "r3"}}
MC_l_Caps == {"BUMPER", "GRIPPER", "CAMERA"}
\* l_line_relay: t1 needs r1's gripper, t2 needs r3's camera and hard-depends on t1, so r3
\* learns that t1 is achieved only through r2 (the brigade's relaying, §4.8.2).
MC_l_RobotCaps == [r \in MC_l_Robots |->
                     CASE r = "r1" -> {"GRIPPER"} [] r = "r2" -> {"BUMPER"} [] r = "r3" -> {"CAMERA"}]
MC_l_Tasks == {"t1", "t2"}
MC_l_ReqCap == [t \in MC_l_Tasks |-> IF t = "t1" THEN {"GRIPPER"} ELSE {"CAMERA"}]
MC_l_ReqNo == [t \in MC_l_Tasks |-> 1]
MC_l_HardDeps == [t \in MC_l_Tasks |-> IF t = "t2" THEN {"t1"} ELSE {}]
MC_l_SoftDeps == [t \in MC_l_Tasks |-> {}]
MC_l_Cost == [r \in MC_l_Robots |-> [t \in MC_l_Tasks |->
                 CASE r = "r1" -> 1 [] r = "r2" -> 2 [] r = "r3" -> IF t = "t1" THEN 3 ELSE 0]]
\* l_line_meet: t1 needs two grippers, r1's and r3's, which hear each other only once both
\* went to t1's location (coalitions that meet); r2 can do nothing but pass copies on.
MC_lm_RobotCaps == [r \in MC_l_Robots |-> IF r = "r2" THEN {"BUMPER"} ELSE {"GRIPPER"}]
MC_lm_ReqCap == [t \in MC_d_Tasks |-> {"GRIPPER"}]
MC_lm_ReqNo == [t \in MC_d_Tasks |-> 2]
\* l_pair_relink: e's pair out of range at the start; the link between them may come up
\* and go down again.
MC_lp_InRange == {{"r1"}, {"r2"}}
MC_lp_LinkChanges == 2
MC_lm_Cost == [r \in MC_l_Robots |-> [t \in MC_d_Tasks |-> CASE r = "r1" -> 1 [] r = "r2" -> 2 [] r = "r3" -> 3]]

=============================================================================
