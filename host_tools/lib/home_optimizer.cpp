#include "home_optimizer.hpp"

#include <pavise/ctmp/table_index.hpp>
#include <pavise/landing.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/trajectory.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "progress.hpp"
#include "throws.hpp"

namespace pavise_host {
namespace {

using pavise::JointVector;

// Runs f(k) for k in [0, n) on `threads` threads, item k on thread k % threads: each item's result is its own, so
// the caller's ordered reduction gives the same answer for any thread count.
template <class F>
void parallel_items(std::size_t n, int threads, F&& f) {
  const int t = std::max(1, threads);
  if (t == 1 || n < 2) {
    for (std::size_t k = 0; k < n; ++k) f(k);
    return;
  }
  std::vector<std::thread> pool;
  for (int w = 0; w < t; ++w) {
    pool.emplace_back([&, w] {
      for (std::size_t k = static_cast<std::size_t>(w); k < n; k += static_cast<std::size_t>(t)) f(k);
    });
  }
  for (std::thread& th : pool) th.join();
}

// The limits a home must respect: the soft limits, continuous joints within [-pi, pi] [rad].
double limit_violation(const JointVector& h) {
  const JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  double v = 0.0;
  for (int j = 0; j < pavise::kArmJoints; ++j) {
    const double l = pavise::robot::is_continuous(j) ? -pavise::robot::kPi : lo(j);
    const double u = pavise::robot::is_continuous(j) ? pavise::robot::kPi : hi(j);
    if (!std::isfinite(h(j))) return 1e9;
    v += std::max(0.0, l - h(j)) + std::max(0.0, h(j) - u);
  }
  return v;
}

// One throw's best in-time candidate from `home`: true and its execution time, or false.
bool throw_in_time(const ThrowGoals::Item& it, const CollisionWorld& world, const JointVector& home,
                   const HomeOptimizerOptions& o, pavise::Trajectory& scratch, double* execution) {
  std::vector<std::pair<double, std::size_t>> timed;
  timed.reserve(it.goals.size());
  std::vector<JointVector> unwrapped(it.goals.size());
  for (std::size_t k = 0; k < it.goals.size(); ++k) {
    unwrapped[k] = pavise::robot::unwrap_toward(home, it.goals[k]);
    const JointVector w[2] = {home, unwrapped[k]};
    if (pavise::time_path(w, 2, o.limits.limits, pavise::TimingOptions{}, &scratch) != pavise::Status::kOk) continue;
    const double deadline = k < it.deadline.size() ? it.deadline[k] : it.arrival;
    if (scratch.duration <= deadline) timed.emplace_back(scratch.duration, k);  // the planner's kOk: margin >= 0
  }
  std::sort(timed.begin(), timed.end());  // ties: candidate order
  for (const auto& c : timed) {
    const JointVector& q = unwrapped[c.second];
    if (!world.check_segment(home, q, false).valid) continue;  // goal and home were checked already
    if (o.mirror && !world.is_segment_mirror_clear(home, q, home, o.motion_mirror_margin)) continue;
    *execution = c.first;
    return true;
  }
  return false;
}

// Portable normal deviates from a 64-bit Mersenne Twister (Box-Muller), so the search does not depend on the
// standard library's distributions.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double next() {
    if (have_) {
      have_ = false;
      return spare_;
    }
    double u1 = 0.0;
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * pavise::robot::kPi * u2);
    have_ = true;
    return r * std::cos(2.0 * pavise::robot::kPi * u2);
  }

 private:
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 rng_;
  bool have_ = false;
  double spare_ = 0.0;
};

