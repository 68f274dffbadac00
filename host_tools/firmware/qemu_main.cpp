// The emulated test image (QEMU mps2-an500, Cortex-M7; linked with qemu_an500.ld): runs the batch (batch.hpp)
// through the same runtime library as the product image and prints over semihosting
//   - one "count <op> <index> <ticks> <work>" line per measured call (SysTick ticks; with -icount the virtual clock
//     counts instructions, so ticks are instructions times 40 / 2^shift: QEMU clocks SysTick from the board's
//     25 MHz SYSCLK),
//   - a calibration line (an empty interval and a loop of known length),
//   - one "stack <section> ..." line per section: the high-water mark of the whole call chain (stack painted before
//     the section, scanned after it) against the reserve,
//   - the digest of every output bit (the same lines as the x86-64 reference program),
// then stops the emulator with exit status 0 (or 1 on a fault, a failed assertion, a start-up check that fails, a
// NaN, or a clock overrun). run_qemu_batch.py compares and evaluates all of it.
//
// Arguments (semihosting command line, `-semihosting-config arg=...`): --perturb (flip the first recorded bit: the
// comparison's self-test), --dump=SECTION (print every recorded value of that section), --only=SECTION (run only
// that section), --stack-self-test (burn more stack than the reserve once: the stack check's self-test).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <pavise/planner.hpp>
#include <pavise/status.hpp>
#include <pavise/table.hpp>
#include <pavise/tables.hpp>

#include "batch.hpp"

extern "C" {
// Provided by qemu_an500.ld / pavise_sections.ld.
extern std::uint32_t _sstack_guard;
extern std::uint32_t _sstack;
extern std::uint32_t _estack;
}

