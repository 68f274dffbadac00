// Arbitrary bytes -> object states -> predict_landing and plan_block on the default table. Any crash, sanitizer
// report, NaN in a result, or a plan that breaks its own invariants stops the fuzzer.
#include <pavise/landing.hpp>
#include <pavise/planner.hpp>
#include <pavise/tables.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace {

void require(bool ok) {
  if (!ok) __builtin_trap();
}

pavise::Plan g_plan;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Six doubles from the bytes (zero-padded); a seventh byte, if any, picks the choice rule.
  double v[6] = {0, 0, 0, 0, 0, 0};
  std::memcpy(v, data, size < sizeof v ? size : sizeof v);
  pavise::ObjectState s;
  s.position = pavise::Vec3(v[0], v[1], v[2]);
  s.velocity = pavise::Vec3(v[3], v[4], v[5]);
  pavise::PlanOptions opt;
  if (size > sizeof v && (data[sizeof v] & 1u) != 0) opt.choice = pavise::Choice::kFirstCandidate;

  const pavise::LandingPrediction l = pavise::predict_landing(s);
  if (l.has_landing) require(std::isfinite(l.time) && l.time > 0.0 && l.point.allFinite() && l.velocity.allFinite());

  const pavise::Status st = pavise::plan_block(pavise::default_table(), s, opt, &g_plan);
  require(st == g_plan.status);
  if (g_plan.has_plan) {
    require(st == pavise::Status::kOk || st == pavise::Status::kLate);
    require(std::isfinite(g_plan.execution_time) && std::isfinite(g_plan.margin));
    require(g_plan.trajectory.waypoints.size() >= 2);
    for (const pavise::JointVector& q : g_plan.trajectory.waypoints) require(q.allFinite());
  } else {
    require(st != pavise::Status::kOk && st != pavise::Status::kLate);
  }
  return 0;
}
