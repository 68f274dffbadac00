#pragma once
// The replay file of `pavise simulate --export FILE`: everything the 3D replay page (host_tools/replay/) draws for
// a few throws, in plain numbers (docs/results.md, "Replay"). Host only.
//
// Document (schema "pavise-replay", version 1), all in base_footprint [m], [rad], [s]; numbers rounded to
// kReplayQuantum (a picture, not data):
//   robot:  shield_radius, torso_pose {p, q}, frames (ArmFrame link names), body: static collision primitives of
//           the URDF (every link not moved by the right arm, torso at robot::kTorsoLift) as
//           {link, type box|cylinder|sphere, size [x,y,z] | radius (+ length, along local z), p, q [x,y,z,w]}
//   tables: name -> {surface {centre, radius, axis, half_angle}, right_half, home {joints, shield {p, normal},
//           origins (9 x [x,y,z])}, serves_both_arms, other_arm (the left arm as the table's world holds it: a
//           resting arm, below, with kind "tucked" (no shield) or "mirrored_home")}
//   a resting arm: {side "right"|"left", joints, origins (its 9 frame origins, the left arm's l_* frames),
//           shield {p, normal} | null}
//   surface: the first table's (the page draws the throw's own table's)
//   throws: [{table, status, message, index, throw {p0, v0, azimuth, speed, height, pitch, aimed_point, aimed_time},
//            landing {t, p, v, on_cap, angle}, arrival_time, execution_time, margin, in_time, plan_us,
//            goal {p, normal, joints}, arm_side "right"|"left" (the arm that moves: the plan's; "right" without a
//            plan), resting_arm (the other arm: the left arm as the table's world holds it, or, for a left plan, the
//            right arm at the table's home), dt, object [[x,y,z] at t = k dt, k = 0 .. until max(arrival, execution) +
//            0.3], arm [[27 numbers: the moving arm's 9 frame origins] at t = k dt over [0, execution_time], last
//            sample at execution_time], shield [[centre x,y,z, normal x,y,z] per arm sample]}]
//
// Closed-loop throws (`pavise simulate --perception stereo --export FILE`: the Blocker's executed chain) are the
// same throw objects with perception "stereo", policy "blocker", and: landing = the TRUE landing; arrival_time = the
// true arrival; execution_time = when the executed chain has the shield at its last goal at rest (null: never
// moved); arm_side "right" (the blocker's chain is the right arm's); goal = that last goal; status/message = the
// first plan's; plan_us null; object = the true path; arm, shield and joints ([[7 joints]]) sampled from the executed
// chain (home at rest before its first motion) every dt over [0, execution_time]; blocked, crossing_distance,
// detection_time; motions [{start, kind "plan"|"transition", goal {p, normal}}] (the shield pose at each motion's end);
// replans [{k (1-based), t}] (the updates that replanned); estimates [{t (the update), p (predicted landing point), std
// (larger tangent-plane std), sigma (sqrt trace of the point covariance), axes [6: the two 1-sigma semi-axes of the
// tangent-plane ellipse], time, time_std}].
#include <pavise/planner.hpp>
#include <pavise/table.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "throws.hpp"

namespace pavise_host {

//! Rounding step of every exported number [m], [s], [rad] (the page draws; 10 um is far below a pixel).
inline constexpr double kReplayQuantum = 1e-5;
//! How long the object is shown after the later of arrival and execution [s].
inline constexpr double kReplayTail = 0.3;

//! One throw to replay: the table it was planned on, the throw and the plan (any status).
struct ReplayThrow {
  const pavise::Table* table = nullptr;
  Throw th;
  pavise::Plan plan;
  double plan_us = 0.0;  //!< measured planning time [us]
};

//! The export document (schema "pavise-replay", version 1): surface, robot geometry, and per throw the object's
//! flight and the arm's motion sampled every `dt` seconds [s]. Throws std::runtime_error if the URDF cannot be read
//! or dt is not positive. With no throws, the document still draws the surface and home of `empty_table` (if given).
nlohmann::json replay_json(const std::vector<ReplayThrow>& throws, double dt = 0.01,
                           const pavise::Table* empty_table = nullptr);

//! One closed-loop throw to replay: the table and the run (kept with ClosedLoopOptions::keep_chains and
//! record_estimates).
struct ReplayClosedLoopThrow {
  const pavise::Table* table = nullptr;
  const ClosedLoopThrow* run = nullptr;
};

//! The export document of closed-loop throws (same schema and version as replay_json, the extra fields above).
//! Throws std::runtime_error if the URDF cannot be read, dt is not positive or a chain cannot be sampled.
nlohmann::json replay_closed_loop_json(const std::vector<ReplayClosedLoopThrow>& throws, double dt = 0.01,
                                       const pavise::Table* empty_table = nullptr);

//! The static robot body (see above) from a URDF (empty path: default_urdf_path()). Throws std::runtime_error if
//! the file cannot be parsed.
nlohmann::json replay_body_json(const std::string& urdf_path = "");

}  // namespace pavise_host
