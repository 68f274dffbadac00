// Generates the batch of the emulated-firmware test (host_tools/firmware/run_qemu_batch.py) as C++ source with
// exact hexfloat literals; the Cortex-M7 image and the x86-64 reference program both compile that one file, so
// both plan exactly the same inputs.
//   pavise_fw_batch FILE
// The batch: throws of the paper's §IV protocol (the law of tests/test_planner.cpp) planned with pavise's choice,
// the paper's path and the paper's first-candidate rule; throws aimed at the default table's extra goal states
// and at states whose subregion has the longest greedy chain (the work-bound stress states of test_planner.cpp);
// IK poses; lattice states for lookups and greedy walks; recorded stereo measurement streams of §IV throws for the
// blocker. All of it deterministic (SplitMix64, fixed seeds).
//
// The streams come from the host's stereo sensor model itself (host_tools/lib/stereo_sensor.cpp, compiled into this
// program: it needs only the runtime's headers and the header-only SplitMix64 of hash.hpp, not pavise_host with its
// FCL/KDL dependencies), so they are the measurements `pavise simulate --perception stereo` feeds the Blocker.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <pavise/kinematics.hpp>
#include <pavise/landing.hpp>
#include <pavise/mirror.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/table.hpp>
#include <pavise/tables.hpp>
#include <vector>

#include "batch.hpp"
#include "stereo_sensor.hpp"

