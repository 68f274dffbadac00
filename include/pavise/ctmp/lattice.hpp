#pragma once
//! @file lattice.hpp
//! The 7-D workspace lattice of the constant-time planner (paper §II.B and Table I; docs/ctmp.md): the shield pose
//! (x, y, z, roll, pitch, yaw) plus the free angle (right upper-arm roll), the 14 motion primitives, the heuristic,
//! the goal region G_S and the ONE greedy successor function that preprocessing and query share.
//!
//! Everything here is a pure function of its arguments, heap-free, with every loop bounded by kLatticeDims or
//! kNumPrimitives. The state -> joints map and the goal-region test are passed in as plain function pointers with
//! a context pointer, so the host preprocessing and the runtime call literally the same code.

#include <pavise/landing.hpp>
#include <pavise/status.hpp>
#include <pavise/types.hpp>

#include <array>
#include <cstdint>

namespace pavise {

inline constexpr int kLatticeDims = 7;     //!< x, y, z, roll, pitch, yaw, free angle
inline constexpr int kNumPrimitives = 14;  //!< +/-1 index step in each coordinate (Table I)

//! Coordinate order of a lattice state (and of the weights of the lattice metric).
enum LatticeAxisId : int {
  kAxisX = 0,      //!< [m] shield centre, base_footprint
  kAxisY = 1,      //!< [m]
  kAxisZ = 2,      //!< [m]
  kAxisRoll = 3,   //!< [rad] rotation about the shield normal (local x)
  kAxisPitch = 4,  //!< [rad]
  kAxisYaw = 5,    //!< [rad]
  kAxisFree = 6,   //!< [rad] free angle = r_upper_arm_roll_joint
};

//! How an axis maps values to indices.
enum class AxisKind : std::uint8_t {
  kCell = 0,      //!< index floor((v - origin)/res), value origin + (i + 0.5) res: positions (ctmp.md §2.1)
  kNodal = 1,     //!< index round((v - origin)/res), value origin + i res, i in [0, count-1], no wrap
  kWrapping = 2,  //!< nodal over a full turn: origin 0, count res = 2 pi, indices modulo count
};

//! One coordinate of the lattice. Footprint: 40 bytes.
struct LatticeAxis {
  AxisKind kind = AxisKind::kCell;
  double origin = 0.0;         //!< kCell: lower edge of cell 0; kNodal: value of index 0 [m] or [rad]
  double res = 0.02;           //!< step [m] or [rad], > 0
  double last = 0.0;           //!< kNodal: value of index count-1, returned exactly (keeps ends inside joint limits)
  std::int32_t min_index = 0;  //!< smallest index (kNodal and kWrapping: 0)
  std::int32_t count = 1;      //!< number of indices
};

//! The lattice: one LatticeAxis per coordinate, in LatticeAxisId order. Footprint: 280 bytes.
struct LatticeSpec {
  std::array<LatticeAxis, kLatticeDims> axis{};
};

//! Position index bias in the key: a position index i is stored as i + kKeyPositionBias in 10 bits.
inline constexpr std::int32_t kKeyPositionBias = 512;

//! The paper's lattice (§IV, Table I): 0.02 m cells over x in [0.60, 1.00), y in [-0.70, 0.10), z in [0.10, 1.70)
//! (the right half of the default cap with margin); roll and yaw 36 values of 10 deg (wrapping); pitch 19 values
//! over [-90, 90] deg; free angle over the right upper-arm-roll soft range [-3.75, 0.65] rad with
//! count = round(span / 2.5 deg) = 101 steps of span / 101 (102 values, both limits included, no wrap).
LatticeSpec paper_lattice_spec() noexcept;

//! kOk, or kInvalidInput when an axis is malformed (non-finite, res <= 0, count < 1) or does not fit the key:
//! positions need indices in [-512, 511]; roll, pitch, yaw at most 64 indices from 0; free angle at most 256.
//! Roll and yaw must be kWrapping with an even count, pitch and free angle kNodal, x, y, z kCell.
Status validate_spec(const LatticeSpec& spec) noexcept;

//! A lattice state: one index per coordinate, in LatticeAxisId order. Footprint: 14 bytes.
struct LatticeState {
  std::array<std::int16_t, kLatticeDims> i{};