namespace {

// ---- semihosting (ARM semihosting: BKPT 0xAB on M-profile, operation in r0, parameter block in r1) ----------

constexpr int kSysWrite0 = 0x04;
constexpr int kSysGetCmdline = 0x15;
constexpr int kSysExit = 0x18;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;  // QEMU exits with status 0
constexpr std::uint32_t kAdpStoppedRunTimeError = 0x20023;     // QEMU exits with status 1

int semihost(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

constexpr std::size_t kMaxLine = 128;

void print(const char* line) {
  char buf[kMaxLine + 2];
  std::size_t n = 0;
  while (n < kMaxLine && line[n] != '\0') {  // bounded: kMaxLine
    buf[n] = line[n];
    ++n;
  }
  buf[n++] = '\n';
  buf[n] = '\0';
  semihost(kSysWrite0, buf);
}

[[noreturn]] void stop(bool ok) {
  const std::uint32_t reason = ok ? kAdpStoppedApplicationExit : kAdpStoppedRunTimeError;
  semihost(kSysExit, reinterpret_cast<const void*>(reason));
  for (;;) __asm volatile("wfi");
}

// ---- clocks ----------------------------------------------------------------------------------------------------

volatile std::uint32_t& reg(std::uintptr_t a) { return *reinterpret_cast<volatile std::uint32_t*>(a); }
constexpr std::uintptr_t kSystCsr = 0xE000E010, kSystRvr = 0xE000E014, kSystCvr = 0xE000E018;
// CMSDK APB dual timer, timer 1 (the MPS2 FPGA images map it at 0x40002000).
constexpr std::uintptr_t kTimer1Load = 0x40002000, kTimer1Value = 0x40002004, kTimer1Control = 0x40002008;

constexpr std::uint32_t kSysTickMask = 0xFFFFFFu;  // 24-bit down-counter

// SysTick is the clock that is reported (but for the start-up CRC: sample()). It wraps every 2^24 ticks (10.5 M
// instructions at -icount shift=6), so a 32-bit down-counter on the same 25 MHz clock (dual timer 1, free running)
// measures every interval too: if the two disagree, a call outgrew the SysTick period and its count would be wrong
// (counted in g_overruns).
struct Clock {
  std::uint32_t systick_last = 0, dual_last = 0;
  std::uint64_t systick = 0, dual = 0;  // extended counts [ticks]
  std::uint64_t dual_prev = 0;          // dual at the read before the last one
};
Clock g_clock;
std::uint32_t g_overruns = 0;

void clock_start() {
  reg(kSystRvr) = kSysTickMask;
  reg(kSystCvr) = 0u;
  reg(kSystCsr) = 0x5u;  // enable, processor clock, no interrupt
  reg(kTimer1Load) = 0xFFFFFFFFu;
  reg(kTimer1Control) = 0x82u;  // enable, free running, no interrupt, prescale 1, 32-bit
  g_clock.systick_last = reg(kSystCvr);
  g_clock.dual_last = reg(kTimer1Value);
}

std::uint64_t now() {
  const std::uint32_t s = reg(kSystCvr);
  const std::uint32_t d = reg(kTimer1Value);
  g_clock.dual_prev = g_clock.dual;
  g_clock.systick += (g_clock.systick_last - s) & kSysTickMask;
  g_clock.dual += static_cast<std::uint32_t>(g_clock.dual_last - d);
  g_clock.systick_last = s;
  g_clock.dual_last = d;
  return g_clock.systick;
}

// ---- stack painting --------------------------------------------------------------------------------------------

constexpr std::uint32_t kPaint = 0xC5A3F00Du;
//! Bytes left unpainted just below the painter's own stack pointer (its frame and the caller's spill area).
constexpr std::uintptr_t kPaintMargin = 64;

std::uintptr_t address(const std::uint32_t* p) { return reinterpret_cast<std::uintptr_t>(p); }
std::uintptr_t top() { return address(&_estack); }
std::uintptr_t reserve() { return address(&_estack) - address(&_sstack); }
std::uintptr_t guard() { return address(&_sstack) - address(&_sstack_guard); }

std::uintptr_t stack_pointer() {  // [address]
  std::uintptr_t sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

std::uintptr_t g_section_sp = 0;  // stack pointer where the current section's calls start

__attribute__((noinline)) void paint_stack() {
  const std::uintptr_t limit = stack_pointer() - kPaintMargin;
  for (std::uint32_t* p = &_sstack_guard; address(p) < limit; ++p) *p = kPaint;  // bounded: guard + reserve
}

// Lowest word below the top that is no longer paint: the deepest the stack reached since paint_stack.
std::uintptr_t lowest_touched() {
  const std::uint32_t* p = &_sstack_guard;
  while (p < &_estack && *p == kPaint) ++p;  // bounded: guard + reserve
  return reinterpret_cast<std::uintptr_t>(p);
}

void section_begin(const char*) {
  paint_stack();
  g_section_sp = stack_pointer();
}

void section_end(const char* name) {
  const std::uintptr_t low = lowest_touched();
  const std::uintptr_t depth = top() - low;
  pavise_fw::Line t;
  t.text("stack ")
      .text(name)
      .text(" high_water=")
      .dec(depth)
      .text(" call_site=")
      .dec(top() - g_section_sp)
      .text(" reserve=")
      .dec(reserve());
  t.text(" guard=").dec(guard());
  if (low <= address(&_sstack_guard)) t.text(" GUARD_OVERRUN");
  print(t.c_str());
}

// ---- measurement -----------------------------------------------------------------------------------------------

void sample(pavise_fw::Op op, std::uint32_t index, std::uint64_t ticks, std::uint32_t work) {
  // measure_end has just read the clock, measure_start read it before the call: the dual timer's count of the same
  // interval must agree with SysTick's (both count the 25 MHz clock; their reads are one instruction apart).
  const std::uint64_t dual = g_clock.dual - g_clock.dual_prev;
  if (op == pavise_fw::Op::kTableIntegrity || dual >= kSysTickMask) {
    // The start-up CRC reads the whole table (~1.6 MB): by design longer than SysTick's period, and so can a replan
    // on a two-arm table (a motion check near the resting arm: up to ~26 M instructions in the batch). Their count
    // is the dual timer's, the same 25 MHz clock in 32 bits (2.7 G instructions at shift 6).
    ticks = dual;
  }
  const std::uint64_t diff = dual > ticks ? dual - ticks : ticks - dual;
  if (diff > 4u) {
    ++g_overruns;
    pavise_fw::Line o;  // which call: its SysTick count is wrong, the dual timer's is not
    o.text("clock_overrun ").text(pavise_fw::op_name(op)).text(" ").dec(index).text(" systick=").dec(ticks);
    o.text(" dual=").dec(dual);
    print(o.c_str());
  }
  pavise_fw::Line t;
  t.text("count ").text(pavise_fw::op_name(op)).text(" ").dec(index).text(" ").dec(ticks).text(" ").dec(work);
  print(t.c_str());
}

// A loop of known length: 1 + 2 * kCalibrationLoops instructions (movw, then subs + bne per pass).
constexpr std::uint32_t kCalibrationLoops = 10000;
__attribute__((noinline)) void known_loop() {
  __asm volatile(
      "movw r3, #10000\n"
      "1: subs r3, r3, #1\n"
      "bne 1b\n" ::
          : "r3", "cc");
}

// The ratio of ticks to instructions (40 / 2^shift): the loop, between two clock reads.
void calibrate() {
  const std::uint64_t t0 = now();
  known_loop();
  const std::uint64_t loop = now() - t0;
  pavise_fw::Line t;
  t.text("calibration loop_ticks=").dec(loop).text(" loop_instructions=").dec(1u + 2u * kCalibrationLoops);
  print(t.c_str());
}

// --stack-self-test: one frame larger than the reserve, touched at its far end.
__attribute__((noinline)) void burn_stack() {
  volatile std::uint8_t block[24 * 1024 + 512];
  block[0] = 1;
  block[sizeof block - 1] = 1;
}

bool g_perturb = false, g_stack_self_test = false;
char g_dump[32] = {}, g_only[32] = {};

// Copies the value of a "--key=value" word (len characters at w, the key prefix skip characters long) into out.
void copy_value(const char* w, std::size_t len, std::size_t skip, char (&out)[32]) {
  for (std::size_t k = 0; k + skip < len && k + 1 < sizeof out; ++k) out[k] = w[skip + k];  // bounded: sizeof out
}

void read_arguments() {
  static char cmdline[160];
  struct {
    char* buffer;
    int length;
  } block{cmdline, static_cast<int>(sizeof cmdline)};
  if (semihost(kSysGetCmdline, &block) != 0) return;
  // Space-separated words; the first is the program name QEMU passes.
  std::size_t i = 0;
  while (i < sizeof cmdline && cmdline[i] != '\0') {  // bounded: sizeof cmdline
    while (i < sizeof cmdline && cmdline[i] == ' ') ++i;
    const std::size_t start = i;
    while (i < sizeof cmdline && cmdline[i] != ' ' && cmdline[i] != '\0') ++i;
    const char* w = cmdline + start;
    const std::size_t len = i - start;
    if (len == 9 && std::strncmp(w, "--perturb", 9) == 0) g_perturb = true;
    if (len == 17 && std::strncmp(w, "--stack-self-test", 17) == 0) g_stack_self_test = true;
    if (len > 7 && std::strncmp(w, "--dump=", 7) == 0) copy_value(w, len, 7, g_dump);
    if (len > 7 && std::strncmp(w, "--only=", 7) == 0) copy_value(w, len, 7, g_only);
  }
}

// Start-up checks, before anything plans: the default table must belong to this build (validate_table) and its
// constant data must be what the generator wrote (check_table_integrity: the CRC-32 the generator stored). Both
// calls are counted again, through the batch's clock, in its "validate" section.
bool startup_checks() {
  const pavise::Table& table = pavise::default_table();
  const pavise::Status st = pavise::validate_table(table);
  pavise_fw::Line t;
  t.text("startup validate_table(").text(table.name).text(")=").text(pavise::status_name(st));
  print(t.c_str());
  std::uint32_t crc = 0;
  const pavise::Status integrity = st == pavise::Status::kOk ? pavise::check_table_integrity(table, &crc) : st;
  pavise_fw::Line c;
  c.text("startup check_table_integrity(").text(table.name).text(")=").text(pavise::status_name(integrity));
  c.text(" crc=0x").hex(crc, 8).text(" stored=0x").hex(table.data_crc32, 8);
  print(c.c_str());
  // The work bound's parameters, for the counted worst case (run_qemu_batch.py): the batch plans with both arms on
  // a table that serves them, so up to kMaxArmCandidates candidates.
  pavise_fw::Line b;
  const std::size_t candidates =
      pavise::table_serves_both_arms(pavise::default_table()) ? pavise::kMaxArmCandidates : pavise::kMaxCandidates;
  b.text("bounds candidates=").dec(candidates).text(" max_chain=").dec(pavise::default_table().max_chain);
  print(b.c_str());
  return st == pavise::Status::kOk && integrity == pavise::Status::kOk;
}

}  // namespace

extern "C" [[noreturn]] void pavise_assert_failed(const char* expr, const char* file, int line) {
  pavise_fw::Line t;
  t.text("ASSERT ").text(expr).text(" at ").text(file).text(":").dec(static_cast<std::uint64_t>(line));
  print(t.c_str());
  stop(false);
}

// Faults and unexpected interrupts (replaces startup.cpp's weak handler): report and stop the emulator.
extern "C" void Default_Handler() {
  pavise_fw::Line t;
  std::uint32_t ipsr;
  __asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  t.text("FAULT ipsr=0x").hex(ipsr, 8).text(" cfsr=0x").hex(reg(0xE000ED28), 8);
  t.text(" hfsr=0x").hex(reg(0xE000ED2C), 8).text(" mmfar=0x").hex(reg(0xE000ED34), 8);
  t.text(" bfar=0x").hex(reg(0xE000ED38), 8);
  print(t.c_str());
  stop(false);
}

int main() {
  clock_start();
  read_arguments();
  print("pavise firmware batch (qemu mps2-an500, Cortex-M7)");
  if (!startup_checks()) stop(false);
  calibrate();
  if (g_stack_self_test) {
    section_begin("self_test");
    burn_stack();
    section_end("self_test");
  }
  for (std::size_t i = 0; i < pavise_fw::kBatch.throw_count; ++i) {  // bounded: batch size
    pavise_fw::Line t;  // what each throw is, for the per-kind breakdown of the counts
    t.text("item ").dec(i).text(" ").dec(static_cast<std::uint64_t>(pavise_fw::kBatch.throws[i].kind)).text(" ");
    t.dec(pavise_fw::kBatch.throws[i].options);
    print(t.c_str());
  }
  pavise_fw::Meter meter;
  meter.now = now;
  meter.sample = sample;
  meter.section_begin = section_begin;
  meter.section_end = section_end;
  pavise_fw::RunOptions options;
  options.dump = g_dump[0] != '\0' ? g_dump : nullptr;
  options.only = g_only[0] != '\0' ? g_only : nullptr;
  options.perturb = g_perturb;
  pavise_fw::SectionDigest d[pavise_fw::kSections];
  const std::size_t n = pavise_fw::run_batch(pavise_fw::kBatch, meter, print, options, d);
  pavise_fw::print_digest(d, n, print);
  std::uint64_t nans = 0;
  for (std::size_t i = 0; i < n; ++i) nans += d[i].nans;
  pavise_fw::Line t;
  t.text("done nans=").dec(nans).text(" clock_overruns=").dec(g_overruns);
  print(t.c_str());
  stop(nans == 0 && g_overruns == 0);
}
