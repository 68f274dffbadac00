// Minimal bare-metal application: calls the public runtime API and leaves the results in a mailbox a debugger
// (or a host over SWD) can read. It exists to prove the runtime links for Cortex-M7 without heap or exception
// support, and to measure its size and stack depth (see check_image.py).
#include <pavise/landing.hpp>
#include <pavise/pavise.hpp>
#include <pavise/planner.hpp>
#include <pavise/replan.hpp>
#include <pavise/tables.hpp>

#include <cstddef>
#include <cstdint>

namespace {

//! Results of the last run, kept in RAM where a debugger finds them by symbol name.
struct Mailbox {
  std::uint32_t runs;               //!< Number of completed passes over the API.
  std::uint32_t status_name_chars;  //!< Sum of the lengths of all status names (proves the table is linked).
  std::uint8_t landing_status;      //!< pavise::Status of the last predict_landing
  double landing_time;              //!< [s]
  double landing_point[3];          //!< [m], base_footprint
  std::uint8_t startup_status;      //!< pavise::Status of the start-up checks (kOk, or why nothing plans)
  std::uint8_t plan_status;         //!< pavise::Status of the last plan_block on the default table
  std::uint32_t plan_waypoints;     //!< waypoints of that plan
  double plan_execution_time;       //!< [s]
  double plan_margin;               //!< [s]
  std::uint8_t replan_status;       //!< pavise::Status of the replan during that plan's motion
  std::uint32_t replan_candidate;   //!< the candidate the replan chose
  double replan_execution_time;     //!< [s] from the splice
  const char* assert_expr;          //!< Set by pavise_assert_failed.
  const char* assert_file;
  int assert_line;
};

volatile Mailbox g_mailbox{};

constexpr pavise::Status kStatuses[] = {pavise::Status::kOk,
                                        pavise::Status::kInvalidInput,
                                        pavise::Status::kInvalidSurface,
                                        pavise::Status::kTableMismatch,
                                        pavise::Status::kMissesSphere,
                                        pavise::Status::kOutsideCap,
                                        pavise::Status::kStartsInside,
                                        pavise::Status::kUnreachable,
                                        pavise::Status::kOutsideJointLimits,
                                        pavise::Status::kDegenerate,
                                        pavise::Status::kNotCovered,
                                        pavise::Status::kInCollision,
                                        pavise::Status::kLate,
                                        pavise::Status::kBudgetExhausted,
                                        pavise::Status::kCapacityExceeded,
                                        pavise::Status::kNotReady,
                                        pavise::Status::kTableCorrupt,
                                        pavise::Status::kNoSafeMotion};

constexpr std::size_t kMaxNameLength = 64;  // bound on the strlen loop below

std::uint32_t bounded_length(const char* s) {
  std::uint32_t n = 0;
  while (n < kMaxNameLength && s[n] != '\0') ++n;
  return n;
}

void exercise_status_table() {
  std::uint32_t chars = 0;
  for (pavise::Status s : kStatuses) {
    chars += bounded_length(pavise::status_name(s));
    chars += bounded_length(pavise::to_string(s)) > 0 ? 0u : 1000u;  // every message must be non-empty
  }
  g_mailbox.status_name_chars = chars;
}

// The throw to predict, in RAM so the compiler cannot fold the prediction at build time (a host would write it).
volatile double g_throw[6] = {3.0, 0.1, 1.2, -6.0, 0.0, 2.0};  // position [m], velocity [m/s]

void exercise_landing() {
  pavise::ObjectState state;
  for (int i = 0; i < 3; ++i) {
    state.position[i] = g_throw[i];
    state.velocity[i] = g_throw[3 + i];
  }
  const pavise::LandingPrediction p = pavise::predict_landing(state);
  g_mailbox.landing_status = static_cast<std::uint8_t>(p.status);
  g_mailbox.landing_time = p.time;
  for (int i = 0; i < 3; ++i) g_mailbox.landing_point[i] = p.point[i];
}

// A throw of the paper's §IV protocol (the planner's own test data), in RAM like g_throw.
volatile double g_block_throw[6] = {7.93, -1.04, -3.15, -6.61, 0.87, 9.75};  // position [m], velocity [m/s]

// A better estimate of the same throw, `g_replan_after` [s] into the motion: its velocity changed by g_replan_dv
// [m/s] (a host would write both). The replan takes over from the moving arm after the default reaction latency.
volatile double g_replan_after = 0.25;
volatile double g_replan_dv[3] = {0.0, 0.3, 0.2};

// The planner (its setup state), the plan and the replan live in .bss, not on the stack (Plan ~6 KiB, Replan
// ~4 KiB); plan() itself needs ~10 KiB of stack.
pavise::Planner g_planner;
pavise::Plan g_plan;
pavise::Replan g_replan;

void exercise_planning() {
  pavise::ObjectState state;
  for (int i = 0; i < 3; ++i) {
    state.position[i] = g_block_throw[i];
    state.velocity[i] = g_block_throw[3 + i];
  }
  g_planner.plan(state, &g_plan);
  g_mailbox.plan_status = static_cast<std::uint8_t>(g_plan.status);
  g_mailbox.plan_waypoints = static_cast<std::uint32_t>(g_plan.trajectory.waypoints.size());
  g_mailbox.plan_execution_time = g_plan.execution_time;
  g_mailbox.plan_margin = g_plan.margin;
  if (!g_plan.has_plan) return;
  // The object g_replan_after later, on its parabola, with the corrected velocity.
  const double t = g_replan_after;
  pavise::ObjectState later;
  for (int i = 0; i < 3; ++i) {
    later.position[i] = state.position[i] + state.velocity[i] * t;
    later.velocity[i] = state.velocity[i] + g_replan_dv[i];
  }
  later.position[2] -= 0.5 * pavise::kGravity * t * t;
  later.velocity[2] -= pavise::kGravity * t;
  g_planner.replan(later, pavise::CurrentMotion{&g_plan.trajectory, nullptr, g_plan.arm}, t, pavise::ReplanOptions{},
                   &g_replan);
  g_mailbox.replan_status = static_cast<std::uint8_t>(g_replan.status);
  g_mailbox.replan_candidate = static_cast<std::uint32_t>(g_replan.candidate);
  g_mailbox.replan_execution_time = g_replan.execution_time;
}

}  // namespace

