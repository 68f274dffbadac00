// The report: the statistics of a generation (GeneratedTable::stats) and gen/table_<name>.report.md. No timestamps
// and no timings: a rerun on the same inputs writes the same bytes.
#include <pavise/robot.hpp>

#include <cstdio>
#include <sstream>

#include "generate_stages.hpp"

namespace pavise_host {
namespace generate {

using pavise::JointVector;
using pavise::LatticeState;

namespace {

// Stored waypoints per region, and the mean joint-space length of the home paths [rad].
void home_path_statistics(const GeneratedTable& out, nlohmann::json& s) {
  std::map<std::uint32_t, std::size_t> path_hist;
  double path_len_sum = 0.0;
  for (std::size_t r = 0; r < out.regions.size(); ++r) {
    path_hist[out.regions[r].path_count]++;
    JointVector prev = out.home_q, q;
    const pavise::TableRegion& tr = out.regions[r];
    double len = 0.0;
    for (std::uint32_t w = 0; w < tr.path_count; ++w) {
      for (int j = 0; j < 7; ++j) q(j) = out.waypoints[(tr.path_first + w) * 7 + static_cast<std::uint32_t>(j)];
      len += (q - prev).norm();
      prev = q;
    }
    if (tr.path_count == 0) {
      arm_state_joints(out.spec, left_arm(out.config), LatticeState::from_key(tr.attractor), &q);
      len = (pavise::robot::unwrap_toward(out.home_q, q) - out.home_q).norm();
    }
    path_len_sum += len;
  }
  s["stored_waypoints_histogram"] = path_hist;
  s["mean_home_path_length_rad"] = out.regions.empty() ? 0.0 : path_len_sum / static_cast<double>(out.regions.size());
}

}  // namespace

void record_statistics(const RunFacts& f, GeneratedTable* out) {
  const CtmpStats& st = f.result->stats;
  nlohmann::json& s = out->stats;
  s["goal_states"] = st.goal_states;
  s["valid_states"] = st.valid_states;
  s["covered_states"] = st.covered_states;
  s["uncovered_valid_states"] = st.uncovered_valid;
  s["regions"] = st.regions;
  s["bad_attractors"] = st.bad_attractors;
  s["rescue_regions"] = st.rescue_regions;
  s["longest_chain"] = out->max_chain;
  s["chain_histogram"] = st.chain_histogram;
  s["radius_histogram"] = st.radius_histogram;
  s["membership_margin_checks"] = f.margin_checks;
  if (left_arm(out->config)) s["left_half_checks"] = f.left_half_checks;
  s["home_paths"] = {
      {"straight", f.oracle->straight_}, {"planned", f.oracle->planned_}, {"calls", f.oracle->home_calls_}};
  s["reverified_states"] = f.reverified;
  s["direct_home_path_states"] = f.direct->count;
  s["home_clearance_m"] = out->home_clearance;
  std::size_t extra_covered = 0;
  for (std::uint16_t v : out->extra_region) extra_covered += v != pavise::kExtraNotCovered ? 1 : 0;
  s["extra"] = {{"states", out->extra_key.size()},
                {"covered", extra_covered},
                {"pairs_needing", f.extra->pairs_needing},
                {"pairs_sharing", f.extra->pairs_shared},
                {"pairs_without", f.extra->pairs_unrescued},
                {"max_per_pose", out->max_extra_per_pose},
                {"free_distance_histogram", f.extra->distance_hist}};
  home_path_statistics(*out, s);
  const std::size_t bytes = out->cell_begin.size() * 4 + out->position_code.size() * 4 + out->regions.size() * 16 +
                            out->waypoints.size() * 8 + out->extra_key.size() * 10 + sizeof(pavise::Table);
  s["table_bytes"] = bytes;
  if (out->config.direct_free_min >= 0) {
    const std::size_t dbytes = out->direct_position.size() * 2 + out->direct_bits.size() +
                               out->direct_offset_bound.size() + sizeof(pavise::DirectGoals);
    const std::size_t obytes = out->direct_offset_bound.size();
    s["direct_goals"] = {{"free_indices", {out->config.direct_free_min, out->config.direct_free_max}},
                         {"goal_states", f.direct_goals.goal_states},
                         {"valid", f.direct_goals.valid},
                         {"verified", f.direct_goals.verified},
                         {"reverified", f.direct_goals.reverified},
                         {"positions", out->direct_position.size()},
                         {"bytes", dbytes},
                         {"offset_pairs", f.direct_goals.offset_pairs},
                         {"offset_bound_bytes", obytes}};
  }
}

}  // namespace generate

namespace {

using generate::hex64;
using generate::kDeg;
using generate::num;

void quantities(const GeneratedTable& t, std::ostringstream& o) {
  const nlohmann::json& s = t.stats;
  o << "| quantity | value |\n|---|---|\n";
  if (!t.config.home_joints.empty()) {
    // An explicit home: its shield pose is an output (forward kinematics), not a request.
    o << "| home configuration given (home_joints); its shield pose (x, y, z m; roll, pitch, yaw deg) | "
      << num(t.home_shield[0]) << ", " << num(t.home_shield[1]) << ", " << num(t.home_shield[2]) << "; "
      << num(t.home_shield[3] / kDeg) << ", " << num(t.home_shield[4] / kDeg) << ", " << num(t.home_shield[5] / kDeg)
      << " |\n";
  } else {
    o << "| home shield pose (x, y, z m; roll, pitch, yaw deg) | " << t.config.home_shield[0] << ", "
      << t.config.home_shield[1] << ", " << t.config.home_shield[2] << "; " << t.config.home_shield[3] << ", "
      << t.config.home_shield[4] << ", " << t.config.home_shield[5] << " |\n";
  }
  if (t.config.home_point == "wrist") {
    o << "| home pose read as | the wrist centre (r_gripper_palm_link) and the wrist frame; the disc centre is 0.22 m "
         "ahead along its x axis (docs/tables.md, \"Homes\") |\n";
  }
  if (generate::left_arm(t.config)) {
    o << "| arm | LEFT: the direct left-arm patch (left IK checked by KDL's FK on the left chain, the left arm's own "
         "FCL geometry, the left half of the cap); each state is labelled by its mirror image on the right lattice "
         "(docs/tables.md, \"The left patch\"). Not a table to plan with |\n"
      << "| goal states proven in the left half of the cap | " << s.value("left_half_checks", 0) << " |\n"
      << "| right arm in the tables' world | the mirror of the home, with its shield: ";
    for (int j = 0; j < 7; ++j) o << num(t.other_arm_q[static_cast<std::size_t>(j)]) << (j < 6 ? ", " : " |\n");
  } else if (t.config.other_arm == "mirrored_home") {
    o << "| left arm in the tables' world | the mirror of the home, with its shield: ";
    for (int j = 0; j < 7; ++j) o << num(t.other_arm_q[static_cast<std::size_t>(j)]) << (j < 6 ? ", " : " |\n");
  }
  o << "| home shield x actually used [m] | " << num(t.home_x)
    << (t.config.home_point == "wrist"
            ? " (the disc ahead of the wrist pose)"
            : (t.home_x != t.config.home_shield[0] ? " (the requested pose is out of reach: see docs/tables.md)" : ""))
    << " |\n"
    << "| home joints [rad] | ";
  for (int j = 0; j < 7; ++j) o << num(t.home_q(j)) << (j < 6 ? ", " : " |\n");
  o << "| home clearance [m] | " << s.value("home_clearance_m", 0.0) << " |\n"
    << "| G_S states | " << s.value("goal_states", 0) << " |\n"
    << "| valid states (IK + collision free) | " << s.value("valid_states", 0) << " |\n"
    << "| extra goal states (free angle outside the window) / covered | " << s["extra"].value("states", 0) << " / "
    << s["extra"].value("covered", 0) << " |\n"
    << "| (cell, direction) pairs with no valid window candidate / sharing an earlier pair's extra state / "
       "left without one | "
    << s["extra"].value("pairs_needing", 0) << " / " << s["extra"].value("pairs_sharing", 0) << " / "
    << s["extra"].value("pairs_without", 0) << " |\n"
    << "| most extra states per (cell, yaw, pitch) | " << s["extra"].value("max_per_pose", 0) << " |\n"
    << "| covered states (verified) | " << s.value("covered_states", 0) << " |\n"
    << "| valid but not covered | " << s.value("uncovered_valid_states", 0) << " |\n"
    << "| subregions | " << s.value("regions", 0) << " |\n"
    << "| attractors whose home path failed | " << s.value("bad_attractors", 0) << " |\n"
    << "| longest greedy chain [steps] | " << s.value("longest_chain", 0) << " |\n"
    << "| largest directory cell [states] | " << t.max_cell_states << " |\n"
    << "| covered states with a verified direct segment from home | " << s.value("direct_home_path_states", 0) << " |\n"
    << "| home paths straight / planned | " << s["home_paths"].value("straight", 0) << " / "
    << s["home_paths"].value("planned", 0) << " |\n"
    << "| longest stored path [waypoints after home] | " << t.max_path_count << " |\n"
    << "| mean home path length [rad, joint space] | " << s.value("mean_home_path_length_rad", 0.0) << " |\n"
    << "| table bytes (arrays + header) | " << s.value("table_bytes", 0) << " |\n"
    << "| re-verified through the runtime lookup + greedy walk | " << s.value("reverified_states", 0) << " |\n";
  if (s.contains("direct_goals")) {
    const nlohmann::json& d = s["direct_goals"];
    const std::size_t verified = d.value("verified", std::size_t{0}),
                      bytes = d.value("bytes", std::size_t{0}) - d.value("offset_bound_bytes", std::size_t{0});
    char per_state[32];
    std::snprintf(per_state, sizeof per_state, "%.3f",
                  verified ? static_cast<double>(bytes) / static_cast<double>(verified) : 0.0);
    o << "| direct goal states (gen/direct_" << t.config.name << ".cpp): free-angle indices | "
      << d["free_indices"][0].get<int>() << " .. " << d["free_indices"][1].get<int>() << " (the table's "
      << t.config.free_min << " .. " << t.config.free_max << " stay in its index) |\n"
      << "| G_S states of the wider window outside the table's / valid / with a verified direct segment | "
      << d.value("goal_states", 0) << " / " << d.value("valid", 0) << " / " << verified << " |\n"
      << "| direct goal states: shared positions / bytes / bytes per state | " << d.value("positions", 0) << " / "
      << bytes << " / " << per_state << " |\n"
      << "| direct goal states re-checked through the runtime lookup | " << d.value("reverified", 0) << " |\n"
      << "| offset bounds (shield-centre offsets): (orientation, position) pairs with a direct plan / bytes | "
      << d.value("offset_pairs", 0) << " / " << d.value("offset_bound_bytes", 0) << " |\n";
  }
  o << "\n";
}

void histograms(const nlohmann::json& s, std::ostringstream& o) {
  // std::map with integer keys serialises as [[key, count], ...], with string keys as an object.
  auto histogram = [&o](const nlohmann::json& h) {
    if (h.is_object()) {
      for (auto it = h.begin(); it != h.end(); ++it) o << it.key() << ": " << it.value() << "  ";
    } else {
      for (const auto& kv : h) o << kv.at(0) << ": " << kv.at(1) << "  ";
    }
  };
  o << "Greedy chain length [steps] → covered states: ";
  histogram(s["chain_histogram"]);
  o << "\n\nSubregion radius [h units] → subregions: ";
  histogram(s["radius_histogram"]);
  o << "\n\nStored waypoints after home → subregions: ";
  histogram(s["stored_waypoints_histogram"]);
  o << "\n\nExtra goal states: free-angle distance from the window [steps of 2.5°] → states: ";
  histogram(s["extra"]["free_distance_histogram"]);
  o << "\n\n";
}

void coverage_section(const GeneratedTable& t, std::ostringstream& o) {
  const nlohmann::json& c = t.stats["coverage"];
  o << "## Task-space coverage\n\n"
    << "Every 2 cm cell of the right half of the cap that holds a surface point (" << c.value("surface_cells", 0)
    << " cells) × the 33 incoming directions of the §IV protocol on a 10° grid (yaw 0, −10, −20°; pitch −50 … 50°), "
    << "measured independently of the search. Reachable: some lattice state of the cell with that orientation, "
    << "over all 36 rolls × all 102 free angles, is collision free (FCL), each state mapped to its one "
    << "configuration by the IK rule. Covered: the table covers one of the planner's goal candidates "
    << "(goal_candidates(), extra goal states included).\n\n"
    << "| class | (cell, direction) pairs |\n|---|---|\n"
    << "| covered | " << c.value("covered", 0) << " |\n"
    << "| reachable, not covered | " << c.value("reachable_not_covered", 0) << " |\n"
    << "| unreachable | " << c.value("unreachable", 0) << " |\n"
    << "| in collision | " << c.value("in_collision", 0) << " |\n"
    << "| reachable fraction of the cap | " << c.value("reachable_fraction", 0.0) << " |\n"
    << "| covered / reachable | " << c.value("covered_of_reachable", 0.0) << " |\n"
    << "| not reachable by the IK rule, collision free on another IK branch (never coverable) | "
    << c.value("collision_free_on_another_ik_branch_only", 0) << " |\n\n"
    << "Map: `table_" << t.config.name << ".coverage.svg` (rows pitch, columns yaw; each square a cell seen "
    << "from the front, y left to right, z up).\n\n";
}

}  // namespace

std::string emit_report(const GeneratedTable& t, const std::string& config_path) {
  std::ostringstream o;
  o << "# Table " << t.config.name << "\n\n"
    << "Generated by " << generate::kGeneratorVersion << " from `" << config_path << "` (inputs hash "
    << hex64(t.inputs_hash) << "). Do not edit: rerun `pavise generate --config " << config_path << " --out gen/`.\n\n";
  quantities(t, o);
  histograms(t.stats, o);
  if (t.stats.contains("coverage")) coverage_section(t, o);
  o << "## Configuration\n\n```json\n" << t.config.to_json().dump(2) << "\n```\n";
  return o.str();
}

}  // namespace pavise_host
