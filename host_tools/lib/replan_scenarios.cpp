#include "replan_scenarios.hpp"

#include <cmath>
#include <pavise/landing.hpp>
#include <stdexcept>

namespace pavise_host {

ReplanScenarioSampler::ReplanScenarioSampler(const pavise::Planner& planner, std::uint64_t seed,
                                             ReplanScenarioOptions options)
    : planner_(planner), throws_(seed, options.throws), state_(seed ^ 0x5EB1A45CE7A1105ull), options_(options) {
  if (!planner.ready()) throw std::invalid_argument("ReplanScenarioSampler: the planner is not set up");
}

double ReplanScenarioSampler::uniform(double lo, double hi) {
  // SplitMix64, as in ThrowSampler: the same draws on every platform.
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
}

ReplanScenario ReplanScenarioSampler::next(pavise::Plan* plan) {
  if (plan == nullptr) throw std::invalid_argument("ReplanScenarioSampler::next: null plan");
  const pavise::SphericalCap& cap = planner_.goal().cap.params.surface;
  for (int redraw = 0; redraw < 100000; ++redraw) {  // a throw plans with status ok about half the time
    ReplanScenario s;
    s.first = throws_.next();
    if (planner_.plan(s.first.start, plan) != pavise::Status::kOk) continue;
    const double splice = uniform(0.0, plan->execution_time);
    s.reaction_latency = uniform(0.0, std::fmin(options_.max_latency, splice));
    s.elapsed = splice - s.reaction_latency;
    s.first_landing = plan->landing.point;
    // Where the object is now, and the flight time left to the first landing.
    const pavise::Vec3 now = object_position(s.first.start, s.elapsed);
    const double remaining = plan->landing.time - s.elapsed;
    // A tangent frame of the sphere at the first landing.
    const pavise::Vec3 n = (s.first_landing - cap.centre).normalized();
    const pavise::Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    for (std::uint32_t a = 0; a < options_.max_attempts; ++a) {
      const double r = options_.max_shift * std::sqrt(uniform(0.0, 1.0)), phi = uniform(0.0, 2.0 * M_PI);
      const pavise::Vec3 off = s.first_landing + r * (std::cos(phi) * e1 + std::sin(phi) * e2);
      const pavise::Vec3 target = cap.centre + cap.radius * (off - cap.centre).normalized();
      const double T = remaining * (1.0 + uniform(-options_.arrival_jitter, options_.arrival_jitter));
      if (!(T > 0.0)) continue;
      s.second.position = now;
      s.second.velocity = (target - now) / T + pavise::Vec3(0.0, 0.0, 0.5 * pavise::kGravity * T);
      const pavise::LandingPrediction l = pavise::predict_landing(s.second, cap);
      if (l.status != pavise::Status::kOk) continue;
      s.second_landing = l.point;
      s.shift = (l.point - s.first_landing).norm();
      if (!(s.shift <= options_.max_shift)) continue;
      s.index = index_++;
      return s;
    }
  }
  throw std::runtime_error("ReplanScenarioSampler: no scenario after 100000 throws");
}

}  // namespace pavise_host
