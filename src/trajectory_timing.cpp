// Timing a joint polyline: cruise segments joined by constant-acceleration blends (docs/trajectory.md).
//
// Segment j is cruised at v_j = dq_j / T_j. Around waypoint k the velocity changes at constant acceleration:
//  - kBlend: one blend of duration b_k from v_{k-1} to v_k, centred on the time both cruise lines pass q_k; it
//    meets the lines exactly at its ends and cuts the corner by |v_k - v_{k-1}| * b_k / 8 per joint;
//  - kStop: a blend from v_{k-1} to rest ending exactly at q_k, then one from rest to v_k (no deviation).
// Either way each blend has the shortest duration the acceleration limit allows, max_i |dv_i| / amax_i, and half
// of every blend lies in each adjacent segment's time. Constraints, per segment j and interior corner k:
//   |v_j| <= vmax;   half(departure blend of j) + half(arrival blend of j+1) <= T_j;
//   |dv_k| * b_k / 8 <= deviation  (kBlend corners only).
// Durations only grow: start from the velocity limit, repair violations locally for a bounded number of passes,
// then rescale every duration by one exact factor (velocity differences and blends scale as 1/s, so every
// deviation and overlap ratio scales as 1/s^2).
#include <pavise/trajectory.hpp>

#include <cmath>

