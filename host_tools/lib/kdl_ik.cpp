#include "kdl_ik.hpp"

#include <ctime>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/robot.hpp>
#include <stdexcept>
#include <string>

namespace pavise_host {
namespace {

KDL::JntArray to_kdl(const pavise::JointVector& q) {
  KDL::JntArray j(pavise::kArmJoints);
  for (int i = 0; i < pavise::kArmJoints; ++i) j(static_cast<unsigned>(i)) = q(i);
  return j;
}

}  // namespace

double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct KdlIk::Impl {
  KDL::Chain chain;
  KDL::JntArray lower{pavise::kArmJoints}, upper{pavise::kArmJoints};
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainIkSolverVel_pinv> vel;
};

KdlIk::KdlIk() : impl_(std::make_unique<Impl>()) {
  const std::string urdf = std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_shield.urdf";
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(urdf, tree) || !tree.getChain("torso_lift_link", "shield_link", impl_->chain)) {
    throw std::runtime_error("cannot build the KDL chain from " + urdf);
  }
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  impl_->lower = to_kdl(lo);
  impl_->upper = to_kdl(hi);
  impl_->fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(impl_->chain);
  impl_->vel = std::make_unique<KDL::ChainIkSolverVel_pinv>(impl_->chain);
}

KdlIk::~KdlIk() = default;

pavise::JointVector KdlIk::mid_limits() { return 0.5 * (pavise::robot::soft_lower() + pavise::robot::soft_upper()); }

KdlIk::Result KdlIk::solve(const pavise::Pose& shield, const pavise::JointVector& seed, double eps,
                           double timeout) const {
  // The chain starts at torso_lift_link, a pure translation of base_footprint.
  const pavise::Vec3 p = shield.position - pavise::torso_pose().position;
  const pavise::Mat3& r = shield.rotation;
  const KDL::Frame target(
      KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
      KDL::Vector(p.x(), p.y(), p.z()));
  // A solver per call: NR_JL keeps state between calls. The shared FK and velocity solvers (and the chain's joints,
  // which cache their last pose) are mutable too, so one KdlIk serves one thread (kdl_ik.hpp).
  KDL::ChainIkSolverPos_NR_JL kdl(impl_->chain, impl_->lower, impl_->upper, *impl_->fk, *impl_->vel, 1, eps);
  KDL::JntArray q(pavise::kArmJoints), result = to_kdl(seed);
  Result out;
  int rc = -1;
  const double start = thread_cpu_seconds();
  double elapsed = 0.0;
  do {
    q = result;
    rc = kdl.CartToJnt(q, target, result);
    elapsed = thread_cpu_seconds() - start;
  } while (rc < 0 && elapsed < timeout);
  out.cpu_us = elapsed * 1e6;
  if (rc >= 0) {
    out.solved = true;
    for (int i = 0; i < pavise::kArmJoints; ++i) out.q(i) = result(static_cast<unsigned>(i));
  }
  return out;
}

pavise::Pose KdlIk::forward(const pavise::JointVector& q) const {
  KDL::Frame f;
  impl_->fk->JntToCart(to_kdl(q), f);
  pavise::Pose out;
  out.position = pavise::Vec3(f.p.x(), f.p.y(), f.p.z()) + pavise::torso_pose().position;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) out.rotation(a, b) = f.M(a, b);
  return out;
}

struct KdlShieldFk::Impl {
  KDL::Chain chain;
};

KdlShieldFk::KdlShieldFk(bool left_arm) : impl_(std::make_unique<Impl>()) {
  const std::string urdf = std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_shield.urdf";
  KDL::Tree tree;
  const char* tip = left_arm ? "l_shield_link" : "shield_link";
  if (!kdl_parser::treeFromFile(urdf, tree) || !tree.getChain("torso_lift_link", tip, impl_->chain)) {
    throw std::runtime_error(std::string("cannot build the KDL chain torso_lift_link -> ") + tip + " from " + urdf);
  }
  if (impl_->chain.getNrOfJoints() != static_cast<unsigned>(pavise::kArmJoints)) {
    throw std::runtime_error(std::string("the KDL chain to ") + tip + " does not have 7 movable joints");
  }
}

KdlShieldFk::~KdlShieldFk() = default;

pavise::Pose KdlShieldFk::forward(const pavise::JointVector& q) const {
  // A copy of the chain and a solver per call, so that threads share nothing mutable: KDL's joints cache their
  // last pose in mutable members (Joint::pose), a data race when two threads evaluate one chain.
  const KDL::Chain chain = impl_->chain;
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::Frame f;
  if (fk.JntToCart(to_kdl(q), f) < 0) throw std::runtime_error("KDL forward kinematics failed");
  pavise::Pose out;
  // The chain starts at torso_lift_link, a pure translation of base_footprint (in the mirror plane).
  out.position = pavise::Vec3(f.p.x(), f.p.y(), f.p.z()) + pavise::torso_pose().position;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) out.rotation(a, b) = f.M(a, b);
  return out;
}

}  // namespace pavise_host
