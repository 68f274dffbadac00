#pragma once
// `pavise simulate --perception stereo`: the closed-loop evaluation (host_tools/lib/closed_loop.hpp) from the CLI.
#include <cstddef>
#include <string>
#include <vector>

#include "closed_loop.hpp"

namespace pavise_cli {

struct StereoSimulateOptions {
  pavise_host::ClosedLoopOptions loop;
  std::string table;                //!< empty: the default table
  std::vector<double> noise_sweep;  //!< noise scales of the blocked-share sweep (empty: no sweep)
  std::string markdown_path, json_path, plots_dir;
  std::string export_measurements;  //!< JSON lines of one throw's measurement stream
  std::size_t export_throw = 0;     //!< index of that throw in the seeded sequence
  std::string export_path;          //!< replay file (JSON) of the blocker's first export_throws replanned throws
  std::size_t export_throws = 3;
  bool quiet = false;
};

int run_simulate_stereo(const StereoSimulateOptions& o);

}  // namespace pavise_cli
