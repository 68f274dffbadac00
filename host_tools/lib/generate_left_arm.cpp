// The direct left-arm patch (config arm "left", docs/tables.md "The left patch"): the proof that serving the left
// arm through the mirror map is right. The patch is generated for the left arm itself, in the left arm's world:
//   - a state's configuration: the runtime's left IK (which test_mirror_kdl checks against KDL on the URDF's left
//     chain), each one proven here by KDL's FK on that chain to reach the state's pose;
//   - collisions: the FCL world with the LEFT arm's own primitives moving and the right arm resting at the home's
//     mirror image (CollisionWorldOptions::left_arm_moves), including the four body boxes that are 0.5 mm off the
//     mirror plane;
//   - the goal region: the left half of the cap, proven for every goal state on the left positions.
// What the mirror keeps is the lattice's bookkeeping: each state of the patch is labelled by its mirror image on
// the right lattice, so the component seeds, the greedy order and the heuristic see the same labels as the right
// patch, and the two tables compare state for state (tests/host/test_left_patch.cpp).
#include <pavise/ctmp/lattice.hpp>
#include <pavise/mirror.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "generate_stages.hpp"
#include "kdl_ik.hpp"

namespace pavise_host {
namespace generate {

using pavise::JointVector;
using pavise::LatticeState;
using pavise::Status;

bool left_arm(const GeneratorConfig& c) { return c.arm == "left"; }

Status left_state_pose(const pavise::LatticeSpec& spec, const LatticeState& s, pavise::Pose* shield,
                       double* free_angle) {
  if (shield == nullptr || free_angle == nullptr || !pavise::state_in_spec(spec, s)) return Status::kInvalidInput;
  auto value = [&](int axis) { return pavise::axis_value(spec.axis[static_cast<std::size_t>(axis)], s.i[axis]); };
  shield->position = pavise::Vec3(value(pavise::kAxisX), -value(pavise::kAxisY), value(pavise::kAxisZ));
  shield->rotation =
      pavise::rotation_zyx(-value(pavise::kAxisRoll), value(pavise::kAxisPitch), -value(pavise::kAxisYaw));
  *free_angle = -value(pavise::kAxisFree);
  return Status::kOk;
}

namespace {

const KdlShieldFk& left_fk() {
  static const KdlShieldFk fk(true);  // thread-safe initialisation; forward() is const and shares nothing
  return fk;
}

double pose_error(const pavise::Pose& a, const pavise::Pose& b) {
  return std::max((a.position - b.position).cwiseAbs().maxCoeff(), (a.rotation - b.rotation).cwiseAbs().maxCoeff());
}

}  // namespace

Status arm_state_joints(const pavise::LatticeSpec& spec, bool left, const LatticeState& s, JointVector* q) {
  if (!left) return state_joints(spec, s, q);
  pavise::Pose pose;
  double free_angle = 0.0;
  const Status st = left_state_pose(spec, s, &pose, &free_angle);
  if (st != Status::kOk) return st;
  JointVector out;
  const Status ik = pavise::ik_selected(pavise::Arm::kLeft, pose, free_angle, &out);
  if (ik != Status::kOk) return ik;
  const double err = pose_error(left_fk().forward(out), pose);
  if (!(err <= kLeftFkTolerance)) {
    pavise::Pose runtime;
    pavise::shield_pose(pavise::Arm::kLeft, out, &runtime);
    std::string qs;
    for (int j = 0; j < 7; ++j) qs += std::to_string(out(j)) + " ";
    throw std::runtime_error("left patch: KDL's FK on the left chain misses the state's pose by " +
                             std::to_string(err) + " at key " + std::to_string(s.key()) +
                             " (runtime FK: " + std::to_string(pose_error(runtime, pose)) + "; q " + qs + ")");
  }
  *q = out;
  return Status::kOk;
}

std::array<double, 6> left_shield_pose_xyzrpy(const JointVector& q) { return pose_xyzrpy(left_fk().forward(q)); }

std::size_t prove_left_half(const pavise::LatticeSpec& spec, const pavise::CapGoalParams& goal,
                            const std::vector<LatticeState>& goal_states) {
  // The left lattice's y cells: cell i of the right lattice, centre (i + 1/2) res with origin 0, is the mirror
  // image of cell -1 - i.
  pavise::LatticeSpec left = spec;
  pavise::LatticeAxis& y = left.axis[pavise::kAxisY];
  if (y.kind != pavise::AxisKind::kCell || y.origin != 0.0) throw std::runtime_error("left patch: y axis origin");
  y.min_index = -(spec.axis[pavise::kAxisY].min_index + spec.axis[pavise::kAxisY].count);
  pavise::CapGoalParams params = goal;
  params.right_half = false;
  pavise::CapGoalRegion region;
  if (pavise::make_cap_goal_region(left, params, &region) != Status::kOk)
    throw std::runtime_error("left patch: the left half's goal region");
  constexpr double kMembershipMargin = 1e-9;  // [m], as prove_membership_margins
  for (const LatticeState& label : goal_states) {
    LatticeState s = label;
    s.i[pavise::kAxisY] = static_cast<std::int16_t>(-1 - label.i[pavise::kAxisY]);
    pavise::Pose pose;
    double f = 0.0;
    if (left_state_pose(spec, label, &pose, &f) != Status::kOk) throw std::runtime_error("left patch: label");
    const double cell_y = pavise::axis_value(y, s.i[pavise::kAxisY]);
    if (!(cell_y > 0.0) || cell_y != pose.position.y() || !pavise::cap_goal_contains(region, s) ||
        !(pavise::cap_goal_margin(region, s) > kMembershipMargin)) {
      throw std::runtime_error("left patch: a goal state is not in the left half of the cap's goal region, key " +
                               std::to_string(label.key()));
    }
  }
  return goal_states.size();
}

}  // namespace generate
}  // namespace pavise_host
