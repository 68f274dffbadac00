#pragma once
// The throw distribution of the paper's §IV (see docs/protocol.md for every interpretation made here).
#include <cstdint>
#include <pavise/types.hpp>
#include <vector>

namespace pavise_host {

//! Where the throws of the protocol are aimed (docs/protocol.md).
enum class LandingMode : std::uint8_t {
  //! §IV as written: the object flies straight at the robot (horizontally toward the base_footprint origin) and
  //! arrives on the sphere at a height uniform in [height_min, height_max]: landings reach |y| <= ~0.35 m only.
  kStraightAtRobot = 0,
  //! The paper's stated intent, "landing poses cover the whole predefined surface", from every incoming direction
  //! within +-50 deg: the landing point uniform over the area of the right half of the cap (y < 0), the horizontal
  //! heading of the flight uniform in [heading_min, heading_max] about -x (toward the robot), the elevation at arrival
  //! uniform in [pitch_min, pitch_max], the start arc_radius from the base_footprint origin horizontally, back along
  //! the heading from the landing point. A draw whose parabola enters the sphere anywhere but the chosen point is
  //! drawn again (counted in ThrowSampler::redraws()).
  kUniformCap = 1,
};

//! Parameters of the §IV protocol. Defaults are the paper's.
struct ThrowDistribution {
  LandingMode landing = LandingMode::kStraightAtRobot;
  double cap_half_angle = 0.4;  //!< [rad] kUniformCap: the cap about +x from `centre` (the default surface)
  double arc_radius = 8.0;      //!< [m] start distance from the robot (base_footprint origin), horizontally
  double azimuth_min = -0.4;    //!< [rad] right half of the arc of "radian alpha" (alpha = 0.4)
  double azimuth_max = 0.0;     //!< [rad]
  //! [rad] kUniformCap: horizontal heading of the flight, measured from -x (0 = flying along -x, toward the robot;
  //! the horizontal velocity is -speed (cos heading, sin heading))
  double heading_min = -50.0 * 3.14159265358979323846 / 180.0;
  double heading_max = 50.0 * 3.14159265358979323846 / 180.0;  //!< [rad]
  double speed_min = 3.0;                                      //!< [m/s] horizontal speed
  double speed_max = 8.0;                                      //!< [m/s]
  double height_min = 0.4;                                     //!< [m] height at which the object reaches the surface
  double height_max = 1.6;                                     //!< [m]
  double pitch_min = -50.0 * 3.14159265358979323846 / 180.0;   //!< [rad] elevation of the velocity at arrival
  double pitch_max = 50.0 * 3.14159265358979323846 / 180.0;    //!< [rad]
  double gravity = 9.81;                                       //!< [m/s^2]
  // The sphere the object is aimed at (the default protective surface).
  pavise::Vec3 centre{-0.7, 0.0, 0.9};  //!< [m]
  double radius = 1.56;                 //!< [m]
};

//! One sampled throw: the start state and the arrival the sampler aimed for.
struct Throw {
  std::uint64_t index = 0;    //!< position in the seeded sequence
  pavise::ObjectState start;  //!< the object state handed to the planner
  double azimuth = 0.0;       //!< [rad] bearing of the start from the base_footprint origin
  //! [rad] horizontal heading of the flight from -x: the horizontal velocity is -speed (cos heading, sin heading)
  //! (equal to azimuth for kStraightAtRobot)
  double heading = 0.0;
  double speed = 0.0;                                  //!< [m/s] horizontal
  double height = 0.0;                                 //!< [m] aimed arrival height
  double pitch = 0.0;                                  //!< [rad] aimed arrival elevation
  pavise::Vec3 aimed_point = pavise::Vec3::Zero();     //!< [m] where the sampler aimed on the sphere
  double aimed_time = 0.0;                             //!< [s] flight time to the aimed point
  pavise::Vec3 aimed_velocity = pavise::Vec3::Zero();  //!< [m/s] velocity at the aimed point
};

//! Where a thrown object is t seconds after `start`: free flight, p0 + v0 t - g/2 t^2 e_z [m] (no drag, no floor;
//! the model of the protocol and of the planner's landing prediction).
pavise::Vec3 object_position(const pavise::ObjectState& start, double t);

//! Deterministic on every platform: a SplitMix64 stream and exact arithmetic for the uniform draws, so the same
//! (seed, index) gives the same throw bit for bit.
class ThrowSampler {
 public:
  explicit ThrowSampler(std::uint64_t seed, ThrowDistribution dist = {});
  Throw next();
  std::vector<Throw> take(std::size_t n);
  //! kUniformCap: draws rejected so far because the parabola entered the sphere elsewhere first (or, for a surface
  //! reaching outside the arc, no start lay behind the landing point).
  std::uint64_t redraws() const { return redraws_; }

 private:
  double uniform(double lo, double hi);
  Throw straight_at_robot();
  bool uniform_cap(Throw* t);
  std::uint64_t redraws_ = 0;
  std::uint64_t state_;
  std::uint64_t index_ = 0;
  ThrowDistribution dist_;
};

}  // namespace pavise_host
