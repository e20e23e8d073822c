-------------------------- MODULE MCDemircfBrigade --------------------------
(***************************************************************************)
(* Checking scaffolding of DemircfBrigade: the constants of models/brigade_*.cfg *)
(* and the "sometimes" checks that show its models are not vacuous.       *)
(***************************************************************************)
EXTENDS DemircfBrigade

MC_Robots3 == {"r1", "r2", "r3"}
MC_Robots2 == {"r1", "r2"}
MC_Tasks1 == {"t1"}
MC_Tasks2 == {"t1", "t2"}
\* t1 achieved by r1; by r1 or r2 (both may achieve it, as after a parallel execution);
\* of two tasks, t1 by r1 and t2 by r2.
MC_ExecutorsR1 == [t \in MC_Tasks1 |-> {"r1"}]
MC_ExecutorsBoth == [t \in MC_Tasks1 |-> {"r1", "r2"}]
MC_ExecutorsEach == [t \in MC_Tasks2 |-> IF t = "t1" THEN {"r1"} ELSE {"r2"}]

\* The "sometimes" checks: each invariant must be VIOLATED (the goal is reachable).
NeverAllAgree == ~\A r \in Robots : \A t \in Tasks : Robots \subseteq agreed[r][t]
NeverAnswered == ~\E m \in msgs : m.type = "ACHIEVED" /\ Cardinality(m.arg) > 1
NeverLearnsFromWarning ==
    ~\E r \in Robots, t \in Tasks : \E q \in agreed[r][t] : q # r /\ t \in known[r] /\ faults.warnings > 0
NeverCrashedKnowerRelayed ==
    ~\E r \in Robots, t \in Tasks :
        ~alive[r] /\ r \in Executors[t] /\ \A q \in Robots \ {r} : t \in known[q]
NeverFalseSuspicionHealed ==
    ~(faults.suspicions > 0 /\ \A r \in Robots : alive[r] => failed[r] = {}
      /\ \A q \in Robots : \A t \in Tasks : t \in known[q])
=============================================================================