  //! Canonical 64-bit key, most significant first: 8 zero bits | yaw 6 | pitch 6 | roll 6 | free angle 8 |
  //! x+512 10 | y+512 10 | z+512 10. Orientation leads, so sorted keys group states by orientation cell.
  //! Depends only on the indices (not on the spec); injective over states that pass state_in_spec.
  std::uint64_t key() const noexcept;
  //! Inverse of key() (the unused top bits are ignored).
  static LatticeState from_key(std::uint64_t key) noexcept;
};

inline bool operator==(const LatticeState& a, const LatticeState& b) noexcept { return a.i == b.i; }
inline bool operator!=(const LatticeState& a, const LatticeState& b) noexcept { return !(a == b); }
//! Ordering by key (the only order used anywhere for ties and containers).
inline bool operator<(const LatticeState& a, const LatticeState& b) noexcept { return a.key() < b.key(); }

//! True when every index lies in its axis range.
bool state_in_spec(const LatticeSpec& spec, const LatticeState& s) noexcept;

//! Value of index i on an axis (kWrapping: decoded into (-pi, pi]) [m] or [rad].
double axis_value(const LatticeAxis& axis, std::int32_t i) noexcept;

//! R = Rz(yaw) Ry(pitch) Rx(roll). The shield normal is the local x axis (column 0), so roll turns the disc about
//! its own normal.
Mat3 rotation_zyx(double roll, double pitch, double yaw) noexcept;

//! Shield pose (cell value: position centre, R = rotation_zyx) and free angle [rad] of a state.
//! kInvalidInput when the state is outside the spec.
Status state_to_pose(const LatticeSpec& spec, const LatticeState& s, Pose* shield, double* free_angle) noexcept;

//! Nearest state of (position, Euler angles, free angle): positions by floor, roll and yaw normalised into
//! [0, 2 pi) and rounded modulo the count, pitch and free angle rounded. kInvalidInput for non-finite input or
//! |value| > 1e3; kNotCovered when a position or pitch falls outside the spec's range; kOutsideJointLimits when
//! the free angle rounds outside its range.
Status snap_euler(const LatticeSpec& spec, const Vec3& position, double roll, double pitch, double yaw,
                  double free_angle, LatticeState* out) noexcept;

//! snap_euler of a shield pose: ZYX Euler angles extracted from the rotation (at |cos pitch| < 1e-12, gimbal
//! lock, yaw := 0 and the whole turn goes to roll). kInvalidInput when the rotation is not orthonormal (1e-6).
Status snap_pose(const LatticeSpec& spec, const Pose& shield, double free_angle, LatticeState* out) noexcept;

//! Motion primitive p in [0, 14): axis p / 2, step +1 for even p and -1 for odd p, i.e. the fixed order
//! +x -x +y -y +z -z +roll -roll +pitch -pitch +yaw -yaw +fa -fa. Roll and yaw wrap; a step out of any other
//! range gives no successor (false). Pred = Succ because the set is symmetric.
bool apply_primitive(const LatticeSpec& spec, const LatticeState& s, int primitive, LatticeState* out) noexcept;

// ---- the state -> joints map and the goal region, as plain callbacks ----------------------------------------

//! Deterministic state -> joint vector (IK with the project's fixed rule). Must return the same bits for the same
//! state every time; anything but kOk means "no configuration".
using JointMapFn = Status (*)(const void* context, const LatticeState& s, JointVector* q);
struct JointMap {
  JointMapFn fn = nullptr;
  const void* context = nullptr;
};

//! Membership of G_S. Must be a pure function of the state.
using GoalContainsFn = bool (*)(const void* context, const LatticeState& s);
struct GoalPredicate {
  GoalContainsFn contains = nullptr;
  const void* context = nullptr;
};

// ---- heuristic ----------------------------------------------------------------------------------------------

enum class Metric : std::uint8_t {
  kJoint = 0,    //!< Euclidean distance of the two joint vectors [rad] (the paper)
  kLattice = 1,  //!< sqrt(sum_k (w_k d_k)^2) over the index differences d_k (roll, yaw: shortest way round)
};

//! Largest lattice-metric weight: keeps sum (w d)^2 below 2^53, so h^2 is an exact integer in a double too.
inline constexpr std::uint32_t kMaxLatticeWeight = 4096;

//! The heuristic h(a, b). Footprint: 48 bytes.
struct Heuristic {
  Metric metric = Metric::kLattice;
  //! kLattice: cost of one index step per axis (LatticeAxisId order), integers in [1, kMaxLatticeWeight].
  std::array<std::uint32_t, kLatticeDims> weights{{1, 1, 1, 1, 1, 1, 1}};
  //! kJoint: the state -> joints map.
  JointMap joints{};
  //! δ [h units]: a candidate whose h is less than best + δ is reported as tied. kLattice compares exact
  //! integers, identical on every platform, so δ = 0 (no ties reported) is right there; kJoint needs δ larger
  //! than twice the cross-platform error of h (default 1e-9 rad, vs ~1e-15 expected).
  double tie_tolerance = 0.0;
};

//! The paper's setting: joint metric (r_max 0.06 rad is the caller's), δ = 1e-9.
Heuristic joint_heuristic(const JointMap& joints) noexcept;

//! The target of h(., target) prepared once (for kJoint its joint vector). Footprint: 80 bytes.
struct HeuristicTarget {
  LatticeState state{};
  JointVector q = JointVector::Zero();
};

//! Work counters (for the bound tests); every field only ever grows.
struct LatticeWork {
  std::uint32_t heuristic_evals = 0;  //!< h evaluations
  std::uint32_t joint_calls = 0;      //!< JointMap calls
  std::uint32_t goal_tests = 0;       //!< GoalPredicate calls
};

//! kOk, or kInvalidInput (spec, target or heuristic malformed), or the JointMap's status (kJoint).
Status prepare_target(const LatticeSpec& spec, const Heuristic& h, const LatticeState& target, HeuristicTarget* out,
                      LatticeWork* work = nullptr) noexcept;

//! One heuristic value. `h2` is the exact integer sum (w d)^2 for kLattice (0 for kJoint); `h` the distance.
struct HValue {
  double h = 0.0;
  std::uint64_t h2 = 0;
};

//! h(s, target). False (and *out untouched) when kJoint cannot map s to joints.
bool heuristic_to(const LatticeSpec& spec, const Heuristic& h, const HeuristicTarget& target, const LatticeState& s,
                  HValue* out, LatticeWork* work = nullptr) noexcept;

//! Strict order of heuristic values: kLattice by the exact h2, kJoint by h.
bool h_less(const Heuristic& h, const HValue& a, const HValue& b) noexcept;

// ---- the shared greedy successor ----------------------------------------------------------------------------

//! Result of greedy_next. Footprint: 40 bytes.
struct GreedyStep {
  LatticeState next{};           //!< the chosen successor (meaningful when primitive >= 0)
  HValue h{};                    //!< h(next, target)
  std::int8_t primitive = -1;    //!< chosen primitive; -1: no successor inside G_S with a defined h
  std::uint16_t candidates = 0;  //!< bit p: successor p exists, lies in G_S and has a defined h
  std::uint16_t ties = 0;        //!< bit p (p != primitive): h(p) - h(next) < δ, i.e. another platform may pick p
  bool found() const noexcept { return primitive >= 0; }
};

//! next(s): argmin of h(t, target) over the successors t of s inside G_S, ties broken by primitive order (the
//! first minimum wins). Reports every other candidate within δ (Heuristic::tie_tolerance) in `ties`.
//! kOk (also when there is no successor: out->primitive = -1), or kInvalidInput (s outside the spec, null
//! callbacks). Bounded: kNumPrimitives goal tests and heuristic evaluations.
Status greedy_next(const LatticeSpec& spec, const Heuristic& h, const GoalPredicate& goal,
                   const HeuristicTarget& target, const LatticeState& s, GreedyStep* out,
                   LatticeWork* work = nullptr) noexcept;

// ---- the goal region G_S on the spherical cap ---------------------------------------------------------------

//! Parameters of G_S (paper §II.B). Defaults: the paper's cap (landing.hpp default_surface()).
struct CapGoalParams {
  SphericalCap surface = default_surface();
  //! ε [m]: | |c - centre| - radius | < ε for the cell centre c. Must exceed sqrt(2)/2 Δmax = 0.0141 m
  //! (connectivity, §II.B) and sqrt(3)/2 res = 0.0173 m (the cell of every surface point is inside): 0.02.
  double shell = 0.02;
  //! [rad] added to the half-angle: a surface point at the rim has its cell centre up to sqrt(3)/2 res away,
  //! i.e. asin(0.0173 / (1.56 - 0.02)) = 0.0113 rad further out; 0.0125.
  double angle_margin = 0.0125;
  bool right_half = true;  //!< keep y_centre < 0 only (cell centres are never exactly 0)
  //! Yaw window (wrapping): indices first, first+1, ..., first+length-1 (mod count). Default -40..40 deg.
  std::int32_t yaw_first = 32;
  std::int32_t yaw_length = 9;
  std::int32_t pitch_min = 3;  //!< pitch index range, default -60..60 deg
  std::int32_t pitch_max = 15;
  std::uint64_t roll_mask = 1;  //!< bit k: roll index k allowed. Default roll 0 only (the disc is symmetric)
  std::int32_t free_min = 0;    //!< free-angle index range, default all
  std::int32_t free_max = 101;
};

//! A ready G_S: spec, parameters and the derived cos(half_angle + margin). Footprint: ~440 bytes.
struct CapGoalRegion {
  LatticeSpec spec{};
  CapGoalParams params{};
  double cos_limit = 1.0;  //!< cos(half_angle + angle_margin)
  //! The predicate view (context = this; the region must outlive it).
  GoalPredicate predicate() const noexcept;
};

//! kOk, or kInvalidInput / kInvalidSurface for a malformed spec, surface or window.
Status make_cap_goal_region(const LatticeSpec& spec, const CapGoalParams& params, CapGoalRegion* out) noexcept;

//! Membership of G_S (false outside the spec).
bool cap_goal_contains(const CapGoalRegion& region, const LatticeState& s) noexcept;

//! [m] distance of the two position tests (shell and cap angle) from their thresholds at the cell centre of s
//! (the smaller one). The generator asserts it exceeds ~1e-9 for every state it emits, so that no membership
//! decision hinges on the last bits of sqrt or cos on any platform.
double cap_goal_margin(const CapGoalRegion& region, const LatticeState& s) noexcept;

}  // namespace pavise
