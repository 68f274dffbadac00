#include "limit_profile.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace pavise_host {

LimitSelection named_limit_profile(const std::string& name) {
  LimitSelection s;
  if (pavise::limit_profile_from_name(name.c_str(), &s.profile) != pavise::Status::kOk ||
      s.profile == pavise::LimitProfile::kCustom ||
      pavise::limit_profile_limits(s.profile, &s.limits) != pavise::Status::kOk) {
    throw std::runtime_error("unknown limit profile '" + name + "' (moveit, urdf, or a JSON file)");
  }
  s.name = name;
  return s;
}

namespace {

pavise::JointVector read_limit_vector(const nlohmann::json& j, const char* key, const std::string& path) {
  if (!j.contains(key)) throw std::runtime_error(path + ": missing \"" + key + "\" (7 numbers)");
  const nlohmann::json& a = j.at(key);
  if (!a.is_array() || a.size() != static_cast<std::size_t>(pavise::kArmJoints)) {
    throw std::runtime_error(path + ": \"" + key + "\" must be an array of 7 numbers");
  }
  pavise::JointVector v;
  for (int i = 0; i < pavise::kArmJoints; ++i) {
    const nlohmann::json& x = a.at(static_cast<std::size_t>(i));
    if (!x.is_number()) throw std::runtime_error(path + ": \"" + key + "\"[" + std::to_string(i) + "] is not a number");
    const double d = x.get<double>();
    if (!std::isfinite(d) || !(d > 0.0)) {
      throw std::runtime_error(path + ": \"" + key + "\"[" + std::to_string(i) + "] = " + x.dump() +
                               " must be finite and > 0 (nothing is clamped)");
    }
    v(i) = d;
  }
  return v;
}

bool identifier(const std::string& s) {
  if (s.empty() || s.size() > pavise::kMaxLimitProfileName) return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

LimitSelection parse_limit_profile(const std::string& arg) {
  if (arg == "moveit" || arg == "urdf") return named_limit_profile(arg);
  std::ifstream in(arg);
  if (!in) throw std::runtime_error("--limits: '" + arg + "' is neither moveit, urdf nor a readable JSON file");
  std::ostringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(arg + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw std::runtime_error(arg + ": must hold one JSON object");
  for (const auto& kv : j.items()) {
    if (kv.key() != "name" && kv.key() != "max_velocity" && kv.key() != "max_acceleration" && kv.key() != "comment") {
      throw std::runtime_error(arg + ": unknown key \"" + kv.key() +
                               "\" (name, max_velocity, max_acceleration, comment)");
    }
  }
  LimitSelection s;
  s.profile = pavise::LimitProfile::kCustom;
  if (!j.contains("name") || !j.at("name").is_string()) throw std::runtime_error(arg + ": missing \"name\" (a string)");
  s.name = j.at("name").get<std::string>();
  if (!identifier(s.name)) {
    throw std::runtime_error(arg + ": \"name\" must be 1-31 characters of [A-Za-z0-9_-]");
  }
  if (s.name == "moveit" || s.name == "urdf" || s.name == "custom") {
    throw std::runtime_error(arg + ": \"name\" must not be a built-in profile's (moveit, urdf, custom)");
  }
  s.limits.max_velocity = read_limit_vector(j, "max_velocity", arg);
  s.limits.max_acceleration = read_limit_vector(j, "max_acceleration", arg);
  return s;
}

std::string table_limit_profile(const pavise::Table& table) {
  return table.limit_profile != nullptr ? std::string(table.limit_profile) : std::string("moveit");
}

std::string limit_profile_mismatch(const LimitSelection& s, const pavise::Table& table) {
  const std::string t = table_limit_profile(table);
  if (t == s.name) return "";
  return std::string("the planner's limit profile '") + s.name + "' differs from the profile '" + t + "' table " +
         table.name + " was made with";
}

void apply_limit_profile(const LimitSelection& s, pavise::PlanOptions* options) {
  options->limit_profile = s.profile;
  if (s.profile == pavise::LimitProfile::kCustom) options->limits = s.limits;
}

bool apply_shield_offset(double radius, pavise::PlanOptions* options) {
  options->shield_offset = 0.0;
  if (!(radius > 0.0) || options->direct_goals == nullptr || !options->direct_segments ||
      options->choice != pavise::Choice::kEarliestArrival || options->direct_goals->offset_bound_count == 0) {
    return false;
  }
  options->shield_offset = radius;
  return true;
}

}  // namespace pavise_host
