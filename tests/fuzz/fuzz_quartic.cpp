// solve_quartic, solve_cubic and solve_quadratic. The first byte picks the coefficients: products of chosen real
// roots and complex pairs (magnitudes log-uniform, scaled), or raw doubles for the edges (NaN, Inf, subnormals,
// huge values). Checks the contract of quartic.hpp: NaN/Inf -> invalid_input and no roots; otherwise at most
// `degree` roots, finite, ascending, each with a small backward error; and the chosen roots of a well-separated
// product are found.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <pavise/quartic.hpp>

#include "fuzz_input.hpp"

namespace {

using pavise::Status;
using pavise_fuzz::require;

//! Backward error bound: |p(x)| <= kBackward * eps * sum |a_k| |x|^k for every reported root, the solver's
//! documented bound next to ill-conditioned clusters (docs/landing.md; 64 eps elsewhere).
constexpr double kBackward = 4096.0;
constexpr double kEps = 2.220446049250313e-16;

// p(x) by Horner, and sum |a_k| |x|^k (the scale of its rounding error), in long double: x86-64's 80-bit format
// (the fuzzers are host-only) has the exponent range for subnormal coefficients and huge roots, where double
// arithmetic would underflow or overflow. a[k] multiplies x^k, k < n.
void evaluate(const double* a, int n, long double x, long double* value, long double* scale) {
  long double v = 0.0L, m = 0.0L;
  for (int k = n - 1; k >= 0; --k) {  // bounded: n <= 5
    v = v * x + a[k];
    m = m * std::fabs(x) + std::fabs(static_cast<long double>(a[k]));
  }
  *value = v;
  *scale = m;
}

// A reported root is right if its backward error is small, or if p changes sign within a relative 1e-9 of it on
// one side (a root that is correctly rounded but whose neighbourhood p cannot resolve, e.g. a subnormal root or one
// that underflows to 0; one side, because a neighbouring root may lie in the other half).
bool root_ok(const double* a, int n, double x) {
  long double v, m;
  evaluate(a, n, x, &v, &m);
  if (std::fabs(v) <= kBackward * kEps * m) return true;
  // At least one unit of the smallest subnormal: a subnormal root has that absolute precision only.
  const long double d = std::fmax(1e-9L * std::fabs(static_cast<long double>(x)), 4.9406564584124654e-324L);
  long double vl, vh, ml, mh;
  evaluate(a, n, x - d, &vl, &ml);
  evaluate(a, n, x + d, &vh, &mh);
  const auto change = [](long double p, long double q) { return (p <= 0.0L && q >= 0.0L) || (p >= 0.0L && q <= 0.0L); };
  return change(vl, v) || change(v, vh);
}

void check(const pavise::PolynomialRoots& r, const double* a, int n) {  // a[k] multiplies x^k, k < n
  bool finite = true;
  for (int k = 0; k < n; ++k) finite = finite && std::isfinite(a[k]);
  if (!finite) {
    require(r.status == Status::kInvalidInput && r.roots.empty());
    return;
  }
  require(r.status == Status::kOk);
  require(static_cast<int>(r.roots.size()) + r.unrepresentable <= (r.degree < 0 ? 0 : r.degree));
  for (std::size_t i = 0; i < r.roots.size(); ++i) {
    require(std::isfinite(r.roots[i]));
    if (i > 0) require(r.roots[i - 1] <= r.roots[i]);
    require(root_ok(a, n, r.roots[i]));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pavise_fuzz::Reader in(data, size);
  const std::uint8_t mode = in.byte();
  double a[5];  // a[k] multiplies x^k
  double z[4] = {0, 0, 0, 0};
  bool chosen = false;
  if ((mode & 1u) == 0) {
    // Four real roots, or two real roots and a complex pair, magnitudes log-uniform over 1e-3..1e3, times a scale.
    for (double& v : z) v = (in.byte() & 1u ? -1.0 : 1.0) * std::pow(10.0, in.uniform(-3.0, 3.0));
    const double scale = std::pow(10.0, in.uniform(-100.0, 100.0));
    if ((mode & 2u) == 0) {
      const double e1 = z[0] + z[1] + z[2] + z[3];
      const double e2 = z[0] * z[1] + z[0] * z[2] + z[0] * z[3] + z[1] * z[2] + z[1] * z[3] + z[2] * z[3];
      const double e3 = z[0] * z[1] * z[2] + z[0] * z[1] * z[3] + z[0] * z[2] * z[3] + z[1] * z[2] * z[3];
      const double e4 = z[0] * z[1] * z[2] * z[3];
      const double c[5] = {e4, -e3, e2, -e1, 1.0};
      for (int k = 0; k < 5; ++k) a[k] = scale * c[k];
      chosen = true;
    } else {
      const double re = z[0], im = std::fabs(z[1]);
      const double q0 = re * re + im * im, q1 = -2.0 * re, s1 = -(z[2] + z[3]), s0 = z[2] * z[3];
      const double c[5] = {q0 * s0, q0 * s1 + q1 * s0, q0 + q1 * s1 + s0, q1 + s1, 1.0};
      for (int k = 0; k < 5; ++k) a[k] = scale * c[k];
    }
  } else {
    for (double& v : a) v = in.raw();
  }
  const pavise::PolynomialRoots r4 = pavise::solve_quartic(a[4], a[3], a[2], a[1], a[0]);
  check(r4, a, 5);
  check(pavise::solve_cubic(a[3], a[2], a[1], a[0]), a, 4);
  check(pavise::solve_quadratic(a[2], a[1], a[0]), a, 3);
  if (chosen) {
    // Well-separated chosen roots (relative gap > 1e-2 to every other one) are found to 1e-6 relative.
    for (int i = 0; i < 4; ++i) {
      bool separated = std::isfinite(a[0]) && std::isfinite(a[4]) && a[4] != 0.0 && std::fabs(a[0]) > 1e-300 &&
                       std::fabs(a[0]) < 1e300;
      for (int j = 0; j < 4; ++j) {
        if (j != i && std::fabs(z[j] - z[i]) <= 1e-2 * std::fmax(std::fabs(z[i]), std::fabs(z[j]))) separated = false;
      }
      if (!separated) continue;
      bool found = false;
      for (std::size_t k = 0; k < r4.roots.size(); ++k) {
        found = found || std::fabs(r4.roots[k] - z[i]) <= 1e-6 * std::fabs(z[i]);
      }
      require(found);
    }
  }
  return 0;
}
