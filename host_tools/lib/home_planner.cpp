//! @file home_planner.cpp
//! Straight segment or OMPL RRTConnect + bounded simplification, with per-call seeding (see home_planner.hpp).
//!
//! Determinism. OMPL's RNG draws its seed from a process-wide generator in creation order, so two planners built in
//! two threads would get seeds that depend on scheduling, and ompl::RNG::setSeed only fixes the sequence, not who
//! gets which member of it. Instead, every RNG that can influence the result is re-seeded per object right after
//! construction (before any number is drawn) with RNG::setLocalSeed:
//!   - the state sampler: our allocator returns a RealVectorStateSampler subclass seeded from (seed, allocation #);
//!   - the planner's own rng_ (RRTConnect subclass; seeded whether or not this OMPL version draws from it);
//!   - the PathSimplifier's rng_ (subclass).
//! The default nearest-neighbour structure (GNAT) picks pivots with a GreedyKCenters RNG we cannot reach, so the
//! deterministic planner uses NearestNeighborsLinear (exact; ties go to the earliest added motion). The search ends
//! only by counting termination-condition evaluations; the wall clock can only turn a run into kTimeCap.
//! Proven by test_home_planner: repeated calls, 4 threads and a second process give the same bits (an RNG left on
//! OMPL's default seeding would differ between any two instances), and another seed gives another path.

#include "home_planner.hpp"

#include <pavise/robot.hpp>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <set>

#include "hash.hpp"

namespace pavise_host {

const char* to_string(HomePathStatus s) {
  switch (s) {
    case HomePathStatus::kOk:
      return "ok";
    case HomePathStatus::kInvalidInput:
      return "invalid_input";
    case HomePathStatus::kStartInCollision:
      return "start_in_collision";
    case HomePathStatus::kGoalInCollision:
      return "goal_in_collision";
    case HomePathStatus::kNoPath:
      return "no_path";
    case HomePathStatus::kTimeCap:
      return "time_cap";
    case HomePathStatus::kVerifyFailed:
      return "verify_failed";
    case HomePathStatus::kPlannerError:
      return "planner_error";
  }
  return "?";
}

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

constexpr double kPi = pavise::robot::kPi;
constexpr double kTwoPi = pavise::robot::kTwoPi;
//! Lower bound on the attempts of each simplification call (OMPL's default is the path's state count, which is only
//! 3 or 4 for a short RRTConnect path).
constexpr unsigned kMinSimplifySteps = 16;
//! Hard cap on simplify_rounds, whatever the options say.
constexpr unsigned kMaxSimplifyRounds = 100;

double elapsed_us(Clock::time_point t0) { return std::chrono::duration<double, std::micro>(Clock::now() - t0).count(); }

//! One splitmix64 step from (seed, stream): decorrelated 32-bit seeds per (seed, stream), never 0.
std::uint32_t derive_seed(std::uint32_t seed, std::uint32_t stream) {
  std::uint64_t state = static_cast<std::uint64_t>(seed) << 32 | stream;
  const auto s = static_cast<std::uint32_t>(splitmix64(state));
  return s == 0 ? 1u : s;
}

enum SeedStream : std::uint32_t { kPlannerStream = 1, kSimplifierStream = 2, kSamplerStreamBase = 100 };

ArmConfig to_config(const ob::State* s) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  ArmConfig q;
  for (int j = 0; j < kArmJoints; ++j) q(j) = v[j];
  return q;
}

void from_config(const ArmConfig& q, ob::State* s) {
  double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int j = 0; j < kArmJoints; ++j) v[j] = q(j);
}

//! Bit pattern of a directed segment (a, b): the key of segments already checked exactly as they will be stored.
using SegmentKey = std::array<std::uint64_t, 2 * kArmJoints>;

SegmentKey segment_key(const ArmConfig& a, const ArmConfig& b) {
  SegmentKey k;
  std::memcpy(k.data(), a.data(), sizeof(double) * kArmJoints);
  std::memcpy(k.data() + kArmJoints, b.data(), sizeof(double) * kArmJoints);
  return k;
}

//! Per-call bookkeeping shared by the checkers (one call = one thread, so no locking).
struct Counters {
  std::uint64_t checks = 0;  //!< configurations checked
  //! Directed segments that passed check_segment(a, b, true), i.e. the stored-path check itself.
  std::set<SegmentKey> verified;

