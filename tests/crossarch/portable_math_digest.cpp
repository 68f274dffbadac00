// FNV-1a digests of pavise::pm's outputs (and, for contrast, of the C library's) over a fixed set of arguments, one
// line per function, for comparing targets by hand: host_tools/scripts/portable_math_crossarch.sh builds this for
// x86-64, aarch64 (run under qemu-aarch64) and a bare-metal Cortex-M7 image (run under qemu-system-arm,
// mps2-an500, printing over semihosting) and compares the lines. The arguments come from a splitmix64 stream turned
// into doubles with exact operations only, so every target evaluates the same arguments. Build with
// -ffp-contract=off, as the runtime is.
#include <pavise/portable_math.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>

namespace {

constexpr int kArguments = 200000;  // per function and per argument set
constexpr double kPi = 3.141592653589793;

struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
  }
  double unit() { return static_cast<double>(next() >> 11) * 0x1p-53; }  // [0, 1), exact
  double uniform(double a, double b) { return a + (b - a) * unit(); }
};

struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325u;
  void add(double v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) h = (h ^ c) * 0x100000001b3u;
  }
};

struct Line {
  const char* name;
  std::uint64_t pm;
  std::uint64_t libm;
};

constexpr int kLines = 6;

void compute(Line (&out)[kLines]) {
  Fnv s_pm, s_lib, c_pm, c_lib, sc_pm, sc_lib, a_pm, a_lib, as_pm, as_lib, ac_pm, ac_lib;
  Rng rng{20261213u};
  for (int i = 0; i < kArguments; ++i) {
    const double x = i % 10 == 9 ? rng.uniform(-1.0e5, 1.0e5) : rng.uniform(-4.0 * kPi, 4.0 * kPi);
    s_pm.add(pavise::pm::sin(x));
    c_pm.add(pavise::pm::cos(x));
    double sv = 0.0, cv = 0.0;
    pavise::pm::sincos(x, &sv, &cv);
    sc_pm.add(sv);
    sc_pm.add(cv);
    s_lib.add(std::sin(x));
    c_lib.add(std::cos(x));
    sc_lib.add(std::sin(x));
    sc_lib.add(std::cos(x));
  }
  for (int i = 0; i < kArguments; ++i) {
    // Magnitudes 2^-30 .. 2^30 each, random signs, plus unit-square points.
    const double my = i % 2 == 0 ? 1.0 : std::ldexp(1.0, static_cast<int>(rng.next() % 61) - 30);
    const double mx = i % 2 == 0 ? 1.0 : std::ldexp(1.0, static_cast<int>(rng.next() % 61) - 30);
    const double y = my * rng.uniform(-1.0, 1.0);
    const double x = mx * rng.uniform(-1.0, 1.0);
    a_pm.add(pavise::pm::atan2(y, x));
    a_lib.add(std::atan2(y, x));
  }
  for (int i = 0; i < kArguments; ++i) {
    // One rng call per statement: the order of evaluation of function arguments is unspecified.
    double v = rng.uniform(-1.0, 1.0);
    const double u = rng.unit();
    const int k = static_cast<int>(rng.next() % 60);
    if (i % 3 == 1) v = std::copysign(1.0 - std::ldexp(u, -(k % 53)), v);  // near +-1
    if (i % 3 == 2) v = std::ldexp(v, -k);                                 // near 0
    as_pm.add(pavise::pm::asin(v));
    as_lib.add(std::asin(v));
    ac_pm.add(pavise::pm::acos(v));
    ac_lib.add(std::acos(v));
  }
  out[0] = {"sin", s_pm.h, s_lib.h};
  out[1] = {"cos", c_pm.h, c_lib.h};
  out[2] = {"sincos", sc_pm.h, sc_lib.h};
  out[3] = {"atan2", a_pm.h, a_lib.h};
  out[4] = {"asin", as_pm.h, as_lib.h};
  out[5] = {"acos", ac_pm.h, ac_lib.h};
}

// "name pm=<16 hex> libm=<16 hex>\n" into buf (at least 64 bytes).
void format(const Line& l, char* buf) {
  char* p = buf;
  for (const char* n = l.name; *n != '\0'; ++n) *p++ = *n;
  auto hex = [&p](const char* label, std::uint64_t v) {
    for (const char* c = label; *c != '\0'; ++c) *p++ = *c;
    for (int k = 15; k >= 0; --k) *p++ = "0123456789abcdef"[(v >> (4 * k)) & 0xfu];
  };
  hex(" pm=", l.pm);
  hex(" libm=", l.libm);
  *p++ = '\n';
  *p = '\0';
}

}  // namespace

#if defined(PAVISE_PM_DIGEST_SEMIHOSTING)
// Bare-metal: ARM semihosting (BKPT 0xAB on M-profile; r0 = operation, r1 = parameter).
namespace {
int semihost(int op, const void* arg) {
  register int r0 __asm("r0") = op;
  register const void* r1 __asm("r1") = arg;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
}  // namespace
int main() {
  Line lines[kLines];
  compute(lines);
  char buf[64];
  for (const Line& l : lines) {
    format(l, buf);
    semihost(0x04, buf);  // SYS_WRITE0
  }
  semihost(0x18, reinterpret_cast<const void*>(0x20026));  // SYS_EXIT, ADP_Stopped_ApplicationExit
  return 0;
}
#else
#include <cstdio>
int main() {
  Line lines[kLines];
  compute(lines);
  char buf[64];
  for (const Line& l : lines) {
    format(l, buf);
    std::fputs(buf, stdout);
  }
  return 0;
}
#endif
