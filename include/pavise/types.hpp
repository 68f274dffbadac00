#pragma once
//! @file types.hpp
//! Value types shared by every stage. All fixed-size: nothing here can allocate.
//! Frame convention: the robot's base_footprint frame (x forward, y left, z up) [m]; angles [rad]; time [s].

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pavise {

using Vec3 = Eigen::Matrix<double, 3, 1>;  //!< A point or vector [m], [m/s] ...
using Mat3 = Eigen::Matrix<double, 3, 3>;  //!< A rotation matrix (orthonormal, det +1).

//! Number of joints of the PR2 right arm (shoulder pan ... wrist roll).
inline constexpr int kArmJoints = 7;
using JointVector = Eigen::Matrix<double, kArmJoints, 1>;  //!< Right-arm joint angles [rad], URDF joint order.

//! A rigid pose: rotation then translation (x_world = rotation * x_local + position).
struct Pose {
  Vec3 position = Vec3::Zero();      //!< [m]
  Mat3 rotation = Mat3::Identity();  //!< columns are the local axes in the parent frame
};

//! Position and velocity of a point object.
struct ObjectState {
  Vec3 position = Vec3::Zero();  //!< [m], base_footprint frame
  Vec3 velocity = Vec3::Zero();  //!< [m/s]
};

}  // namespace pavise