  //! check_segment(a, b, true), remembered when valid.
  bool segment_valid(const CollisionWorld& w, const ArmConfig& a, const ArmConfig& b) {
    const SegmentKey k = segment_key(a, b);
    if (verified.count(k) != 0) return true;
    const SegmentReport r = w.check_segment(a, b, /*check_endpoints=*/true);
    checks += static_cast<std::uint64_t>(r.states_checked);
    if (r.valid) verified.insert(k);
    return r.valid;
  }
  //! Every segment of the path, end points included, as stored.
  bool path_valid(const CollisionWorld& w, const std::vector<ArmConfig>& p) {
    for (std::size_t i = 1; i < p.size(); ++i) {
      if (!segment_valid(w, p[i - 1], p[i])) return false;
    }
    return p.size() >= 2;
  }
};

class WorldValidityChecker : public ob::StateValidityChecker {
 public:
  WorldValidityChecker(const ob::SpaceInformationPtr& si, const CollisionWorld& w, Counters& c)
      : ob::StateValidityChecker(si), world_(w), counters_(c) {}
  bool isValid(const ob::State* s) const override {
    ++counters_.checks;
    return world_.is_valid(to_config(s));
  }

 private:
  const CollisionWorld& world_;
  Counters& counters_;
};

//! Every edge OMPL accepts is checked exactly like a stored segment (check_segment with both end points: OMPL
//! assumes s1 valid, but PathSimplifier::shortcutPath passes interpolated states that nobody checked).
class WorldMotionValidator : public ob::MotionValidator {
 public:
  WorldMotionValidator(const ob::SpaceInformationPtr& si, const CollisionWorld& w, Counters& c)
      : ob::MotionValidator(si), world_(w), counters_(c) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = counters_.segment_valid(world_, to_config(s1), to_config(s2));
    if (ok)
      ++valid_;
    else
      ++invalid_;
    return ok;
  }

  //! Sweeps t = i/N in order (RRTConnect does not use this overload; other OMPL code may).
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const ArmConfig a = to_config(s1), b = to_config(s2);
    const int n = world_.segment_steps(a, b);
    const ArmConfig d = b - a;
    for (int i = 1; i <= n; ++i) {
      ++counters_.checks;  // same states as CollisionWorld::check_segment
      if (!world_.is_valid(i == n ? b : ArmConfig(a + d * (static_cast<double>(i) / static_cast<double>(n))))) {
        last_valid.second = static_cast<double>(i - 1) / n;
        if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
        ++invalid_;
        return false;
      }
    }
    ++valid_;
    return true;
  }

 private:
  const CollisionWorld& world_;
  Counters& counters_;
};

class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRRTConnect : public og::RRTConnect {
 public:
  explicit SeededRRTConnect(const ob::SpaceInformationPtr& si) : og::RRTConnect(si) {}
  void reseed(std::uint32_t seed) { rng_.setLocalSeed(seed); }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

void quiet_ompl_once() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

bool is_continuous(int j) { return pavise::robot::is_continuous(j); }

//! Input check shared by both entry points: finite, non-continuous joints inside the soft limits, continuous joints
//! of sane magnitude.
bool valid_config(const CollisionWorld& w, const ArmConfig& q) {
  for (int j = 0; j < kArmJoints; ++j) {
    if (!std::isfinite(q(j))) return false;
    if (is_continuous(j)) {
      if (std::fabs(q(j)) > pavise::robot::kMaxJointMagnitude) return false;
    } else if (!(q(j) >= w.lower_limits()(j) && q(j) <= w.upper_limits()(j))) {
      return false;
    }
  }
  return true;
}

bool valid_options(const PlannerOptions& o) {
  return std::isfinite(o.range) && o.range >= 0.0 && std::isfinite(o.continuous_margin) && o.continuous_margin >= 0.0 &&
         !std::isnan(o.time_cap);
}

double path_length(const std::vector<ArmConfig>& p) {
  double len = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) len += (p[i] - p[i - 1]).norm();
  return len;
}

bool same_bits(const ArmConfig& a, const ArmConfig& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * kArmJoints) == 0;
}

//! The OMPL objects of one query, built in a fixed order.
struct Problem {
  std::shared_ptr<ob::RealVectorStateSpace> space;
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
};