// The goal set's shield-centre offsets (PlanOptions::shield_offset): every state of G_S of the runtime's offset
// poses (offset_goal_poses, all bounds), at the free angles of the direct goal states' window, after the centred
// candidates and without repeating one; each with the time the object crosses its disc plane.
void add_offset_goals(const pavise::Table& table, const pavise::DirectGoals& dg, const pavise::TableGoal& goal,
                      const pavise::LandingPrediction& l, double radius, std::vector<pavise::LatticeState>* keep,
                      std::vector<double>* deadline) {
  std::set<std::uint64_t> seen;
  for (const auto& s : *keep) seen.insert(s.key());
  std::vector<pavise::OffsetPose> poses(2048);
  const std::size_t n = pavise::offset_goal_poses(table, dg, l, radius, INFINITY, poses.data(), poses.size());
  if (n > poses.size()) throw std::runtime_error("offset goal poses: more than the study's capacity");
  for (std::size_t k = 0; k < n; ++k) {
    for (int fa = dg.free_min; fa <= dg.free_max; ++fa) {
      pavise::LatticeState s = poses[k].state;
      s.i[pavise::kAxisFree] = static_cast<std::int16_t>(fa);
      if (seen.count(s.key()) || !pavise::table_goal_contains(goal, s)) continue;
      seen.insert(s.key());
      keep->push_back(s);
      deadline->push_back(poses[k].crossing_time);
    }
  }
}

// The cone study: the lattice orientations beyond the +-1 neighbours of the snapped ideal normal (up to 4 yaw and 3
// pitch steps away) whose normal lies within `cone` of the ideal one, at the landing cell, with the window's free
// angles and rolls, those in G_S not already candidates.
void add_cone_goals(const pavise::Table& reference, const pavise::TableGoal& goal, const pavise::LandingPrediction& l,
                    double cone, std::vector<pavise::LatticeState>* keep, std::vector<double>* deadline) {
  std::set<std::uint64_t> seen;
  for (const auto& s : *keep) seen.insert(s.key());
  const pavise::LatticeSpec& spec = reference.spec;
  const pavise::Vec3 n = -l.velocity.normalized();
  pavise::LatticeState base;
  if (pavise::snap_euler(spec, l.point, 0.0, -std::asin(std::clamp(n.z(), -1.0, 1.0)), std::atan2(n.y(), n.x()),
                         pavise::axis_value(spec.axis[pavise::kAxisFree], reference.goal.free_min),
                         &base) != pavise::Status::kOk)
    return;
  const int yaw_count = spec.axis[pavise::kAxisYaw].count;
  for (int dy = -4; dy <= 4; ++dy) {
    for (int dp = -3; dp <= 3; ++dp) {
      if (std::abs(dy) <= 1 && std::abs(dp) <= 1) continue;  // the planner's own orientations
      pavise::LatticeState s = base;
      s.i[pavise::kAxisYaw] =
          static_cast<std::int16_t>(((base.i[pavise::kAxisYaw] + dy) % yaw_count + yaw_count) % yaw_count);
      s.i[pavise::kAxisPitch] = static_cast<std::int16_t>(base.i[pavise::kAxisPitch] + dp);
      if (!pavise::state_in_spec(spec, s)) continue;
      const pavise::Vec3 normal =
          pavise::rotation_zyx(0.0, pavise::axis_value(spec.axis[pavise::kAxisPitch], s.i[pavise::kAxisPitch]),
                               pavise::axis_value(spec.axis[pavise::kAxisYaw], s.i[pavise::kAxisYaw]))
              .col(0);
      if (std::acos(std::clamp(normal.dot(n), -1.0, 1.0)) > cone) continue;
      for (int roll = 0; roll < pavise::kRollMaskBits; ++roll) {
        if (!pavise::roll_mask_has(reference.goal.roll_mask, roll)) continue;
        for (int fa = reference.goal.free_min; fa <= reference.goal.free_max; ++fa) {
          s.i[pavise::kAxisRoll] = static_cast<std::int16_t>(roll);
          s.i[pavise::kAxisFree] = static_cast<std::int16_t>(fa);
          if (seen.count(s.key()) || !pavise::table_goal_contains(goal, s)) continue;
          seen.insert(s.key());
          keep->push_back(s);
          deadline->push_back(l.time);
        }
      }
    }
  }
}

}  // namespace

bool table_other_arm_mirrored(const pavise::Table& table) { return table.other_arm == pavise::OtherArm::kMirroredHome; }

JointVector mirrored_joints(const JointVector& q) {
  JointVector m = q;
  for (const int j : {0, 2, 4, 6}) m(j) = -q(j);
  return m;
}

