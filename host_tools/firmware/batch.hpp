#pragma once
//! @file batch.hpp
//! The batch the Cortex-M7 test image runs under QEMU and the x86-64 reference program runs natively: the same
//! inputs (generated once on the host, compiled into the image as exact hexfloat literals), the same calls into the
//! runtime, and a digest of every output bit, so the two digests must be equal bit for bit. Shared by
//! batch_run.cpp (both builds), reference/reference.cpp (host: generates the batch, prints the reference digest)
//! and qemu_main.cpp (target: counts instructions and measures the stack around each call).
//!
//! Only the runtime and this header: no heap, no exceptions, no libm beyond what the runtime itself calls.

#include <cstddef>
#include <cstdint>
#include <pavise/ctmp/lattice.hpp>
#include <pavise/status.hpp>
#include <pavise/types.hpp>

namespace pavise_fw {

//! Where a throw of the batch comes from.
enum class ThrowKind : std::uint8_t {
  kProtocol = 0,     //!< the paper's §IV protocol (the law of tests/test_planner.cpp), seeded
  kExtraGoal = 1,    //!< aimed at an extra goal state of the default table (the most candidates per landing)
  kLongestChain = 2  //!< aimed at a state whose subregion has the table's longest greedy chain
};

//! PlanOptions of a throw, as bits.
inline constexpr std::uint8_t kOptFirstCandidate = 1u;  //!< Choice::kFirstCandidate (the paper's rule)
inline constexpr std::uint8_t kOptPaperPath = 2u;       //!< direct_segments = false (greedy walk + stored path)

struct BatchThrow {
  double position[3];  //!< [m]
  double velocity[3];  //!< [m/s]
  std::uint8_t options;
  ThrowKind kind;
};

//! An IK query: a shield pose and the free angle.
struct BatchPose {
  double position[3];  //!< [m]
  double rotation[9];  //!< column-major
  double free_angle;   //!< [rad]
};

//! A replan during a planned throw's motion: the throw (an index into Batch::throws, planned with its options),
//! the instant of the new estimate as a fraction of that plan's execution time, the reaction latency, and the
//! estimate's velocity error (the position follows the true parabola). When latency <= kChainedReplanLatency, the
//! replan is replanned again 20 ms later from its own transition (the other kind of current motion).
struct BatchReplan {
  std::uint32_t throw_index;
  double fraction;     //!< [0, 1)
  double latency;      //!< [s]
  double velocity[3];  //!< added to the true velocity [m/s]
};
inline constexpr double kChainedReplanLatency = 0.02;  //!< [s]

//! One stereo measurement of a recorded stream, as pavise::Blocker::update takes it: the capture time, the measured
//! position, the covariance the noise was drawn with (symmetric: its upper triangle xx, xy, xz, yy, yz, zz) and the
//! arrival time `now` (capture + the camera's latency).
struct BatchMeasurement {
  double time;           //!< [s] capture time (the throw starts at 0)
  double position[3];    //!< [m] base_footprint
  double covariance[6];  //!< [m^2] upper triangle, row by row
  double now;            //!< [s] arrival time
};

//! Grid of the commanded state the blocker section records for each stream [s], and the samples' bound.
inline constexpr double kBlockerSampleStep = 0.01;
inline constexpr std::uint32_t kMaxBlockerSamples = 500;  //!< 5 s at 10 ms: longer than any §IV flight + tail
//! [s] samples continue this long after the later of the last update and the motion's execution time.
inline constexpr double kBlockerSampleTail = 0.1;

//! The generated data (batch_data.cpp, written by `pavise_fw_reference --emit-batch`).
struct Batch {
  const BatchThrow* throws;
  std::size_t throw_count;
  const BatchPose* poses;
  std::size_t pose_count;
  const std::uint64_t* states;  //!< LatticeState keys of the default table: lookups, and greedy walks if covered
  std::size_t state_count;
  const BatchReplan* replans;
  std::size_t replan_count;
  //! Recorded measurement streams of §IV throws for the blocker: stream s is
  //! measurements[stream_begin[s] .. stream_begin[s + 1]).
  const BatchMeasurement* measurements;
  std::size_t measurement_count;
  const std::uint32_t* stream_begin;  //!< stream_count + 1 offsets
  std::size_t stream_count;
};

//! The compiled-in batch (defined in the generated batch_data.cpp).
extern const Batch kBatch;

// ---- text --------------------------------------------------------------------------------------------------------

//! One line of output, formatted without the C library's printf (which would bring stdio and its buffers into the
//! image). Capacity kLineLength - 1 characters; longer text is cut.
class Line {
 public:
  static constexpr std::size_t kLineLength = 128;
  Line& text(const char* s) {
    for (std::size_t i = 0; s[i] != '\0' && n_ + 1 < kLineLength; ++i) buf_[n_++] = s[i];  // bounded: kLineLength
    buf_[n_] = '\0';
    return *this;
  }
  Line& dec(std::uint64_t v) {
    char d[20];
    int k = 0;
    do {  // bounded: 20 digits
      d[k++] = static_cast<char>('0' + v % 10u);
      v /= 10u;
    } while (v != 0u && k < 20);
    while (k > 0 && n_ + 1 < kLineLength) buf_[n_++] = d[--k];  // bounded: k <= 20
    buf_[n_] = '\0';
    return *this;
  }
  //! `digits` hexadecimal digits of v, most significant first.
  Line& hex(std::uint64_t v, int digits = 16) {
    for (int i = digits - 1; i >= 0 && n_ + 1 < kLineLength; --i)
      buf_[n_++] = "0123456789abcdef"[(v >> (4 * i)) & 0xFu];
    buf_[n_] = '\0';
    return *this;
  }
  //! Spaces up to the column.
  Line& pad(std::size_t column) {
    while (n_ < column && n_ + 1 < kLineLength) buf_[n_++] = ' ';  // bounded: kLineLength
    buf_[n_] = '\0';
    return *this;
  }
  const char* c_str() const { return buf_; }

