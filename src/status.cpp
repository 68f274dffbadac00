#include <pavise/status.hpp>

#include <cstddef>

namespace pavise {
namespace {

struct StatusEntry {
  Status status;
  const char* name;
  const char* message;
};

// One table, so that name and message can never disagree about which statuses exist.
constexpr StatusEntry kStatusTable[] = {
    {Status::kOk, "ok", "ok"},
    {Status::kInvalidInput, "invalid_input", "invalid input: NaN, Inf or out of the documented range"},
    {Status::kInvalidSurface, "invalid_surface", "invalid protective surface"},
    {Status::kTableMismatch, "table_mismatch", "table built for another schema or robot model"},
    {Status::kNotReady, "not_ready", "used before a successful setup"},
    {Status::kMissesSphere, "misses_sphere", "the object never reaches the protective sphere"},
    {Status::kOutsideCap, "outside_cap", "the object reaches the sphere outside the protective cap"},
    {Status::kStartsInside, "starts_inside", "the object starts inside the protective sphere"},
    {Status::kUnreachable, "unreachable", "the pose is out of the arm's reach"},
    {Status::kOutsideJointLimits, "outside_joint_limits", "no solution within the soft joint limits"},
    {Status::kDegenerate, "degenerate", "kinematic singularity: the solution is undetermined"},
    {Status::kNotCovered, "not_covered", "no subregion covers any goal candidate"},
    {Status::kInCollision, "in_collision", "the configuration or motion collides with the robot"},
    {Status::kLate, "late", "plan found, but the shield arrives after the object"},
    {Status::kBudgetExhausted, "budget_exhausted", "a compile-time work bound was reached"},
    {Status::kCapacityExceeded, "capacity_exceeded", "a fixed-capacity output is full"},
    {Status::kTableCorrupt, "table_corrupt", "the table's data contradicts its own proofs"},
    {Status::kNoSafeMotion, "no_safe_motion", "no checked transition to a covered goal: keep the current motion"},
    {Status::kLeftArmUnavailable, "left_arm_unavailable",
     "the landing needs the left arm, which this one-arm table keeps tucked"},
    {Status::kMotionModelMismatch, "motion_model_mismatch",
     "the motion check cannot model this table's other arm (neither tucked nor at rest): keep the current motion"},
    {Status::kRejectedByGate, "rejected_by_gate", "measurement rejected by the gate: state unchanged"},
    {Status::kOutOfOrder, "out_of_order", "measurement not after the last used one: state unchanged"},
    {Status::kNoTrack, "no_track", "the filter has no state yet"},
    {Status::kTrackLost, "track_lost", "track dropped: this measurement starts another"},
    {Status::kGrazing, "grazing", "the object grazes the sphere: landing uncertainty undefined"},
};

const StatusEntry* find(Status s) noexcept {
  for (std::size_t i = 0; i < sizeof(kStatusTable) / sizeof(kStatusTable[0]); ++i) {  // bounded: table size
    if (kStatusTable[i].status == s) return &kStatusTable[i];
  }
  return nullptr;
}

}  // namespace

const char* to_string(Status status) noexcept {
  const StatusEntry* e = find(status);
  return e ? e->message : "unknown status";
}

const char* status_name(Status status) noexcept {
  const StatusEntry* e = find(status);
  return e ? e->name : "unknown";
}

}  // namespace pavise