ThrowGoals precompute_throw_goals(const pavise::Table& table, const CollisionWorld& world, std::uint64_t seed,
                                  std::size_t throws, int threads, const ThrowDistribution& dist,
                                  const pavise::DirectGoals* direct, double offset_radius, double cone) {
  // With direct goal states the goal set is the table's widened to their free-angle window (only the window's
  // bounds change; the extra goal states stay).
  pavise::Table reference = table;
  if (direct != nullptr) {
    reference.goal.free_min = direct->free_min;
    reference.goal.free_max = direct->free_max;
  }
  pavise::TableGoal goal;
  if (pavise::table_goal(reference, &goal) != pavise::Status::kOk) throw std::runtime_error("malformed table");
  ThrowSampler sampler(seed, dist);
  ThrowGoals out;
  out.throws = throws;
  std::vector<std::vector<pavise::LatticeState>> states;
  std::vector<double> arrival;
  std::vector<std::vector<double>> deadlines;  // per goal state: when the object crosses its disc plane
  if (offset_radius > 0.0 && (direct == nullptr || direct->offset_bound_count == 0))
    throw std::runtime_error("shield-centre offsets need direct goal states with offset bounds");
  for (std::size_t i = 0; i < throws; ++i) {
    const Throw th = sampler.next();
    const pavise::LandingPrediction l = pavise::predict_landing(th.start, goal.cap.params.surface);
    if (!(l.status == pavise::Status::kOk && l.has_landing && l.on_cap)) continue;
    // Room for any goal set (a reference whose window was widened on the host exceeds the runtime's capacity).
    std::vector<pavise::LatticeState> st(pavise::kOrientationCandidates *
                                         (static_cast<std::size_t>(reference.spec.axis[pavise::kAxisRoll].count) *
                                              static_cast<std::size_t>(reference.spec.axis[pavise::kAxisFree].count) +
                                          pavise::kMaxExtraPerPose));
    const std::size_t n = pavise::goal_candidates(reference, l, st.data(), st.size());
    std::vector<pavise::LatticeState> keep;
    for (std::size_t k = 0; k < n; ++k)
      if (pavise::table_goal_contains(goal, st[k])) keep.push_back(st[k]);  // what a table can cover
    std::vector<double> deadline(keep.size(), l.time);
    if (offset_radius > 0.0) add_offset_goals(table, *direct, goal, l, offset_radius, &keep, &deadline);
    if (cone > 0.0) add_cone_goals(reference, goal, l, cone, &keep, &deadline);
    states.push_back(std::move(keep));
    deadlines.push_back(std::move(deadline));
    arrival.push_back(l.time);
  }
  // Goal configurations and their validity: home independent, computed once per distinct state.
  std::vector<std::uint64_t> keys;
  for (const auto& v : states)
    for (const auto& s : v) keys.push_back(s.key());
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<JointVector> q(keys.size());
  std::vector<char> valid(keys.size(), 0);
  parallel_items(keys.size(), threads, [&](std::size_t k) {
    if (pavise::state_joints(reference.spec, pavise::LatticeState::from_key(keys[k]), &q[k]) != pavise::Status::kOk)
      return;
    valid[k] = world.is_valid(q[k]) ? 1 : 0;
  });
  for (std::size_t i = 0; i < states.size(); ++i) {
    ThrowGoals::Item it;
    it.arrival = arrival[i];
    for (std::size_t g = 0; g < states[i].size(); ++g) {
      const std::size_t k =
          static_cast<std::size_t>(std::lower_bound(keys.begin(), keys.end(), states[i][g].key()) - keys.begin());
      if (!valid[k]) continue;
      it.goals.push_back(q[k]);
      it.deadline.push_back(deadlines[i][g]);
    }
    out.items.push_back(std::move(it));
  }
  return out;
}