namespace pavise {
namespace {

constexpr double kOvershoot = 1.0 + 1e-9;  // keeps repairs from creeping up on a ratio of exactly 1

bool valid_limits(const JointLimits& l) noexcept {
  for (int i = 0; i < kArmJoints; ++i) {
    const double v = l.max_velocity(i), a = l.max_acceleration(i);
    if (!(std::isfinite(v) && v > 0.0 && std::isfinite(a) && a > 0.0)) return false;
  }
  return true;
}

// Empties a trajectory in place (assigning a value-initialised Trajectory would build a ~5 KiB temporary on the
// stack, which a firmware stack budget notices).
void reset(Trajectory& t) noexcept {
  t.waypoints.clear();
  t.velocity.clear();
  t.segment_time.clear();
  t.blend_in.clear();
  t.blend_out.clear();
  t.arrival.clear();
  t.departure.clear();
  t.corner.clear();
  t.duration = 0.0;
}

// Copies the waypoints, dropping exact consecutive duplicates (a zero-length segment has no direction).
Status load_waypoints(const JointVector* waypoints, std::size_t count, Trajectory& out) noexcept {
  reset(out);
  if (waypoints == nullptr || count == 0) return Status::kInvalidInput;
  if (count > kMaxTrajectoryWaypoints) return Status::kCapacityExceeded;
  for (std::size_t k = 0; k < count; ++k) {  // bounded: count <= kMaxTrajectoryWaypoints
    if (!waypoints[k].allFinite()) return Status::kInvalidInput;
    if (!out.waypoints.empty() && (waypoints[k].array() == out.waypoints.back().array()).all()) continue;
    out.waypoints.push_back(waypoints[k]);
  }
  return Status::kOk;
}

double blend_for(const JointVector& dv, const JointLimits& limits) noexcept {
  return (dv.cwiseAbs().array() / limits.max_acceleration.array()).maxCoeff();
}

// Velocities and blends from the current segment times and corner kinds.
void derive(Trajectory& t, const JointLimits& limits) noexcept {
  const std::size_t n = t.waypoints.size();
  t.velocity.clear();
  for (std::size_t j = 0; j + 1 < n; ++j) {  // bounded: n <= kMaxTrajectoryWaypoints
    t.velocity.push_back((t.waypoints[j + 1] - t.waypoints[j]) / t.segment_time[j]);
  }
  t.blend_in.clear();
  t.blend_out.clear();
  for (std::size_t k = 0; k < n; ++k) {  // bounded: n
    const JointVector vin = k == 0 ? JointVector::Zero().eval() : t.velocity[k - 1];
    const JointVector vout = k + 1 == n ? JointVector::Zero().eval() : t.velocity[k];
    if (t.corner[k] == Corner::kBlend) {
      const double b = blend_for(vout - vin, limits);
      t.blend_in.push_back(b);
      t.blend_out.push_back(b);
    } else {
      t.blend_in.push_back(blend_for(vin, limits));
      t.blend_out.push_back(blend_for(vout, limits));
    }
  }
}

double deviation_ratio(const Trajectory& t, std::size_t k, double max_deviation) noexcept {
  if (t.corner[k] != Corner::kBlend) return 0.0;
  const JointVector dv = t.velocity[k] - t.velocity[k - 1];
  return dv.cwiseAbs().maxCoeff() * t.blend_in[k] / 8.0 / max_deviation;
}

double overlap_ratio(const Trajectory& t, std::size_t j) noexcept {
  return 0.5 * (t.blend_out[j] + t.blend_in[j + 1]) / t.segment_time[j];
}

void schedule(Trajectory& t) noexcept {
  const std::size_t n = t.waypoints.size();
  t.arrival.clear();
  t.departure.clear();
  double clock = 0.0;                    // the arrival line time of the current waypoint
  for (std::size_t k = 0; k < n; ++k) {  // bounded: n
    if (t.corner[k] == Corner::kBlend) {
      t.arrival.push_back(clock);
      t.departure.push_back(clock);
    } else {
      // At rest at q_k from arrival + blend_in/2 on; the outgoing line passes q_k blend_out/2 later.
      const double rest = clock + t.blend_in[k] / 2.0;
      t.arrival.push_back(clock);
      t.departure.push_back(rest + t.blend_out[k] / 2.0);
    }
    if (k + 1 < n) clock = t.departure[k] + t.segment_time[k];
  }
  t.duration = t.arrival[n - 1] + t.blend_in[n - 1] / 2.0;
}

// Times the loaded polyline for the corner kinds already in t.corner.
void time_with_corners(Trajectory& t, const JointLimits& limits, double max_deviation) noexcept {
  const std::size_t n = t.waypoints.size();
  t.segment_time.clear();
  for (std::size_t j = 0; j + 1 < n; ++j) {  // bounded: n
    const JointVector dq = t.waypoints[j + 1] - t.waypoints[j];
    t.segment_time.push_back((dq.cwiseAbs().array() / limits.max_velocity.array()).maxCoeff());
  }
  for (int pass = 0; pass < kMaxTimingRepairPasses; ++pass) {
    derive(t, limits);
    bool changed = false;
    for (std::size_t k = 1; k + 1 < n; ++k) {  // bounded: n
      const double r = deviation_ratio(t, k, max_deviation);
      if (r > 1.0) {
        const double s = std::sqrt(r) * kOvershoot;
        t.segment_time[k - 1] *= s;
        t.segment_time[k] *= s;
        changed = true;
      }
    }
    for (std::size_t j = 0; j + 1 < n; ++j) {  // bounded: n
      const double r = overlap_ratio(t, j);
      if (r > 1.0) {
        t.segment_time[j] *= std::sqrt(r) * kOvershoot;
        changed = true;
      }
    }
    if (!changed) break;
  }
  derive(t, limits);
  double worst = 0.0;
  for (std::size_t k = 1; k + 1 < n; ++k) worst = std::fmax(worst, deviation_ratio(t, k, max_deviation));
  for (std::size_t j = 0; j + 1 < n; ++j) worst = std::fmax(worst, overlap_ratio(t, j));
  if (worst > 1.0) {
    const double s = std::sqrt(worst) * kOvershoot;
    for (std::size_t j = 0; j + 1 < n; ++j) t.segment_time[j] *= s;  // bounded: n
    derive(t, limits);
  }
  schedule(t);
}

void set_corners(Trajectory& t, Corner interior) noexcept {
  const std::size_t n = t.waypoints.size();
  t.corner.clear();
  for (std::size_t k = 0; k < n; ++k) {  // bounded: n
    t.corner.push_back(k == 0 || k + 1 == n ? Corner::kStop : interior);
  }
}

Status prepare(const JointVector* waypoints, std::size_t count, const JointLimits& limits, double max_deviation,
               Trajectory& out) noexcept {
  if (!valid_limits(limits) || !std::isfinite(max_deviation) || !(max_deviation > 0.0)) {
    reset(out);
    return Status::kInvalidInput;
  }
  return load_waypoints(waypoints, count, out);
}

// Candidate B's corner kinds: stop only where a blend could pass at cruise speed only by slowing down, judged on
// the velocity-limited segment times.
void mark_sharp_corners(Trajectory& t, const JointLimits& limits, double max_deviation) noexcept {
  const std::size_t n = t.waypoints.size();
  set_corners(t, Corner::kBlend);
  t.segment_time.clear();
  for (std::size_t j = 0; j + 1 < n; ++j) {  // bounded: n
    const JointVector dq = t.waypoints[j + 1] - t.waypoints[j];
    t.segment_time.push_back((dq.cwiseAbs().array() / limits.max_velocity.array()).maxCoeff());
  }
  derive(t, limits);
  for (std::size_t k = 1; k + 1 < n; ++k) {  // bounded: n
    if (deviation_ratio(t, k, max_deviation) > 1.0) t.corner[k] = Corner::kStop;
  }
}

enum class Candidate { kAllBlend, kSharpStops, kAllStop };

void apply(Candidate c, Trajectory& t, const JointLimits& limits, double max_deviation) noexcept {
  if (c == Candidate::kAllBlend) set_corners(t, Corner::kBlend);
  if (c == Candidate::kSharpStops) mark_sharp_corners(t, limits, max_deviation);
  if (c == Candidate::kAllStop) set_corners(t, Corner::kStop);
  time_with_corners(t, limits, max_deviation);
}

}  // namespace

Status time_path(const JointVector* waypoints, std::size_t count, const JointLimits& limits,
                 const TimingOptions& options, Trajectory* out_ptr) noexcept {
  if (out_ptr == nullptr) return Status::kInvalidInput;
  Trajectory& out = *out_ptr;
  const Status st = prepare(waypoints, count, limits, options.max_deviation, out);
  if (st != Status::kOk) return st;
  // Time each candidate in place and keep only its duration (a Trajectory is ~10 KiB: no copies on a firmware
  // stack), then redo the best one. Ties go to the earlier candidate.
  constexpr Candidate kCandidates[] = {Candidate::kAllBlend, Candidate::kSharpStops, Candidate::kAllStop};
  Candidate best = Candidate::kAllBlend;
  double best_duration = INFINITY;
  for (Candidate c : kCandidates) {  // bounded: 3 candidates
    apply(c, out, limits, options.max_deviation);
    if (out.duration < best_duration) {
      best_duration = out.duration;
      best = c;
    }
  }
  if (best != Candidate::kAllStop) apply(best, out, limits, options.max_deviation);
  return Status::kOk;
}

Status time_path_stop_and_go(const JointVector* waypoints, std::size_t count, const JointLimits& limits,
                             Trajectory* out_ptr) noexcept {
  if (out_ptr == nullptr) return Status::kInvalidInput;
  Trajectory& out = *out_ptr;
  const Status st = prepare(waypoints, count, limits, 1.0, out);
  if (st != Status::kOk) return st;
  set_corners(out, Corner::kStop);
  time_with_corners(out, limits, 1.0);
  return Status::kOk;
}

Status sample(const Trajectory& tr, double t, TrajectorySample* out_ptr) noexcept {
  if (out_ptr == nullptr) return Status::kInvalidInput;
  TrajectorySample& out = *out_ptr;
  out = TrajectorySample{};
  const std::size_t n = tr.waypoints.size();
  if (n == 0 || tr.arrival.size() != n || !std::isfinite(t) || t < 0.0 || t > tr.duration) {
    return Status::kInvalidInput;
  }
  for (std::size_t k = 0; k < n; ++k) {  // bounded: n <= kMaxTrajectoryWaypoints
    const JointVector& q = tr.waypoints[k];
    const JointVector vin = k == 0 ? JointVector::Zero().eval() : tr.velocity[k - 1];
    const JointVector vout = k + 1 == n ? JointVector::Zero().eval() : tr.velocity[k];
    const double a = tr.arrival[k], bi = tr.blend_in[k], bo = tr.blend_out[k];
    const double begin = a - bi / 2.0;
    if (t < begin) {
      // Cruising on segment k-1 toward waypoint k (k >= 1: waypoint 0's blend begins at t = 0).
      out.position = q + vin * (t - a);
      out.velocity = vin;
      return Status::kOk;
    }
    if (tr.corner[k] == Corner::kBlend) {
      if (t <= a + bi / 2.0 || k + 1 == n) {
        const double u = t - begin;
        const JointVector acc = (vout - vin) / bi;
        out.position = q - vin * (bi / 2.0) + vin * u + 0.5 * acc * u * u;
        out.velocity = vin + acc * u;
        out.acceleration = acc;
        return Status::kOk;
      }
    } else {
      const double rest = a + bi / 2.0;
      if (t <= rest) {  // decelerating into q_k
        const double u = t - begin;
        const JointVector acc = bi > 0.0 ? (-vin / bi).eval() : JointVector::Zero().eval();
        out.position = q - vin * (bi / 2.0) + vin * u + 0.5 * acc * u * u;
        out.velocity = vin + acc * u;
        out.acceleration = acc;
        return Status::kOk;
      }
      if (t <= rest + bo || k + 1 == n) {  // accelerating out of q_k
        const double u = t - rest;
        const JointVector acc = bo > 0.0 ? (vout / bo).eval() : JointVector::Zero().eval();
        out.position = q + 0.5 * acc * u * u;
        out.velocity = acc * u;
        out.acceleration = acc;
        return Status::kOk;
      }
    }
  }
  return Status::kInvalidInput;  // unreachable: t <= duration ends inside the last corner
}

}  // namespace pavise