Problem make_problem(const CollisionWorld& w, const ArmConfig& start, const ArmConfig& goal, const PlannerOptions& opt,
                     Counters& counters) {
  Problem p;
  p.space = std::make_shared<ob::RealVectorStateSpace>(kArmJoints);
  ob::RealVectorBounds bounds(kArmJoints);
  for (int j = 0; j < kArmJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (!is_continuous(j)) {
      bounds.low[k] = w.lower_limits()(j);
      bounds.high[k] = w.upper_limits()(j);
    } else if (opt.unwrap_continuous) {
      // Start and goal are within pi of each other here, so both are at least pi/2 + margin inside.
      const double c = 0.5 * (start(j) + goal(j));
      bounds.low[k] = c - kPi - opt.continuous_margin;
      bounds.high[k] = c + kPi + opt.continuous_margin;
    } else {
      bounds.low[k] = std::min({w.lower_limits()(j), start(j), goal(j)}) - opt.continuous_margin;
      bounds.high[k] = std::max({w.upper_limits()(j), start(j), goal(j)}) + opt.continuous_margin;
    }
  }
  p.space->setBounds(bounds);
  // Every sampler gets its own seed from (seed, allocation number); the counter lives as long as the space.
  auto allocations = std::make_shared<std::uint32_t>(0);
  const std::uint32_t seed = opt.seed;
  p.space->setStateSamplerAllocator([allocations, seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, derive_seed(seed, kSamplerStreamBase + (*allocations)++));
  });
  p.si = std::make_shared<ob::SpaceInformation>(p.space);
  p.si->setStateValidityChecker(std::make_shared<WorldValidityChecker>(p.si, w, counters));
  p.si->setMotionValidator(std::make_shared<WorldMotionValidator>(p.si, w, counters));
  p.si->setup();
  p.pdef = std::make_shared<ob::ProblemDefinition>(p.si);
  ob::ScopedState<ob::RealVectorStateSpace> s(p.space), g(p.space);
  from_config(start, s.get());
  from_config(goal, g.get());
  p.pdef->setStartAndGoalStates(s, g);
  return p;
}

og::PathGeometric to_path(const ob::SpaceInformationPtr& si, const std::vector<ArmConfig>& p) {
  og::PathGeometric path(si);
  ob::State* s = si->allocState();
  for (const ArmConfig& q : p) {
    from_config(q, s);
    path.append(s);  // copies
  }
  si->freeState(s);
  return path;
}

std::vector<ArmConfig> extract(const og::PathGeometric& path) {
  std::vector<ArmConfig> out;
  out.reserve(path.getStateCount());
  for (unsigned i = 0; i < static_cast<unsigned>(path.getStateCount()); ++i) {
    const ArmConfig q = to_config(path.getState(i));
    if (out.empty() || !same_bits(out.back(), q)) out.push_back(q);
  }
  return out;
}

//! Bounded rounds of OMPL's shortening operations (each call's attempts: max(state count, kMinSimplifySteps)), with
//! a verified checkpoint: after each operation that changed the path, every segment is checked as stored (segments
//! the motion validator already accepted in that direction are not re-checked). shortcutPath keeps the remainder
//! of a cut segment, a sub-segment whose own check states were never tested; if such a piece fails, the operation
//! is undone and the search goes on from the last verified path. Returns the verified path (`best` on entry must be
//! verified).
std::vector<ArmConfig> simplify(const CollisionWorld& w, Counters& counters, const ob::SpaceInformationPtr& si,
                                og::PathSimplifier& ps, std::vector<ArmConfig> best, unsigned rounds) {
  rounds = std::min(rounds, kMaxSimplifyRounds);
  og::PathGeometric path = to_path(si, best);
  enum Op { kReduce, kCollapse, kShortcut, kOps };
  for (unsigned r = 0; r < rounds; ++r) {
    bool improved = false;
    for (int op = 0; op < kOps; ++op) {
      const unsigned steps = std::max(static_cast<unsigned>(path.getStateCount()), kMinSimplifySteps);
      bool changed = false;
      if (op == kReduce) changed = ps.reduceVertices(path, steps, steps);
      if (op == kCollapse) changed = ps.collapseCloseVertices(path, steps, steps);
      if (op == kShortcut) changed = ps.shortcutPath(path, steps, steps);
      if (!changed) continue;
      std::vector<ArmConfig> cand = extract(path);
      if (counters.path_valid(w, cand)) {
        improved = improved || cand != best;
        best = std::move(cand);
      } else {
        path = to_path(si, best);
      }
    }
    if (!improved) break;
  }
  return best;
}

