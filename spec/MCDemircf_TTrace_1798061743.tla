---- MODULE MCDemircf_TTrace_1798061743 ----
EXTENDS Sequences, TLCExt, MCDemircf, Toolbox, Naturals, TLC

_expression ==
    LET MCDemircf_TEExpression == INSTANCE MCDemircf_TEExpression
    IN MCDemircf_TEExpression!expression
----

_trace ==
    LET MCDemircf_TETrace == INSTANCE MCDemircf_TETrace
    IN MCDemircf_TETrace!trace
----

_inv ==
    ~(
        TLCGet("level") = Len(_TETrace)
        /\
        owner = ([r1 |-> [t1 |-> "r2"], r2 |-> [t1 |-> "r2"]])
        /\
        tstate = ([r1 |-> [t1 |-> "others_auctioned"], r2 |-> [t1 |-> "self_auctioned"]])
        /\
        synced = ([r1 |-> {}, r2 |-> {}])
        /\
        alive = ([r1 |-> TRUE, r2 |-> TRUE])
        /\
        bids = ([r1 |-> {}, r2 |-> {"r2"}])
        /\
        coal = ([r1 |-> {}, r2 |-> {}])
        /\
        net = ([r1 |-> [r1 |-> <<>>, r2 |-> <<{[type |-> "CANCEL_AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}, {[type |-> "AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}, {[type |-> "BID", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}], [type |-> "CANCEL_AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}>>], r2 |-> [r1 |-> <<{[type |-> "WARNING", src |-> "r2", dst |-> "r1", task |-> "t1", arg |-> {"r2"}]}>>, r2 |-> <<>>]])
        /\
        rstate = ([r1 |-> [r1 |-> "idle", r2 |-> "auctioneer"], r2 |-> [r1 |-> "auctioneer", r2 |-> "idle"]])
        /\
        faults = ([losses |-> 0, suspicions |-> 0, abandons |-> 0, takeovers |-> 0, dups |-> 0, crashes |-> 0, early |-> 0])
        /\
        done = ([t1 |-> FALSE])
        /\
        achievers = ([t1 |-> {}])
    )
----

_init ==
    /\ tstate = _TETrace[1].tstate
    /\ net = _TETrace[1].net
    /\ synced = _TETrace[1].synced
    /\ bids = _TETrace[1].bids
    /\ coal = _TETrace[1].coal
    /\ faults = _TETrace[1].faults
    /\ achievers = _TETrace[1].achievers
    /\ done = _TETrace[1].done
    /\ rstate = _TETrace[1].rstate
    /\ owner = _TETrace[1].owner
    /\ alive = _TETrace[1].alive
----

_next ==
    /\ \E i,j \in DOMAIN _TETrace:
        /\ \/ /\ j = i + 1
              /\ i = TLCGet("level")
        /\ tstate  = _TETrace[i].tstate
        /\ tstate' = _TETrace[j].tstate
        /\ net  = _TETrace[i].net
        /\ net' = _TETrace[j].net
        /\ synced  = _TETrace[i].synced
        /\ synced' = _TETrace[j].synced
        /\ bids  = _TETrace[i].bids
        /\ bids' = _TETrace[j].bids
        /\ coal  = _TETrace[i].coal
        /\ coal' = _TETrace[j].coal
        /\ faults  = _TETrace[i].faults
        /\ faults' = _TETrace[j].faults
        /\ achievers  = _TETrace[i].achievers
        /\ achievers' = _TETrace[j].achievers
        /\ done  = _TETrace[i].done
        /\ done' = _TETrace[j].done
        /\ rstate  = _TETrace[i].rstate
        /\ rstate' = _TETrace[j].rstate
        /\ owner  = _TETrace[i].owner
        /\ owner' = _TETrace[j].owner
        /\ alive  = _TETrace[i].alive
        /\ alive' = _TETrace[j].alive

\* Uncomment the ASSUME below to write the states of the error trace
\* to the given file in Json format. Note that you can pass any tuple
\* to `JsonSerialize`. For example, a sub-sequence of _TETrace.
    \* ASSUME
    \*     LET J == INSTANCE Json
    \*         IN J!JsonSerialize("MCDemircf_TTrace_1798061743.json", _TETrace)

=============================================================================

 Note that you can extract this module `MCDemircf_TEExpression`
  to a dedicated file to reuse `expression` (the module in the 
  dedicated `MCDemircf_TEExpression.tla` file takes precedence 
  over the module `MCDemircf_TEExpression` below).

---- MODULE MCDemircf_TEExpression ----
EXTENDS Sequences, TLCExt, MCDemircf, Toolbox, Naturals, TLC

expression == 
    [
        \* To hide variables of the `MCDemircf` spec from the error trace,
        \* remove the variables below.  The trace will be written in the order
        \* of the fields of this record.
        tstate |-> tstate
        ,net |-> net
        ,synced |-> synced
        ,bids |-> bids
        ,coal |-> coal
        ,faults |-> faults
        ,achievers |-> achievers
        ,done |-> done
        ,rstate |-> rstate
        ,owner |-> owner
        ,alive |-> alive
        
        \* Put additional constant-, state-, and action-level expressions here:
        \* ,_stateNumber |-> _TEPosition
        \* ,_tstateUnchanged |-> tstate = tstate'
        
        \* Format the `tstate` variable as Json value.
        \* ,_tstateJson |->
        \*     LET J == INSTANCE Json
        \*     IN J!ToJson(tstate)
        
        \* Lastly, you may build expressions over arbitrary sets of states by
        \* leveraging the _TETrace operator.  For example, this is how to
        \* count the number of times a spec variable changed up to the current
        \* state in the trace.
        \* ,_tstateModCount |->
        \*     LET F[s \in DOMAIN _TETrace] ==
        \*         IF s = 1 THEN 0
        \*         ELSE IF _TETrace[s].tstate # _TETrace[s-1].tstate
        \*             THEN 1 + F[s-1] ELSE F[s-1]
        \*     IN F[_TEPosition - 1]
    ]

=============================================================================



Parsing and semantic processing can take forever if the trace below is long.
 In this case, it is advised to uncomment the module below to deserialize the
 trace from a generated binary file.

\*
\*---- MODULE MCDemircf_TETrace ----
\*EXTENDS IOUtils, MCDemircf, TLC
\*
\*trace == IODeserialize("MCDemircf_TTrace_1798061743.bin", TRUE)
\*
\*=============================================================================
\*

---- MODULE MCDemircf_TETrace ----
EXTENDS MCDemircf, TLC

trace == 
    <<
    ([owner |-> [r1 |-> [t1 |-> "none"], r2 |-> [t1 |-> "none"]],tstate |-> [r1 |-> [t1 |-> "available"], r2 |-> [t1 |-> "available"]],synced |-> [r1 |-> {}, r2 |-> {}],alive |-> [r1 |-> TRUE, r2 |-> TRUE],bids |-> [r1 |-> {}, r2 |-> {}],coal |-> [r1 |-> {}, r2 |-> {}],net |-> [r1 |-> [r1 |-> <<>>, r2 |-> <<>>], r2 |-> [r1 |-> <<>>, r2 |-> <<>>]],rstate |-> [r1 |-> [r1 |-> "idle", r2 |-> "idle"], r2 |-> [r1 |-> "idle", r2 |-> "idle"]],faults |-> [losses |-> 0, suspicions |-> 0, abandons |-> 0, takeovers |-> 0, dups |-> 0, crashes |-> 0, early |-> 0],done |-> [t1 |-> FALSE],achievers |-> [t1 |-> {}]]),
    ([owner |-> [r1 |-> [t1 |-> "r1"], r2 |-> [t1 |-> "none"]],tstate |-> [r1 |-> [t1 |-> "self_auctioned"], r2 |-> [t1 |-> "available"]],synced |-> [r1 |-> {}, r2 |-> {}],alive |-> [r1 |-> TRUE, r2 |-> TRUE],bids |-> [r1 |-> {"r1"}, r2 |-> {}],coal |-> [r1 |-> {}, r2 |-> {}],net |-> [r1 |-> [r1 |-> <<>>, r2 |-> <<{[type |-> "AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}>>], r2 |-> [r1 |-> <<>>, r2 |-> <<>>]],rstate |-> [r1 |-> [r1 |-> "idle", r2 |-> "idle"], r2 |-> [r1 |-> "idle", r2 |-> "idle"]],faults |-> [losses |-> 0, suspicions |-> 0, abandons |-> 0, takeovers |-> 0, dups |-> 0, crashes |-> 0, early |-> 0],done |-> [t1 |-> FALSE],achievers |-> [t1 |-> {}]]),
    ([owner |-> [r1 |-> [t1 |-> "r1"], r2 |-> [t1 |-> "r2"]],tstate |-> [r1 |-> [t1 |-> "self_auctioned"], r2 |-> [t1 |-> "self_auctioned"]],synced |-> [r1 |-> {}, r2 |-> {}],alive |-> [r1 |-> TRUE, r2 |-> TRUE],bids |-> [r1 |-> {"r1"}, r2 |-> {"r2"}],coal |-> [r1 |-> {}, r2 |-> {}],net |-> [r1 |-> [r1 |-> <<>>, r2 |-> <<{[type |-> "AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}>>], r2 |-> [r1 |-> <<{[type |-> "AUCTION", src |-> "r2", dst |-> "r1", task |-> "t1", arg |-> {}]}>>, r2 |-> <<>>]],rstate |-> [r1 |-> [r1 |-> "idle", r2 |-> "idle"], r2 |-> [r1 |-> "idle", r2 |-> "idle"]],faults |-> [losses |-> 0, suspicions |-> 0, abandons |-> 0, takeovers |-> 0, dups |-> 0, crashes |-> 0, early |-> 0],done |-> [t1 |-> FALSE],achievers |-> [t1 |-> {}]]),
    ([owner |-> [r1 |-> [t1 |-> "r1"], r2 |-> [t1 |-> "r2"]],tstate |-> [r1 |-> [t1 |-> "self_auctioned"], r2 |-> [t1 |-> "self_auctioned"]],synced |-> [r1 |-> {}, r2 |-> {}],alive |-> [r1 |-> TRUE, r2 |-> TRUE],bids |-> [r1 |-> {"r1"}, r2 |-> {"r2"}],coal |-> [r1 |-> {}, r2 |-> {}],net |-> [r1 |-> [r1 |-> <<>>, r2 |-> <<>>], r2 |-> [r1 |-> <<{[type |-> "AUCTION", src |-> "r2", dst |-> "r1", task |-> "t1", arg |-> {}]}, {[type |-> "WARNING", src |-> "r2", dst |-> "r1", task |-> "t1", arg |-> {"r2"}]}>>, r2 |-> <<>>]],rstate |-> [r1 |-> [r1 |-> "idle", r2 |-> "idle"], r2 |-> [r1 |-> "auctioneer", r2 |-> "idle"]],faults |-> [losses |-> 0, suspicions |-> 0, abandons |-> 0, takeovers |-> 0, dups |-> 0, crashes |-> 0, early |-> 0],done |-> [t1 |-> FALSE],achievers |-> [t1 |-> {}]]),
    ([owner |-> [r1 |-> [t1 |-> "none"], r2 |-> [t1 |-> "r2"]],tstate |-> [r1 |-> [t1 |-> "available"], r2 |-> [t1 |-> "self_auctioned"]],synced |-> [r1 |-> {}, r2 |-> {}],alive |-> [r1 |-> TRUE, r2 |-> TRUE],bids |-> [r1 |-> {}, r2 |-> {"r2"}],coal |-> [r1 |-> {}, r2 |-> {}],net |-> [r1 |-> [r1 |-> <<>>, r2 |-> <<{[type |-> "CANCEL_AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}>>], r2 |-> [r1 |-> <<{[type |-> "AUCTION", src |-> "r2", dst |-> "r1", task |-> "t1", arg |-> {}]}, {[type |-> "WARNING", src |-> "r2", dst |-> "r1", task |-> "t1", arg |-> {"r2"}]}>>, r2 |-> <<>>]],rstate |-> [r1 |-> [r1 |-> "idle", r2 |-> "idle"], r2 |-> [r1 |-> "auctioneer", r2 |-> "idle"]],faults |-> [losses |-> 0, suspicions |-> 0, abandons |-> 0, takeovers |-> 0, dups |-> 0, crashes |-> 0, early |-> 0],done |-> [t1 |-> FALSE],achievers |-> [t1 |-> {}]]),
    ([owner |-> [r1 |-> [t1 |-> "r1"], r2 |-> [t1 |-> "r2"]],tstate |-> [r1 |-> [t1 |-> "self_auctioned"], r2 |-> [t1 |-> "self_auctioned"]],synced |-> [r1 |-> {}, r2 |-> {}],alive |-> [r1 |-> TRUE, r2 |-> TRUE],bids |-> [r1 |-> {"r1"}, r2 |-> {"r2"}],coal |-> [r1 |-> {}, r2 |-> {}],net |-> [r1 |-> [r1 |-> <<>>, r2 |-> <<{[type |-> "CANCEL_AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}, {[type |-> "AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}>>], r2 |-> [r1 |-> <<{[type |-> "AUCTION", src |-> "r2", dst |-> "r1", task |-> "t1", arg |-> {}]}, {[type |-> "WARNING", src |-> "r2", dst |-> "r1", task |-> "t1", arg |-> {"r2"}]}>>, r2 |-> <<>>]],rstate |-> [r1 |-> [r1 |-> "idle", r2 |-> "idle"], r2 |-> [r1 |-> "auctioneer", r2 |-> "idle"]],faults |-> [losses |-> 0, suspicions |-> 0, abandons |-> 0, takeovers |-> 0, dups |-> 0, crashes |-> 0, early |-> 0],done |-> [t1 |-> FALSE],achievers |-> [t1 |-> {}]]),
    ([owner |-> [r1 |-> [t1 |-> "r2"], r2 |-> [t1 |-> "r2"]],tstate |-> [r1 |-> [t1 |-> "others_auctioned"], r2 |-> [t1 |-> "self_auctioned"]],synced |-> [r1 |-> {}, r2 |-> {}],alive |-> [r1 |-> TRUE, r2 |-> TRUE],bids |-> [r1 |-> {}, r2 |-> {"r2"}],coal |-> [r1 |-> {}, r2 |-> {}],net |-> [r1 |-> [r1 |-> <<>>, r2 |-> <<{[type |-> "CANCEL_AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}, {[type |-> "AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}, {[type |-> "BID", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}], [type |-> "CANCEL_AUCTION", src |-> "r1", dst |-> "r2", task |-> "t1", arg |-> {}]}>>], r2 |-> [r1 |-> <<{[type |-> "WARNING", src |-> "r2", dst |-> "r1", task |-> "t1", arg |-> {"r2"}]}>>, r2 |-> <<>>]],rstate |-> [r1 |-> [r1 |-> "idle", r2 |-> "auctioneer"], r2 |-> [r1 |-> "auctioneer", r2 |-> "idle"]],faults |-> [losses |-> 0, suspicions |-> 0, abandons |-> 0, takeovers |-> 0, dups |-> 0, crashes |-> 0, early |-> 0],done |-> [t1 |-> FALSE],achievers |-> [t1 |-> {}]])
    >>
----


=============================================================================

---- CONFIG MCDemircf_TTrace_1798061743 ----
CONSTANTS
    Robots <- MC_d_Robots
    Tasks <- MC_d_Tasks
    Capabilities <- MC_a_Caps
    RobotCaps <- MC_d_RobotCaps
    ReqCap <- MC_d_ReqCap
    ReqNo <- MC_e_ReqNo
    HardDeps <- MC_d_Deps
    SoftDeps <- MC_d_Deps
    Cost <- MC_d_Cost
    Untraversable = { }
    NoRobot = "none"
    MaxCrashes = 0
    MaxLosses = 1
    MaxDuplicates = 0
    MaxFalseSuspicions = 0
    MaxEarlyTimeouts = 0
    MaxAbandons = 0
    MaxTakeovers = 0

INVARIANT
    _inv

CHECK_DEADLOCK
    \* CHECK_DEADLOCK off because of PROPERTY or INVARIANT above.
    FALSE

INIT
    _init

NEXT
    _next

CONSTANT
    _TETrace <- _trace

ALIAS
    _expression
=============================================================================
\* Generated on Wed Dec 23 21:35:50 UTC 2026