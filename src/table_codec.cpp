// The codecs of the table encodings (ctmp/table_index.hpp): each written once, used by the planner, the lookups,
// the generator and the tests.
#include <pavise/ctmp/table_index.hpp>
#include <pavise/ik.hpp>

namespace pavise {
namespace {
//! Bits of the key fields (ctmp/lattice.hpp: positions 10 with kKeyPositionBias, orientations 6, free angle 8).
constexpr std::uint32_t kPositionBits = 10;
constexpr std::uint32_t kOrientationBits = 6;
constexpr std::uint32_t kFreeBits = 8;
// Field offsets of the extra key, least significant first.
constexpr std::uint32_t kFreeShift = 0;
constexpr std::uint32_t kRollShift = kFreeShift + kFreeBits;
constexpr std::uint32_t kZShift = kRollShift + kOrientationBits;
constexpr std::uint32_t kYShift = kZShift + kPositionBits;
constexpr std::uint32_t kXShift = kYShift + kPositionBits;
constexpr std::uint32_t kPitchShift = kXShift + kPositionBits;
constexpr std::uint32_t kYawShift = kPitchShift + kOrientationBits;
static_assert(kZShift == static_cast<std::uint32_t>(kExtraPoseShift), "the pose prefix starts at the z field");

constexpr std::uint64_t field(std::int32_t v, std::uint32_t bits) noexcept {
  return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v) & ((1u << bits) - 1u));
}
constexpr std::int32_t unfield(std::uint64_t key, std::uint32_t shift, std::uint32_t bits) noexcept {
  return static_cast<std::int32_t>((key >> shift) & ((1u << bits) - 1u));
}
}  // namespace

std::uint64_t position_code_count(const LatticeSpec& spec) noexcept {
  const auto n = [&](int axis) {
    const std::int32_t c = spec.axis[static_cast<std::size_t>(axis)].count;
    return c > 0 ? static_cast<std::uint64_t>(c) : 0u;
  };
  return n(kAxisX) * n(kAxisY) * n(kAxisZ);
}

std::uint32_t position_code(const LatticeSpec& spec, const LatticeState& s) noexcept {
  const LatticeAxis& ax = spec.axis[kAxisX];
  const LatticeAxis& ay = spec.axis[kAxisY];
  const LatticeAxis& az = spec.axis[kAxisZ];
  return static_cast<std::uint32_t>(((s.i[kAxisX] - ax.min_index) * ay.count + (s.i[kAxisY] - ay.min_index)) *
                                        az.count +
                                    (s.i[kAxisZ] - az.min_index));
}

void position_from_code(const LatticeSpec& spec, std::uint32_t code, LatticeState* s) noexcept {
  if (s == nullptr) return;
  const LatticeAxis& ax = spec.axis[kAxisX];
  const LatticeAxis& ay = spec.axis[kAxisY];
  const LatticeAxis& az = spec.axis[kAxisZ];
  if (ay.count < 1 || az.count < 1) return;
  const std::uint32_t ny = static_cast<std::uint32_t>(ay.count), nz = static_cast<std::uint32_t>(az.count);
  s->i[kAxisZ] = static_cast<std::int16_t>(static_cast<std::int32_t>(code % nz) + az.min_index);
  s->i[kAxisY] = static_cast<std::int16_t>(static_cast<std::int32_t>((code / nz) % ny) + ay.min_index);
  s->i[kAxisX] = static_cast<std::int16_t>(static_cast<std::int32_t>(code / (nz * ny)) + ax.min_index);
}

std::uint64_t extra_order_key(const LatticeState& s) noexcept {
  return (field(s.i[kAxisYaw], kOrientationBits) << kYawShift) |
         (field(s.i[kAxisPitch], kOrientationBits) << kPitchShift) |
         (field(s.i[kAxisX] + kKeyPositionBias, kPositionBits) << kXShift) |
         (field(s.i[kAxisY] + kKeyPositionBias, kPositionBits) << kYShift) |
         (field(s.i[kAxisZ] + kKeyPositionBias, kPositionBits) << kZShift) |
         (field(s.i[kAxisRoll], kOrientationBits) << kRollShift) | (field(s.i[kAxisFree], kFreeBits) << kFreeShift);
}

LatticeState extra_key_state(std::uint64_t key) noexcept {
  LatticeState s;
  s.i[kAxisYaw] = static_cast<std::int16_t>(unfield(key, kYawShift, kOrientationBits));
  s.i[kAxisPitch] = static_cast<std::int16_t>(unfield(key, kPitchShift, kOrientationBits));
  s.i[kAxisX] = static_cast<std::int16_t>(unfield(key, kXShift, kPositionBits) - kKeyPositionBias);
  s.i[kAxisY] = static_cast<std::int16_t>(unfield(key, kYShift, kPositionBits) - kKeyPositionBias);
  s.i[kAxisZ] = static_cast<std::int16_t>(unfield(key, kZShift, kPositionBits) - kKeyPositionBias);
  s.i[kAxisRoll] = static_cast<std::int16_t>(unfield(key, kRollShift, kOrientationBits));
  s.i[kAxisFree] = static_cast<std::int16_t>(unfield(key, kFreeShift, kFreeBits));
  return s;
}

bool roll_mask_has(std::uint64_t mask, std::int32_t roll) noexcept {
  return roll >= 0 && roll < kRollMaskBits && ((mask >> roll) & 1u) != 0;
}

namespace {
// Set bits of a 64-bit word in a fixed number of steps (SWAR): the planner asks it for every candidate, so it must
// not loop over the 64 bits.
std::int32_t popcount64(std::uint64_t v) noexcept {
  v = v - ((v >> 1) & 0x5555555555555555ull);
  v = (v & 0x3333333333333333ull) + ((v >> 2) & 0x3333333333333333ull);
  v = (v + (v >> 4)) & 0x0F0F0F0F0F0F0F0Full;
  return static_cast<std::int32_t>((v * 0x0101010101010101ull) >> 56);
}
}  // namespace

std::int32_t roll_mask_rank(std::uint64_t mask, std::int32_t roll) noexcept {
  if (!roll_mask_has(mask, roll)) return -1;
  // The allowed rolls below `roll` (roll < kRollMaskBits, so the shift is defined).
  return popcount64(mask & ((std::uint64_t{1} << roll) - 1u));
}

std::int32_t roll_mask_count(std::uint64_t mask) noexcept { return popcount64(mask); }

Status state_joints(const LatticeSpec& spec, const LatticeState& s, JointVector* q) noexcept {
  if (q == nullptr) return Status::kInvalidInput;
  Pose pose;
  double free_angle = 0.0;
  const Status st = state_to_pose(spec, s, &pose, &free_angle);
  if (st != Status::kOk) return st;
  return ik_selected(pose, free_angle, q);
}

}  // namespace pavise
