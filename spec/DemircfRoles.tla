---------------------------- MODULE DemircfRoles ----------------------------
(***************************************************************************)
(* Roles of §4.6.3.  A robot may bid in several auctions at once, but      *)
(* holds at most one of auctioneer, coalition leader and coalition member. *)
(* The role follows from the robot's own task states: RoleOfState gives    *)
(* the role a task state confers, "leader" meaning "leader or member": the *)
(* robot that holds the task itself (owner = self) leads, others are       *)
(* members (a single-robot task makes its executor a leader of one).       *)
(***************************************************************************)

Roles == {"auctioneer", "bidder", "leader", "member"}

ExclusiveRoles == {"auctioneer", "leader", "member"}

RoleOfState == [
    self_auctioned        |-> "auctioneer",
    others_auctioned      |-> "bidder",
    awarded               |-> "leader",
    self_inexec_wait_sync |-> "leader",
    self_inexec           |-> "leader"]
=============================================================================