namespace {

using pavise_fw::BatchMeasurement;
using pavise_fw::BatchPose;
using pavise_fw::BatchReplan;
using pavise_fw::BatchThrow;
using pavise_fw::ThrowKind;

constexpr std::size_t kProtocolThrows = 256;  // planned three ways: pavise, the paper's path, first candidate
constexpr std::size_t kFirstCandidateThrows = 64;
constexpr std::size_t kExtraGoalEvery = 4;  // every 4th extra goal state of the default table
constexpr std::size_t kLongestChainStates = 160;
constexpr std::size_t kIkConfigurations = 256;
constexpr std::size_t kRandomWindowStates = 64;
constexpr std::size_t kReplanThrows = 128;    // the first protocol throws, each replanned once during its motion
constexpr std::size_t kMirroredThrows = 64;   // mirror images of the first protocol throws: the left half
constexpr std::size_t kMirroredReplans = 64;  // each of them replanned once during its motion
// Blocker streams: the first protocol throws that land on the cap, seen by the default stereo camera (100 Hz, 20 ms
// latency, default noise) from the throw's start (a detection range of 30 m: the whole flight, as in the closed-loop
// evaluation of docs/blocker.md); the last kOutlierStreams with 5 % outliers (the gate's path).
constexpr std::size_t kBlockerStreams = 8;
constexpr std::size_t kOutlierStreams = 2;
constexpr double kStreamDetectionRange = 30.0;  // [m]
constexpr double kStreamOutlierRate = 0.05;
constexpr std::uint64_t kStreamSeed = 0x424C4F434B455253ull;  // "BLOCKERS"

struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double u(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

// §IV: start 8 m out on the right half of the arc, horizontal 3..8 m/s toward the robot, arriving at 0.4..1.6 m
// height with a pitch of +-50 deg (the law of tests/test_planner.cpp and host_tools/lib/throws.cpp).
pavise::ObjectState protocol_throw(SplitMix& g) {
  const double az = g.u(-0.4, 0.0), speed = g.u(3.0, 8.0), h = g.u(0.4, 1.6), pitch = g.u(-50.0, 50.0) * M_PI / 180.0;
  const pavise::Vec3 dir(std::cos(az), std::sin(az), 0.0);
  const pavise::Vec3 w = pavise::Vec3(0.0, 0.0, h) - pavise::Vec3(-0.7, 0.0, 0.9);
  const double b = dir.dot(w), c = w.squaredNorm() - 1.56 * 1.56;
  const double rho = -b + std::sqrt(b * b - c);
  const double T = (8.0 - rho) / speed, gr = pavise::kGravity;
  const double vz0 = speed * std::tan(pitch) + gr * T;
  pavise::ObjectState o;
  o.position = 8.0 * dir + pavise::Vec3(0.0, 0.0, h - vz0 * T + 0.5 * gr * T * T);
  o.velocity = -speed * dir + pavise::Vec3(0.0, 0.0, vz0);
  return o;
}

BatchThrow to_batch(const pavise::ObjectState& o, std::uint8_t options, ThrowKind kind) {
  BatchThrow t{};
  for (int i = 0; i < 3; ++i) {
    t.position[i] = o.position[i];
    t.velocity[i] = o.velocity[i];
  }
  t.options = options;
  t.kind = kind;
  return t;
}

BatchPose to_batch(const pavise::Pose& p, double free_angle) {
  BatchPose b{};
  for (int i = 0; i < 3; ++i) b.position[i] = p.position[i];
  for (int k = 0; k < 9; ++k) b.rotation[k] = p.rotation(k % 3, k / 3);
  b.free_angle = free_angle;
  return b;
}

// Inverse of pavise::extra_order_key (yaw 6 | pitch 6 | x 10 | y 10 | z 10 | roll 6 | free 8), as in test_planner.
pavise::LatticeState from_extra_key(std::uint64_t e) {
  const auto position = [e](int shift) {
    return static_cast<std::int16_t>(static_cast<std::int32_t>((e >> shift) & 0x3FF) - pavise::kKeyPositionBias);
  };
  pavise::LatticeState s;
  s.i[pavise::kAxisYaw] = static_cast<std::int16_t>((e >> 50) & 0x3F);
  s.i[pavise::kAxisPitch] = static_cast<std::int16_t>((e >> 44) & 0x3F);
  s.i[pavise::kAxisX] = position(34);
  s.i[pavise::kAxisY] = position(24);
  s.i[pavise::kAxisZ] = position(14);
  s.i[pavise::kAxisRoll] = static_cast<std::int16_t>((e >> 8) & 0x3F);
  s.i[pavise::kAxisFree] = static_cast<std::int16_t>(e & 0xFF);
  return s;
}

// Every covered window state of a table with its region (the decoding of test_planner.cpp's walk over all cells).
std::vector<std::pair<pavise::LatticeState, std::uint32_t>> window_states(const pavise::Table& t) {
  std::vector<std::pair<pavise::LatticeState, std::uint32_t>> out;
  const std::int32_t n_pitch = t.goal.pitch_max - t.goal.pitch_min + 1, n_free = t.goal.free_max - t.goal.free_min + 1;
  const pavise::LatticeAxis& ay = t.spec.axis[pavise::kAxisY];
  const pavise::LatticeAxis& az = t.spec.axis[pavise::kAxisZ];
  if (t.goal.roll_mask != 1u) {
    std::fprintf(stderr, "pavise_fw_reference: the cell decoding assumes the single roll 0\n");
    std::exit(2);
  }
  for (std::uint32_t cell = 0; cell < t.cell_count; ++cell) {
    const std::int32_t free_off = static_cast<std::int32_t>(cell) % n_free;
    const std::int32_t pitch_off = (static_cast<std::int32_t>(cell) / n_free) % n_pitch;
    const std::int32_t yaw_off = static_cast<std::int32_t>(cell) / n_free / n_pitch;
    for (std::uint32_t k = t.cell_begin[cell]; k < t.cell_begin[cell + 1]; ++k) {
      const std::int32_t code = t.position_code[k];
      pavise::LatticeState s;
      s.i[pavise::kAxisZ] = static_cast<std::int16_t>(az.min_index + code % az.count);
      s.i[pavise::kAxisY] = static_cast<std::int16_t>(ay.min_index + (code / az.count) % ay.count);
      s.i[pavise::kAxisX] =
          static_cast<std::int16_t>(t.spec.axis[pavise::kAxisX].min_index + code / az.count / ay.count);
      s.i[pavise::kAxisRoll] = 0;
      s.i[pavise::kAxisPitch] = static_cast<std::int16_t>(t.goal.pitch_min + pitch_off);
      s.i[pavise::kAxisYaw] =
          static_cast<std::int16_t>((t.goal.yaw_first + yaw_off) % t.spec.axis[pavise::kAxisYaw].count);
      s.i[pavise::kAxisFree] = static_cast<std::int16_t>(t.goal.free_min + free_off);
      out.emplace_back(s, static_cast<std::uint32_t>(t.state_region[k] & 0x7FFFu));
    }
  }
  return out;
}

// A throw that lands in state s's cell from s's direction, so that s is among plan_block's candidates: the landing
// point is the cell centre projected onto the sphere, the velocity there is against the shield normal. Several
// speeds and flight times are tried; the first whose predicted landing is that point and lists s wins.
std::optional<pavise::ObjectState> aimed_throw(const pavise::Table& t, const pavise::LatticeState& s) {
  pavise::Pose pose;
  double fa = 0.0;
  if (pavise::state_to_pose(t.spec, s, &pose, &fa) != pavise::Status::kOk) return std::nullopt;
  const pavise::SphericalCap cap = pavise::default_surface();
  const pavise::Vec3 out = (pose.position - cap.centre).normalized();
  const pavise::Vec3 point = cap.centre + cap.radius * out;
  const pavise::Vec3 normal = pose.rotation.col(0);
  if (normal.dot(out) <= 0.0) return std::nullopt;  // would have to leave the sphere to arrive like that
  for (double speed : {6.0, 4.0, 8.0}) {
    for (double flight : {0.5, 0.3, 0.8}) {
      const pavise::Vec3 v_land = -speed * normal;
      pavise::ObjectState o;
      o.velocity = v_land + pavise::Vec3(0.0, 0.0, pavise::kGravity * flight);
      o.position = point - v_land * flight - pavise::Vec3(0.0, 0.0, 0.5 * pavise::kGravity * flight * flight);
      const pavise::LandingPrediction l = pavise::predict_landing(o);
      if (l.status != pavise::Status::kOk || (l.point - point).norm() > 1e-6) continue;
      pavise::LatticeState cand[pavise::kMaxCandidates];
      const std::size_t n = pavise::goal_candidates(t, l, cand, pavise::kMaxCandidates);
      if (std::find(cand, cand + n, s) != cand + n) return o;
    }
  }
  return std::nullopt;
}

struct Generated {
  std::vector<BatchThrow> throws;
  std::vector<BatchPose> poses;
  std::vector<std::uint64_t> states;
  std::vector<BatchReplan> replans;
  std::vector<BatchMeasurement> measurements;
  std::vector<std::uint32_t> stream_begin{0};
  std::size_t aimed_extra = 0, aimed_chain = 0, skipped = 0;
};

Generated generate() {
  const pavise::Table& t = pavise::default_table();
  Generated g;
  SplitMix rng{0x4649524D57415245ull};  // "FIRMWARE"
  std::vector<pavise::ObjectState> protocol;
  for (std::size_t i = 0; i < kProtocolThrows; ++i) protocol.push_back(protocol_throw(rng));
  for (const auto& o : protocol) g.throws.push_back(to_batch(o, 0, ThrowKind::kProtocol));
  for (const auto& o : protocol) g.throws.push_back(to_batch(o, pavise_fw::kOptPaperPath, ThrowKind::kProtocol));
  for (std::size_t i = 0; i < kFirstCandidateThrows; ++i) {
    g.throws.push_back(to_batch(protocol[i], pavise_fw::kOptFirstCandidate, ThrowKind::kProtocol));
  }
  // The left half: the mirror images of the first protocol throws, planned with pavise's options (on a two-arm
  // default table the left arm's plans and replans; on a one-arm table left_arm_unavailable).
  const std::size_t mirrored_begin = g.throws.size();
  for (std::size_t i = 0; i < kMirroredThrows; ++i) {
    pavise::ObjectState m;
    if (pavise::mirror_object(protocol[i], &m) != pavise::Status::kOk) std::exit(2);
    g.throws.push_back(to_batch(m, 0, ThrowKind::kProtocol));
  }
  // Extra goal states: the landings with the most candidates (window + extra states per orientation).
  std::vector<pavise::LatticeState> extra;
  for (std::uint32_t k = 0; k < t.extra_count; k += kExtraGoalEvery) {
    if (t.extra_region[k] == pavise::kExtraNotCovered) continue;
    const pavise::LatticeState s = from_extra_key(t.extra_key[k]);
    const auto o = aimed_throw(t, s);
    if (!o) {
      ++g.skipped;
      continue;
    }
    extra.push_back(s);
    g.throws.push_back(to_batch(*o, 0, ThrowKind::kExtraGoal));
    g.throws.push_back(to_batch(*o, pavise_fw::kOptPaperPath, ThrowKind::kExtraGoal));
    ++g.aimed_extra;
  }
  // States whose subregion has the table's longest chain, evenly over the table: the longest greedy walks.
  const auto window = window_states(t);
  std::vector<pavise::LatticeState> longest_all;
  for (const auto& [s, r] : window) {
    if (t.regions[r].chain_bound == t.max_chain) longest_all.push_back(s);
  }
  std::vector<pavise::LatticeState> longest;
  for (std::size_t i = 0; i < kLongestChainStates && !longest_all.empty(); ++i) {
    longest.push_back(longest_all[i * longest_all.size() / kLongestChainStates]);
  }
  for (const auto& s : longest) {
    const auto o = aimed_throw(t, s);
    if (!o) {
      ++g.skipped;
      continue;
    }
    g.throws.push_back(to_batch(*o, pavise_fw::kOptPaperPath, ThrowKind::kLongestChain));
    g.throws.push_back(
        to_batch(*o, pavise_fw::kOptPaperPath | pavise_fw::kOptFirstCandidate, ThrowKind::kLongestChain));
    ++g.aimed_chain;
  }
  // IK: poses of seeded configurations within the soft limits (their own free angle), then the goal poses of the
  // stress states (what plan_block asks the IK).
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  for (std::size_t i = 0; i < kIkConfigurations; ++i) {
    pavise::JointVector q;
    for (int j = 0; j < pavise::kArmJoints; ++j) q(j) = rng.u(lo(j), hi(j));
    pavise::Pose p;
    if (pavise::shield_pose(q, &p) == pavise::Status::kOk) g.poses.push_back(to_batch(p, q(2)));
  }
  for (const auto* list : {&longest, &extra}) {
    for (const auto& s : *list) {
      pavise::Pose p;
      double fa = 0.0;
      if (pavise::state_to_pose(t.spec, s, &p, &fa) == pavise::Status::kOk) g.poses.push_back(to_batch(p, fa));
    }
  }
  // Lookups and walks: the stress states, random window states, and their free-angle neighbours (some of them
  // outside G_S or not covered: the lookup's other answers).
  for (const auto& s : longest) g.states.push_back(s.key());
  for (const auto& s : extra) g.states.push_back(s.key());
  for (std::size_t i = 0; i < kRandomWindowStates && !window.empty(); ++i) {
    const pavise::LatticeState s = window[rng.next() % window.size()].first;
    g.states.push_back(s.key());
    pavise::LatticeState o = s;
    o.i[pavise::kAxisFree] = static_cast<std::int16_t>(o.i[pavise::kAxisFree] + (i % 2 == 0 ? 7 : -7));
    if (pavise::state_in_spec(t.spec, o)) g.states.push_back(o.key());
  }
  // Replans: mid-motion estimates of the first protocol throws (planned with pavise's choice: options 0), after a
  // reaction latency of up to 50 ms, their velocity off by up to 0.3 m/s per axis (the scenario of the cross-arch
  // digest's replan section).
  for (std::size_t i = 0; i < kReplanThrows; ++i) {
    BatchReplan r{};
    r.throw_index = static_cast<std::uint32_t>(i);
    r.fraction = rng.u(0.0, 1.0);
    r.latency = rng.u(0.0, 0.05);
    for (double& v : r.velocity) v = rng.u(-0.3, 0.3);
    g.replans.push_back(r);
  }
  for (std::size_t i = 0; i < kMirroredReplans; ++i) {  // the left arm's replans (the mirrored throws)
    BatchReplan r{};
    r.throw_index = static_cast<std::uint32_t>(mirrored_begin + i);
    r.fraction = rng.u(0.0, 1.0);
    r.latency = rng.u(0.0, 0.05);
    for (double& v : r.velocity) v = rng.u(-0.3, 0.3);
    g.replans.push_back(r);
  }
  // Blocker streams (after every other draw: the rest of the batch does not depend on them).
  for (std::size_t i = 0; i < protocol.size() && g.stream_begin.size() <= kBlockerStreams; ++i) {
    const pavise::LandingPrediction truth = pavise::predict_landing(protocol[i]);
    if (truth.status != pavise::Status::kOk) continue;
    pavise_host::StereoSensorOptions so;
    so.detection_range = kStreamDetectionRange;
    so.seed = kStreamSeed + i;
    if (g.stream_begin.size() > kBlockerStreams - kOutlierStreams) so.outlier_rate = kStreamOutlierRate;
    for (const pavise_host::StereoMeasurement& m : pavise_host::stereo_measurements(so, protocol[i], truth.time)) {
      BatchMeasurement b{};
      b.time = m.measurement.time;
      for (int k = 0; k < 3; ++k) b.position[k] = m.measurement.position[k];
      const pavise::Mat3& c = m.measurement.covariance;
      const double upper[6] = {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)};
      for (int k = 0; k < 6; ++k) b.covariance[k] = upper[k];
      // stereo_covariance is exactly symmetric, so the upper triangle gives back the same matrix bit for bit.
      if (c(1, 0) != c(0, 1) || c(2, 0) != c(0, 2) || c(2, 1) != c(1, 2)) {
        std::fprintf(stderr, "pavise_fw_batch: a stereo covariance is not exactly symmetric\n");
        std::exit(2);
      }
      b.now = m.arrival_time;
      g.measurements.push_back(b);
    }
    g.stream_begin.push_back(static_cast<std::uint32_t>(g.measurements.size()));
  }
  return g;
}

void emit(const Generated& g, const char* path) {
  FILE* f = std::fopen(path, "w");
  if (f == nullptr) {
    std::perror(path);
    std::exit(2);
  }
  std::fprintf(
      f,
      "// Generated by pavise_fw_reference --emit-batch (host_tools/firmware/reference/reference.cpp) at build "
      "time. Do not edit.\n// %zu throws (%zu aimed at extra goal states, %zu at longest-chain states), %zu IK "
      "poses, %zu lattice states, %zu replans, %zu blocker streams (%zu measurements).\n#include "
      "\"batch.hpp\"\n\nnamespace pavise_fw {\nnamespace {\n\n",
      g.throws.size(), g.aimed_extra, g.aimed_chain, g.poses.size(), g.states.size(), g.replans.size(),
      g.stream_begin.size() - 1, g.measurements.size());
  std::fprintf(f, "const BatchThrow kThrows[] = {\n");
  for (const BatchThrow& t : g.throws) {
    std::fprintf(f, "    {{%a, %a, %a}, {%a, %a, %a}, %u, static_cast<ThrowKind>(%u)},\n", t.position[0], t.position[1],
                 t.position[2], t.velocity[0], t.velocity[1], t.velocity[2], t.options, static_cast<unsigned>(t.kind));
  }
  std::fprintf(f, "};\n\nconst BatchPose kPoses[] = {\n");
  for (const BatchPose& p : g.poses) {
    std::fprintf(f, "    {{%a, %a, %a}, {", p.position[0], p.position[1], p.position[2]);
    for (int k = 0; k < 9; ++k) std::fprintf(f, "%s%a", k == 0 ? "" : ", ", p.rotation[k]);
    std::fprintf(f, "}, %a},\n", p.free_angle);
  }
  std::fprintf(f, "};\n\nconst std::uint64_t kStates[] = {\n");
  for (std::uint64_t s : g.states) std::fprintf(f, "    0x%016llxull,\n", static_cast<unsigned long long>(s));
  std::fprintf(f, "};\n\nconst BatchReplan kReplans[] = {\n");
  for (const BatchReplan& r : g.replans) {
    std::fprintf(f, "    {%u, %a, %a, {%a, %a, %a}},\n", r.throw_index, r.fraction, r.latency, r.velocity[0],
                 r.velocity[1], r.velocity[2]);
  }
  std::fprintf(f, "};\n\nconst BatchMeasurement kMeasurements[] = {\n");
  for (const BatchMeasurement& m : g.measurements) {
    std::fprintf(f, "    {%a, {%a, %a, %a}, {%a, %a, %a, %a, %a, %a}, %a},\n", m.time, m.position[0], m.position[1],
                 m.position[2], m.covariance[0], m.covariance[1], m.covariance[2], m.covariance[3], m.covariance[4],
                 m.covariance[5], m.now);
  }
  std::fprintf(f, "};\n\nconst std::uint32_t kStreamBegin[] = {");
  for (std::size_t k = 0; k < g.stream_begin.size(); ++k)
    std::fprintf(f, "%s%u", k == 0 ? "" : ", ", g.stream_begin[k]);
  std::fprintf(
      f,
      "};\n\n}  // namespace\n\nconst Batch kBatch = {kThrows, sizeof kThrows / sizeof kThrows[0], kPoses, "
      "sizeof kPoses / sizeof kPoses[0],\n                     kStates, sizeof kStates / sizeof kStates[0], kReplans, "
      "sizeof kReplans / sizeof kReplans[0],\n                     kMeasurements, sizeof kMeasurements / "
      "sizeof kMeasurements[0], kStreamBegin,\n                     sizeof kStreamBegin / sizeof kStreamBegin[0] - "
      "1};\n\n"
      "}  // namespace pavise_fw\n");
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: pavise_fw_batch FILE\n");
    return 2;
  }
  const Generated g = generate();
  emit(g, argv[1]);
  std::printf(
      "batch: %zu throws (%zu aimed at extra goal states, %zu at longest-chain states, %zu states skipped), "
      "%zu IK poses, %zu lattice states, %zu blocker streams (%zu measurements) -> %s\n",
      g.throws.size(), g.aimed_extra, g.aimed_chain, g.skipped, g.poses.size(), g.states.size(),
      g.stream_begin.size() - 1, g.measurements.size(), argv[1]);
  return 0;
}
