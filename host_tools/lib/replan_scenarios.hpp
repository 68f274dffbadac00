#pragma once
// Seeded mid-motion replanning scenarios (docs/planner.md, "Replanning"): a throw of the paper's §IV protocol and
// its plan (the current motion), a splice time during that motion, and a second estimate of the object whose landing
// lies up to max_shift from the first one's. Shared by the replan verification test, the replan benchmark and the
// CLI's checks. Host only; deterministic on every platform (SplitMix64 draws, + - * / and sqrt only in the law).
#include <cstdint>
#include <pavise/planner.hpp>

#include "throws.hpp"

namespace pavise_host {

struct ReplanScenarioOptions {
  double max_shift = 0.3;           //!< [m] largest distance between the two landings
  double max_latency = 0.05;        //!< [s] reaction latency drawn uniformly in [0, min(this, splice time)]
  double arrival_jitter = 0.1;      //!< relative: the second estimate's remaining flight time is scaled by 1 +- this
  std::uint32_t max_attempts = 64;  //!< draws of a second landing per scenario before the scenario is redrawn
  //! The first throws' distribution (default: the §IV protocol's right half; azimuth_max = 0.4 for the full arc,
  //! whose left half a two-arm table serves with the left arm).
  ThrowDistribution throws{};
};

//! One scenario. Times are on the current plan's clock: its trajectory starts at 0.
struct ReplanScenario {
  std::uint64_t index = 0;        //!< position in the seeded sequence
  Throw first;                    //!< the throw the current plan was made for (status ok)
  double elapsed = 0.0;           //!< [s] when the second estimate arrives (the replan's "now")
  double reaction_latency = 0.0;  //!< [s] the arm follows the current plan until elapsed + this (the splice)
  pavise::ObjectState second;     //!< the second estimate of the object, at `elapsed`
  pavise::Vec3 first_landing = pavise::Vec3::Zero();   //!< [m]
  pavise::Vec3 second_landing = pavise::Vec3::Zero();  //!< [m] predicted from `second`
  double shift = 0.0;                                  //!< [m] |second_landing - first_landing| <= max_shift
  double splice_time() const { return elapsed + reaction_latency; }
};

//! Draws scenarios for one planner: throws of the §IV protocol until one plans with status ok; the splice uniformly
//! in (0, execution_time); a latency; then the second estimate: from where the object is at `elapsed` (on its first
//! parabola), the parabola to a point of the cap within max_shift of the first landing (uniform in a tangent disc,
//! projected on the sphere), arriving after the remaining flight time times 1 +- arrival_jitter. A second estimate
//! whose predicted landing is off the cap or further than max_shift is redrawn.
class ReplanScenarioSampler {
 public:
  ReplanScenarioSampler(const pavise::Planner& planner, std::uint64_t seed, ReplanScenarioOptions options = {});
  //! The next scenario; `plan` (not null) gets the current plan (the first throw's).
  ReplanScenario next(pavise::Plan* plan);

 private:
  double uniform(double lo, double hi);
  const pavise::Planner& planner_;
  ThrowSampler throws_;
  std::uint64_t state_;
  std::uint64_t index_ = 0;
  ReplanScenarioOptions options_;
};

}  // namespace pavise_host
