// Writes the fuzzers' seed corpus: throws of the paper's §IV protocol (as protocol parameters and as the exact
// doubles of the same throws), throws aimed at the cap, configurations' poses for the IK, and the landing quartics
// of the §IV throws. Deterministic (SplitMix64 from a fixed seed), so every build has the same seeds.
//   fuzz_seed_corpus <out_dir>   ->  <out_dir>/{plan,landing,quartic,ik,replan,estimator,blocker}/seed_NNNN
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <pavise/kinematics.hpp>
#include <pavise/landing.hpp>
#include <pavise/robot.hpp>
#include <string>
#include <vector>

#include "fuzz_input.hpp"

namespace {

struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
};

using Bytes = std::vector<std::uint8_t>;

void put_u32(Bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_double(Bytes& b, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
}
double unit_of(std::uint32_t v) { return static_cast<double>(v) / 4294967295.0; }

class Writer {
 public:
  explicit Writer(std::filesystem::path dir) : dir_(std::move(dir)) { std::filesystem::create_directories(dir_); }
  void write(const Bytes& b) {
    char name[32];
    std::snprintf(name, sizeof name, "seed_%04d", n_++);
    std::ofstream f(dir_ / name, std::ios::binary);
    f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  int count() const { return n_; }

 private:
  std::filesystem::path dir_;
  int n_ = 0;
};

constexpr int kProtocolThrows = 64;
constexpr int kAimedThrows = 32;
constexpr int kIkPoses = 64;

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seed_corpus <out_dir>\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  Writer plan(out / "plan"), landing(out / "landing"), quartic(out / "quartic"), ik(out / "ik");
  Writer replan(out / "replan"), estimator(out / "estimator"), blocker(out / "blocker");
  SplitMix rng{0x5345454443524Full};

  for (int i = 0; i < kProtocolThrows; ++i) {
    std::uint32_t u[4];
    for (std::uint32_t& v : u) v = static_cast<std::uint32_t>(rng.next() >> 32);
    const std::uint8_t flags = static_cast<std::uint8_t>(i % 4);  // both choice rules, both path kinds
    Bytes params{static_cast<std::uint8_t>(pavise_fuzz::Mode::kThrowProtocol)};
    for (std::uint32_t v : u) put_u32(params, v);
    params.push_back(flags);
    // The same throw as raw doubles.
    const pavise::ObjectState s =
        pavise_fuzz::protocol_throw(unit_of(u[0]), unit_of(u[1]), unit_of(u[2]), unit_of(u[3]));
    Bytes raw{static_cast<std::uint8_t>(pavise_fuzz::Mode::kRaw)};
    for (int k = 0; k < 3; ++k) put_double(raw, s.position[k]);
    for (int k = 0; k < 3; ++k) put_double(raw, s.velocity[k]);
    raw.push_back(flags);
    plan.write(params);
    plan.write(raw);
    // replan: the throw, flags 0 (its own motion, the object moved on), latency and splice fractions, a velocity
    // change; estimator: the throw, noise, time step, 40 measurements of plain points.
    Bytes rp(params.begin(), params.end() - 1);
    rp.push_back(0u);
    for (int k = 0; k < 5; ++k) put_u32(rp, static_cast<std::uint32_t>(rng.next() >> 32));
    replan.write(rp);
    Bytes es(params.begin(), params.end() - 1);
    put_u32(es, static_cast<std::uint32_t>(rng.next() >> 32));
    put_u32(es, 0x20000000u);  // a 6 ms step
    es.push_back(38u);
    for (int k = 0; k < 40; ++k) {
      es.push_back(0u);
      for (int c = 0; c < 3; ++c) put_u32(es, static_cast<std::uint32_t>(rng.next() >> 32));
    }
    estimator.write(es);
    // blocker: the throw, small noise, a 10 ms step, 20 ms latency, 90 plain points.
    Bytes bl(params.begin(), params.end() - 1);
    put_u32(bl, 0x01000000u);
    put_u32(bl, 0x30000000u);
    put_u32(bl, 0x66666666u);
    bl.push_back(88u);
    for (int k = 0; k < 90; ++k) {
      bl.push_back(0u);
      for (int c = 0; c < 3; ++c) put_u32(bl, static_cast<std::uint32_t>(rng.next() >> 32));
    }
    blocker.write(bl);
    landing.write(params);
    landing.write(raw);
    // Its landing quartic, raw (a[0] first), for the quartic fuzzer.
    const std::array<double, 5> q = pavise::landing_quartic(s, pavise::default_surface());
    Bytes qb{1u};
    for (double c : q) put_double(qb, c);
    quartic.write(qb);
  }
  for (int i = 0; i < kAimedThrows; ++i) {
    Bytes b{static_cast<std::uint8_t>(pavise_fuzz::Mode::kThrowAimed)};
    for (int k = 0; k < 6; ++k) put_u32(b, static_cast<std::uint32_t>(rng.next() >> 32));
    b.push_back(static_cast<std::uint8_t>(i % 4));
    plan.write(b);
    landing.write(b);
  }
  for (int i = 0; i < 16; ++i) {  // chosen roots (real, then complex pairs)
    Bytes b{static_cast<std::uint8_t>(i % 2 == 0 ? 0u : 2u)};
    for (int k = 0; k < 4; ++k) {
      b.push_back(static_cast<std::uint8_t>(rng.next()));
      put_u32(b, static_cast<std::uint32_t>(rng.next() >> 32));
    }
    put_u32(b, static_cast<std::uint32_t>(rng.next() >> 32));
    quartic.write(b);
  }
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  for (int i = 0; i < kIkPoses; ++i) {
    Bytes b{0u};  // a configuration's own pose
    std::uint32_t u[pavise::kArmJoints];
    pavise::JointVector qv;
    for (int j = 0; j < pavise::kArmJoints; ++j) {
      u[j] = static_cast<std::uint32_t>(rng.next() >> 32);
      put_u32(b, u[j]);
      qv(j) = lo(j) + (hi(j) - lo(j)) * unit_of(u[j]);
    }
    b.push_back(static_cast<std::uint8_t>(i % 2));
    ik.write(b);
    // The same pose as raw doubles (position, rotation column-major, free angle).
    pavise::Pose p;
    if (pavise::shield_pose(qv, &p) != pavise::Status::kOk) continue;
    Bytes raw{3u};
    for (int k = 0; k < 3; ++k) put_double(raw, p.position[k]);
    for (int k = 0; k < 9; ++k) put_double(raw, p.rotation(k % 3, k / 3));
    put_double(raw, qv(2));
    ik.write(raw);
  }
  std::printf("seed corpus in %s: plan %d, landing %d, quartic %d, ik %d, replan %d, estimator %d files\n", out.c_str(),
              plan.count(), landing.count(), quartic.count(), ik.count(), replan.count(), estimator.count());
  return 0;
}