//! Input checks and goal unwrapping shared by both entry points; returns kOk to go on.
HomePathStatus prepare(const CollisionWorld& w, const ArmConfig& start, const ArmConfig& goal,
                       const PlannerOptions& opt, ArmConfig& goal_u, Counters& counters) {
  if (!valid_options(opt) || !valid_config(w, start) || !valid_config(w, goal)) return HomePathStatus::kInvalidInput;
  goal_u = opt.unwrap_continuous ? unwrap_goal(start, goal) : goal;
  counters.checks += 2;
  if (!w.is_valid(start)) return HomePathStatus::kStartInCollision;
  if (!w.is_valid(goal_u)) return HomePathStatus::kGoalInCollision;
  return HomePathStatus::kOk;
}

}  // namespace

ArmConfig unwrap_goal(const ArmConfig& start, const ArmConfig& goal) {
  ArmConfig g = goal;
  for (int j = 0; j < kArmJoints; ++j) {
    if (!is_continuous(j)) continue;
    const double turns = std::round((goal(j) - start(j)) / kTwoPi);
    if (turns != 0.0) g(j) = goal(j) - turns * kTwoPi;
  }
  return g;
}

std::uint64_t path_digest(const std::vector<ArmConfig>& waypoints) {
  std::uint64_t h = kFnv1aOffset;
  for (const ArmConfig& q : waypoints) {
    for (int j = 0; j < kArmJoints; ++j) {
      std::uint64_t bits;
      const double v = q(j);
      std::memcpy(&bits, &v, sizeof bits);
      h = fnv1a64_le(h, bits);
    }
  }
  return h;
}

HomePath plan_joint_path(const CollisionWorld& world, const ArmConfig& start, const ArmConfig& goal,
                         const PlannerOptions& opt) {
  const Clock::time_point t0 = Clock::now();
  HomePath out;
  Counters counters;
  const auto finish = [&](HomePathStatus s) {
    out.status = s;
    if (s != HomePathStatus::kOk) out.waypoints.clear();
    out.length = path_length(out.waypoints);
    out.collision_checks = counters.checks;
    out.planning_time_us = elapsed_us(t0);
    return out;
  };
  ArmConfig goal_u = goal;
  const HomePathStatus pre = prepare(world, start, goal, opt, goal_u, counters);
  out.goal_unwrapped = goal_u;
  if (pre != HomePathStatus::kOk) return finish(pre);

  if (opt.try_straight) {
    const SegmentReport r = world.check_segment(start, goal_u, /*check_endpoints=*/false);
    counters.checks += static_cast<std::uint64_t>(r.states_checked);
    if (r.valid) {
      out.straight = true;
      out.waypoints = {start, goal_u};
      if (same_bits(start, goal_u)) out.waypoints.pop_back();
      return finish(HomePathStatus::kOk);
    }
  }
  if (opt.quiet_ompl) quiet_ompl_once();

  try {
    Problem p = make_problem(world, start, goal_u, opt, counters);
    auto planner = std::make_shared<SeededRRTConnect>(p.si);
    if (opt.range > 0.0) planner->setRange(opt.range);
    planner->setProblemDefinition(p.pdef);
    planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();  // also runs setup()
    planner->reseed(derive_seed(opt.seed, kPlannerStream));

    std::uint64_t evaluations = 0;
    bool time_hit = false;
    const bool capped = opt.time_cap > 0.0;
    const Clock::time_point deadline =
        t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(capped ? opt.time_cap : 0.0));
    const ob::PlannerTerminationCondition ptc([&]() -> bool {
      if (time_hit || evaluations >= opt.max_iterations) return true;
      ++evaluations;
      if (capped && Clock::now() >= deadline) time_hit = true;
      return time_hit;
    });
    const ob::PlannerStatus st = planner->solve(ptc);
    out.iterations = evaluations;
    if (time_hit) return finish(HomePathStatus::kTimeCap);
    if (st != ob::PlannerStatus::EXACT_SOLUTION || !p.pdef->hasExactSolution()) {
      return finish(evaluations >= opt.max_iterations ? HomePathStatus::kNoPath : HomePathStatus::kPlannerError);
    }
    const std::vector<ArmConfig> raw = extract(*p.pdef->getSolutionPath()->as<og::PathGeometric>());
    out.raw_waypoints = raw.size();
    // Every RRTConnect edge was accepted in path direction, so this only re-checks what OMPL did not.
    if (!counters.path_valid(world, raw)) return finish(HomePathStatus::kVerifyFailed);
    SeededSimplifier ps(p.si, derive_seed(opt.seed, kSimplifierStream));
    out.waypoints = simplify(world, counters, p.si, ps, raw, opt.simplify_rounds);
  } catch (const std::exception&) {
    return finish(HomePathStatus::kPlannerError);
  }

  // Verify as stored: exact end points, and every segment at the 1 cm bound, end points included.
  if (out.waypoints.size() < 2 || !same_bits(out.waypoints.front(), start) ||
      !same_bits(out.waypoints.back(), goal_u)) {
    return finish(HomePathStatus::kVerifyFailed);
  }
  for (std::size_t i = 1; i < out.waypoints.size(); ++i) {
    const SegmentReport r = world.check_segment(out.waypoints[i - 1], out.waypoints[i], /*check_endpoints=*/true);
    counters.checks += static_cast<std::uint64_t>(r.states_checked);
    if (!r.valid) return finish(HomePathStatus::kVerifyFailed);
  }
  return finish(HomePathStatus::kOk);
}