HomeScore score_home(const ThrowGoals& goals, const CollisionWorld& world, const JointVector& home,
                     const HomeOptimizerOptions& o) {
  HomeScore s;
  s.on_cap = goals.items.size();
  const double lim = limit_violation(home);
  if (lim > 0.0) {
    s.violation = lim;
    s.infeasible = "outside the soft joint limits";
    s.score = -1.0 - s.violation;
    return s;
  }
  s.home_clearance = world.check(home).min_distance;
  s.mirror_clearance = world.mirror_distance(home, home);
  if (s.home_clearance < o.home_margin) {
    s.violation += o.home_margin - s.home_clearance;
    s.infeasible = "home clearance below the margin";
  }
  if (o.mirror && !(s.mirror_clearance > o.mirror_margin)) {
    s.violation += o.mirror_margin - s.mirror_clearance;
    s.infeasible += std::string(s.infeasible.empty() ? "" : "; ") + "mirrored home within the margin";
  }
  if (s.violation > 0.0) {
    s.score = -1.0 - s.violation;
    return s;
  }
  s.feasible = true;
  std::vector<char> in_time(goals.items.size(), 0);
  std::vector<double> execution(goals.items.size(), 0.0);
  const int t = std::max(1, o.threads);
  std::vector<std::unique_ptr<pavise::Trajectory>> scratch;
  for (int k = 0; k < t; ++k) scratch.push_back(std::make_unique<pavise::Trajectory>());
  // Item k runs on thread k % t: give each its own scratch by the same rule.
  std::vector<std::thread> pool;
  auto work = [&](int w) {
    for (std::size_t k = static_cast<std::size_t>(w); k < goals.items.size(); k += static_cast<std::size_t>(t)) {
      in_time[k] = throw_in_time(goals.items[k], world, home, o, *scratch[static_cast<std::size_t>(w)], &execution[k]);
    }
  };
  if (t == 1) {
    work(0);
  } else {
    for (int w = 0; w < t; ++w) pool.emplace_back(work, w);
    for (std::thread& th : pool) th.join();
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < goals.items.size(); ++k) {  // in order: the same sum for any thread count
    if (!in_time[k]) continue;
    ++s.in_time;
    sum += execution[k];
  }
  s.mean_execution = s.in_time ? sum / static_cast<double>(s.in_time) : 0.0;
  s.score = s.share() - o.time_weight * s.mean_execution;
  return s;
}

