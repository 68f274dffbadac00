#pragma once
// KDL's numeric IK (ChainIkSolverPos_NR_JL) for the shield pose, the way the TRAC-IK authors ran it: one Newton
// iteration per call, restarted from its own result until it converges to the full 6-D pose at `eps` or the
// timeout passes (thread CPU time). The baseline the analytic IK is compared with (bench_ik, pavise simulate).
// Host only. Not thread safe: the FK and velocity solvers it shares between calls keep state (and KDL's joints
// cache their last pose), so use one KdlIk per thread; KdlShieldFk below copies per call and is thread safe.
#include <memory>
#include <pavise/types.hpp>

namespace pavise_host {

class KdlIk {
 public:
  //! Builds the torso_lift_link -> shield_link chain from host_tools/robot/pr2_shield.urdf (kdl_parser).
  //! Throws std::runtime_error if the URDF cannot be parsed.
  KdlIk();
  ~KdlIk();
  KdlIk(const KdlIk&) = delete;
  KdlIk& operator=(const KdlIk&) = delete;

  struct Result {
    bool solved = false;
    double cpu_us = 0.0;                                  //!< thread CPU time spent [us]
    pavise::JointVector q = pavise::JointVector::Zero();  //!< [rad] when solved
  };
  //! Solves for the shield pose in base_footprint, seeded with `seed`, inside the soft joint limits.
  Result solve(const pavise::Pose& shield, const pavise::JointVector& seed, double eps = 1e-5,
               double timeout = 5e-3) const;
  //! The seed TRAC-IK's benchmark uses: the middle of the soft limits.
  static pavise::JointVector mid_limits();
  //! Shield pose in base_footprint by KDL's own forward kinematics (the independent reference).
  pavise::Pose forward(const pavise::JointVector& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! The shield pose of one arm by KDL's forward kinematics on the URDF's own chain: torso_lift_link -> shield_link
//! (right) or -> l_shield_link (left, the URDF's l_* joints and origins; nothing of the runtime's mirror map). The
//! independent FK of the generator's direct left-arm patch (docs/tables.md, "The left patch"). Thread safe.
class KdlShieldFk {
 public:
  //! Throws std::runtime_error if the URDF cannot be parsed or the chain does not have exactly 7 movable joints.
  explicit KdlShieldFk(bool left_arm);
  ~KdlShieldFk();
  KdlShieldFk(const KdlShieldFk&) = delete;
  KdlShieldFk& operator=(const KdlShieldFk&) = delete;
  //! Shield pose in base_footprint at joints q (the arm's own joint values, URDF order) [m].
  pavise::Pose forward(const pavise::JointVector& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! Thread CPU time [s] (the machine is shared: wall time would charge other processes' load to a solver).
double thread_cpu_seconds();

}  // namespace pavise_host
