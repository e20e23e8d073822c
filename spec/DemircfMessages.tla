-------------------------- MODULE DemircfMessages --------------------------
(***************************************************************************)
(* The message vocabulary of DEMiR-CF (thesis Table 4.3).                  *)
(*                                                                         *)
(* All 21 types are declared.  The protocol in Demircf.tla sends and       *)
(* handles the ones that change beliefs (ModelledMsgTypes); OBS_LOCATE,    *)
(* OBS_CLEAR and MY_LOCATION carry only geometry, which the protocol       *)
(* model abstracts away, so they are declared but never sent here.         *)
(*                                                                         *)
(* Every message is a record [type, src, dst, task, arg]: a broadcast is   *)
(* one copy per receiver.  `arg` is a set of robots whose meaning depends  *)
(* on the type (MsgArgMeaning); it is {} for most types.                   *)
(***************************************************************************)

MsgTypes == {
    "EXECUTING", "ACHIEVED", "CANCEL_EXEC", "QUERY_LEADER",
    "SYNCHRONIZATION", "LEADER_INFO", "AUCTION", "BID",
    "AWARD_COAL_LEADER", "AWARD_COAL_MEMBER", "WARNING", "CONFIRM",
    "CANCEL_AUCTION", "JOIN_REQUEST", "JOIN_ACCEPT", "TERMINATE_COAL",
    "RELEASE", "OBS_LOCATE", "OBS_CLEAR", "MY_LOCATION", "UNACHIEVABLE"}

\* Table 4.3 names one type JOIN/SWITCH_REQUEST; the spec writes it JOIN_REQUEST.
GeometryMsgTypes == {"OBS_LOCATE", "OBS_CLEAR", "MY_LOCATION"}

ModelledMsgTypes == MsgTypes \ GeometryMsgTypes

\* What the `arg` field of each modelled type holds.
MsgArgMeaning == [
    EXECUTING         |-> "holder (the robot the sender executes it for)",
    ACHIEVED          |-> "robots the sender knows to believe it achieved, itself included",
    CANCEL_EXEC       |-> "none",
    QUERY_LEADER      |-> "none",
    SYNCHRONIZATION   |-> "none",
    LEADER_INFO       |-> "costliest member",
    AUCTION           |-> "none",
    BID               |-> "none",
    AWARD_COAL_LEADER |-> "coalition",
    AWARD_COAL_MEMBER |-> "leader",
    WARNING           |-> "holder (empty: already achieved)",
    CONFIRM           |-> "none",
    CANCEL_AUCTION    |-> "none",
    JOIN_REQUEST      |-> "none",
    JOIN_ACCEPT       |-> "none",
    TERMINATE_COAL    |-> "none",
    RELEASE           |-> "none",
    UNACHIEVABLE      |-> "none"]

\* Who receives an emitted message, relative to the robot that emits it.
Recipients == {
    "all",        \* every other robot (broadcast, one copy each)
    "sender",     \* the sender of the message being handled
    "owner",      \* the robot believed to hold the task (auctioneer/leader)
    "leader",     \* the coalition leader chosen by a closing auction
    "members",    \* the coalition minus the emitter (and minus the chosen leader)
    "costliest"}  \* the costliest coalition member (released on a join)
=============================================================================