HomeOptimizerResult optimize_home(const pavise::Table& reference, const CollisionWorld& world,
                                  const HomeOptimizerOptions& o) {
  if (o.starts.empty()) throw std::runtime_error("optimize-home: no start home");
  if (o.population < 4) throw std::runtime_error("optimize-home: population must be >= 4");
  if (o.evaluations < o.starts.size() * o.population)
    throw std::runtime_error("optimize-home: the budget must allow one generation per start");
  if (!(o.sigma > 0.0) || !std::isfinite(o.sigma)) throw std::runtime_error("optimize-home: sigma must be > 0");
  const auto t0 = std::chrono::steady_clock::now();
  HomeOptimizerResult r;
  r.starts = o.starts;
  const ThrowGoals fit = precompute_throw_goals(reference, world, o.fit_seed, o.fit_throws, o.threads);
  const std::size_t held_out_evals = o.test_throws > 0 ? o.starts.size() + 1 : 0;
  ProgressBar bar("optimize-home", o.starts.size() + o.evaluations + held_out_evals, o.progress);
  std::size_t done = 0;
  for (const JointVector& h : o.starts) {
    r.starts_fit.push_back(score_home(fit, world, h, o));
    bar.update(++done);
  }
  // Best so far over every start and evaluation (ties: the earlier one).
  double best = -1e300;
  for (std::size_t k = 0; k < o.starts.size(); ++k) {
    if (r.starts_fit[k].score > best) best = r.starts_fit[k].score, r.home = o.starts[k], r.fit = r.starts_fit[k];
  }
  r.trace.push_back({0, best});

  // CMA-ES (Hansen's standard parameters), minimising -score, one run per start with an equal share of the budget.
  constexpr int n = pavise::kArmJoints;
  using Vec = Eigen::Matrix<double, n, 1>;
  using Mat = Eigen::Matrix<double, n, n>;
  const std::size_t lambda = o.population, mu = lambda / 2;
  std::vector<double> w(mu);
  for (std::size_t i = 0; i < mu; ++i)
    w[i] = std::log(static_cast<double>(mu) + 0.5) - std::log(static_cast<double>(i) + 1.0);
  double wsum = 0.0, w2 = 0.0;
  for (double x : w) wsum += x;
  for (double& x : w) x /= wsum, w2 += x * x;
  const double mueff = 1.0 / w2, dn = n;
  const double cc = (4.0 + mueff / dn) / (dn + 4.0 + 2.0 * mueff / dn);
  const double cs = (mueff + 2.0) / (dn + mueff + 5.0);
  const double c1 = 2.0 / ((dn + 1.3) * (dn + 1.3) + mueff);
  const double cmu = std::min(1.0 - c1, 2.0 * (mueff - 2.0 + 1.0 / mueff) / ((dn + 2.0) * (dn + 2.0) + mueff));
  const double damps = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff - 1.0) / (dn + 1.0)) - 1.0) + cs;
  const double chin = std::sqrt(dn) * (1.0 - 1.0 / (4.0 * dn) + 1.0 / (21.0 * dn * dn));
  const std::size_t per_start = o.evaluations / o.starts.size();
  for (std::size_t start = 0; start < o.starts.size(); ++start) {
    Normal normal(o.seed * 0x9E3779B97F4A7C15ULL + start);
    Vec m = o.starts[start];
    double sigma = o.sigma;
    Mat C = Mat::Identity(), B = Mat::Identity();
    Vec D = Vec::Ones(), pc = Vec::Zero(), ps = Vec::Zero();
    std::size_t used = 0;
    for (int gen = 0; used + lambda <= per_start; ++gen) {
      std::vector<Vec> x(lambda), y(lambda);
      std::vector<std::pair<double, std::size_t>> f(lambda);
      for (std::size_t k = 0; k < lambda; ++k) {
        Vec z;
        for (int j = 0; j < n; ++j) z(j) = normal.next();
        y[k] = B * D.asDiagonal() * z;
        x[k] = m + sigma * y[k];
        const HomeScore s = score_home(fit, world, x[k], o);
        f[k] = {-s.score, k};
        if (s.score > best) {
          best = s.score;
          r.home = x[k];
          r.fit = s;
          r.trace.push_back({r.evaluations + 1, best});
        }
        ++r.evaluations;
        bar.update(++done);
      }
      used += lambda;
      std::sort(f.begin(), f.end());
      Vec yw = Vec::Zero();
      for (std::size_t i = 0; i < mu; ++i) yw += w[i] * y[f[i].second];
      m += sigma * yw;
      const Mat c_inv_sqrt = B * D.cwiseInverse().asDiagonal() * B.transpose();
      ps = (1.0 - cs) * ps + std::sqrt(cs * (2.0 - cs) * mueff) * (c_inv_sqrt * yw);
      const double ps_norm = ps.norm();
      const bool hsig = ps_norm / std::sqrt(1.0 - std::pow(1.0 - cs, 2.0 * (gen + 1))) / chin < 1.4 + 2.0 / (dn + 1.0);
      pc = (1.0 - cc) * pc + (hsig ? std::sqrt(cc * (2.0 - cc) * mueff) : 0.0) * yw;
      Mat rank_mu = Mat::Zero();
      for (std::size_t i = 0; i < mu; ++i) rank_mu += w[i] * y[f[i].second] * y[f[i].second].transpose();
      C = (1.0 - c1 - cmu) * C + c1 * (pc * pc.transpose() + (hsig ? 0.0 : cc * (2.0 - cc)) * C) + cmu * rank_mu;
      sigma *= std::exp((cs / damps) * (ps_norm / chin - 1.0));
      C = 0.5 * (C + C.transpose());
      Eigen::SelfAdjointEigenSolver<Mat> eig(C);
      B = eig.eigenvectors();
      D = eig.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
      if (sigma * D.maxCoeff() < 1e-4) break;  // converged: the rest of this start's budget is not spent
    }
    done += per_start - used;
    bar.update(done);
  }
  if (o.test_throws > 0) {
    const ThrowGoals test = precompute_throw_goals(reference, world, o.test_seed, o.test_throws, o.threads);
    r.held_out = score_home(test, world, r.home, o);
    bar.update(++done);
    for (const JointVector& h : o.starts) {
      r.starts_held_out.push_back(score_home(test, world, h, o));
      bar.update(++done);
    }
  }
  bar.finish();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace pavise_host