 private:
  char buf_[kLineLength] = {};
  std::size_t n_ = 0;
};

// ---- digest ----------------------------------------------------------------------------------------------------

//! FNV-1a 64 over the little-endian bytes of every recorded value, per section. Optionally prints each value
//! (--dump), and can flip the lowest bit of the first value (--perturb: the comparison's self-test).
class Recorder {
 public:
  using Print = void (*)(const char* line);
  Recorder(const char* section, Print dump, bool* perturb) : section_(section), dump_(dump), perturb_(perturb) {}

  void add_u64(std::uint64_t v, char tag);
  void add(double v);
  void add(bool v) { add_u64(v ? 1u : 0u, 'b'); }
  void add(std::uint32_t v) { add_u64(v, 'u'); }
  void add(std::uint64_t v) { add_u64(v, 'k'); }
  void add(std::int64_t v) { add_u64(static_cast<std::uint64_t>(v), 'i'); }
  void add(pavise::Status s) { add_u64(static_cast<std::uint8_t>(s), 's'); }
  void add(const pavise::Vec3& v);
  void add(const pavise::Mat3& m);
  void add(const pavise::JointVector& q);
  //! The batch item the next values belong to (recorded too, so that a dump locates every difference).
  void item(std::size_t i) { add_u64(i, 'n'); }

  const char* section() const { return section_; }
  std::uint64_t hash() const { return hash_; }
  std::uint64_t count() const { return count_; }
  std::uint64_t nans() const { return nans_; }

 private:
  const char* section_;
  Print dump_;
  bool* perturb_;
  std::uint64_t hash_ = 0xCBF29CE484222325ull;
  std::uint64_t count_ = 0;
  std::uint64_t nans_ = 0;
};

// ---- running -----------------------------------------------------------------------------------------------------

//! What is measured per call on the target (the host passes no clock).
enum class Op : std::uint8_t {
  kEmpty = 0,       //!< nothing between the two clock reads: the measurement's own cost, subtracted from the rest
  kValidateTable,   //!< validate_table(default_table()): the start-up check
  kLanding,         //!< predict_landing
  kIk,              //!< ik_selected
  kLookup,          //!< table_lookup
  kWalk,            //!< greedy_walk to the subregion's attractor
  kTiming,          //!< time_path of a plan's waypoints
  kPlan,            //!< plan_block
  kTableIntegrity,  //!< check_table_integrity(default_table()): the start-up CRC-32 of the table's constant data
  kReplan,          //!< Planner::replan from a moving arm
  kBlockerUpdate,   //!< Blocker::update on one measurement (work: the plans + replans it ran, 0 or 1)
  kCount
};
const char* op_name(Op op);

//! Hooks of the target image: a clock read around every measured call, and the start/end of each section (where
//! the image repaints and measures the stack). All optional.
struct Meter {
  std::uint64_t (*now)() = nullptr;  //!< monotonic clock [ticks]
  void (*sample)(Op op, std::uint32_t index, std::uint64_t ticks, std::uint32_t work) = nullptr;  //!< one call
  void (*section_begin)(const char* name) = nullptr;
  void (*section_end)(const char* name) = nullptr;
};

//! Output of one section: name, values, NaNs, hash.
struct SectionDigest {
  const char* name;
  std::uint64_t values;
  std::uint64_t nans;
  std::uint64_t hash;
};

//! Number of digest sections run_batch produces.
inline constexpr std::size_t kSections = 10;

//! What run_batch does besides running: print every value of the section named dump (nullptr: none), run only the
//! section named only (nullptr: all), flip the first recorded bit (perturb: the comparison's self-test).
struct RunOptions {
  const char* dump = nullptr;
  const char* only = nullptr;
  bool perturb = false;
};

//! Runs the batch through the runtime, recording every output. Returns the number of sections written to out.
std::size_t run_batch(const Batch& batch, const Meter& meter, Recorder::Print print, const RunOptions& options,
                      SectionDigest (&out)[kSections]);

//! "pavise firmware batch digest format N" header, one "section ..." line per section and the "total ..." line,
//! through print (the host and the image print exactly the same text).
void print_digest(const SectionDigest* d, std::size_t n, Recorder::Print print);

}  // namespace pavise_fw