BaselineResult rrt_connect_baseline(const CollisionWorld& world, const ArmConfig& start, const ArmConfig& goal,
                                    const PlannerOptions& opt) {
  BaselineResult out;
  Counters counters;
  ArmConfig goal_u = goal;
  out.status = prepare(world, start, goal, opt, goal_u, counters);
  if (out.status != HomePathStatus::kOk) return out;
  if (!(opt.time_cap > 0.0)) {
    out.status = HomePathStatus::kInvalidInput;
    return out;
  }
  if (opt.quiet_ompl) quiet_ompl_once();
  try {
    const Clock::time_point t0 = Clock::now();
    Problem p = make_problem(world, start, goal_u, opt, counters);
    auto planner = std::make_shared<SeededRRTConnect>(p.si);  // default nearest neighbours (GNAT)
    if (opt.range > 0.0) planner->setRange(opt.range);
    planner->setProblemDefinition(p.pdef);
    planner->setup();
    planner->reseed(derive_seed(opt.seed, kPlannerStream));
    out.setup_us = elapsed_us(t0);

    const Clock::time_point t1 = Clock::now();
    const Clock::time_point deadline =
        t1 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.time_cap));
    std::uint64_t evaluations = 0;
    const ob::PlannerTerminationCondition ptc([&]() -> bool {
      ++evaluations;
      return Clock::now() >= deadline;
    });
    const ob::PlannerStatus st = planner->solve(ptc);
    out.solve_us = elapsed_us(t1);
    out.first_solution_us = out.setup_us + out.solve_us;
    out.iterations = evaluations;
    if (st != ob::PlannerStatus::EXACT_SOLUTION || !p.pdef->hasExactSolution()) {
      out.status = HomePathStatus::kTimeCap;
      return out;
    }
    out.raw_path = extract(*p.pdef->getSolutionPath()->as<og::PathGeometric>());
    out.raw_waypoints = out.raw_path.size();
    out.raw_length = path_length(out.raw_path);

    const Clock::time_point t2 = Clock::now();
    if (!counters.path_valid(world, out.raw_path)) {
      out.status = HomePathStatus::kVerifyFailed;
      return out;
    }
    SeededSimplifier ps(p.si, derive_seed(opt.seed, kSimplifierStream));
    out.simplified_path = simplify(world, counters, p.si, ps, out.raw_path, opt.simplify_rounds);
    out.simplify_us = elapsed_us(t2);
    out.with_shortcut_us = out.first_solution_us + out.simplify_us;
    out.simplified_waypoints = out.simplified_path.size();
    out.simplified_length = path_length(out.simplified_path);
    out.status = HomePathStatus::kOk;
  } catch (const std::exception&) {
    out.status = HomePathStatus::kPlannerError;
  }
  return out;
}

}  // namespace pavise_host
