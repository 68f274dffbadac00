#pragma once
// Limit profiles on the host side (docs/planner.md, "Limit profiles"): the `--limits moveit|urdf|FILE` option of
// `pavise simulate`, `pavise plan` and `pavise optimize-home`, and the user file it may name. Host only.
#include <pavise/planner.hpp>
#include <pavise/table.hpp>

#include <string>

namespace pavise_host {

//! A parsed limit profile: the runtime enum, the limits it stands for and the name tables record.
struct LimitSelection {
  pavise::LimitProfile profile = pavise::LimitProfile::kMoveIt;
  pavise::JointLimits limits{};  //!< the limits plans are timed with [rad/s], [rad/s^2]
  std::string name = "moveit";   //!< "moveit", "urdf", or the user file's "name"
};

//! "moveit", "urdf", or the path of a JSON file
//!   {"name": "my_limits", "max_velocity": [7 numbers], "max_acceleration": [7 numbers]}
//! in the joint order pan, lift, upper-arm roll, elbow, forearm roll, wrist flex, wrist roll ([rad/s], [rad/s^2]).
//! Every number must be finite and > 0, the name an identifier of 1..kMaxLimitProfileName characters
//! ([A-Za-z0-9_-]) other than "moveit", "urdf" and "custom", and no other key may appear: anything else throws
//! std::runtime_error naming the file, key and index. Nothing is clamped.
LimitSelection parse_limit_profile(const std::string& arg);

//! The selection for a named runtime profile ("moveit" or "urdf"); throws for any other name.
LimitSelection named_limit_profile(const std::string& name);

//! The name of the profile a table's in-time figures and direct segments were made with (Table::limit_profile).
std::string table_limit_profile(const pavise::Table& table);

//! "" when `s` is the profile the table records, else a sentence saying both names (for a warning or a refusal).
std::string limit_profile_mismatch(const LimitSelection& s, const pavise::Table& table);

//! Applies the selection to plan options (profile, and the limits for a user file).
void apply_limit_profile(const LimitSelection& s, pavise::PlanOptions* options);

//! Shield-centre offsets up to `radius` [m] for plan options whose direct goal states and limits are already set:
//! true and options->shield_offset = radius when the planner can use them (direct goal states with offset bounds,
//! direct segments, earliest arrival); else false and shield_offset = 0 (radius 0: always that). The host tools'
//! default radius is pavise::kMaxShieldOffset.
bool apply_shield_offset(double radius, pavise::PlanOptions* options);

}  // namespace pavise_host