#if defined(PAVISE_FIRMWARE_PLANTED_HEAP)
extern "C" void pavise_planted_allocation();  // planted_heap.cpp: the check's self-test image only
#endif

// The firmware's own assertion handler replaces the runtime's weak default: record where, then park.
extern "C" [[noreturn]] void pavise_assert_failed(const char* expr, const char* file, int line) {
  g_mailbox.assert_expr = expr;
  g_mailbox.assert_file = file;
  g_mailbox.assert_line = line;
  for (;;) __asm volatile("bkpt #1");
}

// Start-up checks, before anything plans: the default table must belong to this build (schema, robot model,
// array sizes and bounds: validate_table) and its constant data in flash must be what the generator wrote (the
// CRC-32 of check_table_integrity, a loop bounded by the sizes validate_table caps). A failed check leaves the
// status in the mailbox and the planner unused.
pavise::Status startup_checks() {
  const pavise::Table& table = pavise::default_table();
  const pavise::Status shape = pavise::validate_table(table);
  if (shape != pavise::Status::kOk) return shape;
  return pavise::check_table_integrity(table);
}

int main() {
  const pavise::Status startup = startup_checks();
  g_mailbox.startup_status = static_cast<std::uint8_t>(startup);
  exercise_status_table();
  if (startup != pavise::Status::kOk) return 1;
  const pavise::Status setup = g_planner.setup(pavise::default_table());
  g_mailbox.startup_status = static_cast<std::uint8_t>(setup);
  if (setup != pavise::Status::kOk) return 1;
  exercise_landing();
  exercise_planning();
#if defined(PAVISE_FIRMWARE_PLANTED_HEAP)
  pavise_planted_allocation();
#endif
  g_mailbox.runs = g_mailbox.runs + 1u;
  return 0;
}
