// Quartic solver: polynomials built from chosen roots (the independent reference), checked for forward error after
// best matching, backward error, missed / invented real roots, exact invariance under power-of-two scaling, and
// finite output for every finite input. Sizes: --cases=N (per suite), --seed=S. A failing polynomial does not end
// its suite (up to kMaxReportedFailures failed assertions are shown).
//
// Tolerances (justified in docs/landing.md, "Accuracy"):
// - Coefficients built from the chosen roots in double are themselves rounded: coefficient k carries an absolute
//   error up to ~4 eps * A_k, where A(x) = prod (x + |r_i|) (the polynomial of the root moduli). To first order a
//   simple root then moves by eps * A(|r|) / |p'(r)|, so the forward tolerance is
//       |z - r| / |r| <= 1e-13 + 32 * kappa * eps,   kappa = A(|r|) / (|r| |p'(r)|).
//   A root of a cluster of m (roots within 1e-3 relative) moves by about rho = (eps A(|r|) / |q(r)|)^(1/m) instead,
//   q = p / (x - r)^m (anchors.md: an m-fold root's attainable error is ~eps^(1/m)); the tolerance is the smaller
//   of the two estimates (margins 32 and 64). Except inside the merge radius: the solver reports a close pair as a
//   double root at its midpoint when |p| there is below kDoubleRootBackwardTolerance = 16 eps sum|a_k||x|^k. With
//   the coefficients' own rounding (<= 4 eps A) that happens while |q| h^2 <= 20 eps A, i.e. for a half-separation
//   h <= sqrt(20) rho, and costs an error h, which the first-order term (32 kappa eps ~ 16 rho^2 / h) undercuts
//   near that boundary. So a cluster with spread <= 16 rho (> 2 sqrt(20) rho) gets the cluster bound 64 rho alone;
//   the same holds for triple and quadruple clusters, whose roots are reported at p's critical points inside them.
//   "Well-conditioned" means kappa <= 1e2; there the bar is 1e-12.
// - Backward error |p(z)| / sum |a_k| |z|^k (evaluated in long double) <= 64 eps for every reported root.
// - Real roots are never missed: the count of reported roots equals the number of chosen real roots with
//   multiplicity, for every category whose complex pairs have |Im z| >= 1e-6 |z|. Pairs closer to the real axis
//   than that are within the coefficients' rounding of a double real root; there the solver may report the pair
//   as a double root (both copies next to Re z) or drop it, never one copy.
#include <pavise/quartic.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// A failing polynomial does not end its suite (the big runs should show every failure, not only the first), but
// after kMaxReportedFailures failed assertions the suite stops.
constexpr int kMaxReportedFailures = 30;
bool pavise_quartic_test_stop() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count() >= kMaxReportedFailures;
}

struct Chosen {
  std::vector<double> real;                      // real roots with multiplicity
  std::vector<std::pair<double, double>> pairs;  // complex pairs re +- i im (im > 0)
  double lead = 1.0;
};

using Poly = std::array<double, 5>;  // ascending

void multiply(std::vector<double>& c, const std::vector<double>& f) {
  std::vector<double> r(c.size() + f.size() - 1, 0.0);
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = 0; j < f.size(); ++j) r[i + j] += c[i] * f[j];
  c = r;
}

// Coefficients (ascending, padded to degree 4) of lead * prod (x - r) * prod (x^2 - 2 re x + re^2 + im^2).
Poly build(const Chosen& ch, bool moduli = false) {
  std::vector<double> c{moduli ? std::fabs(ch.lead) : ch.lead};
  for (double r : ch.real) multiply(c, {moduli ? std::fabs(r) : -r, 1.0});
  for (auto [re, im] : ch.pairs) {
    const double m2 = re * re + im * im;
    multiply(c, {m2, moduli ? 2.0 * std::fabs(re) : -2.0 * re, 1.0});
  }
  Poly p{};
  for (std::size_t i = 0; i < c.size() && i < 5; ++i) p[i] = c[i];
  return p;
}

int degree_of(const Chosen& ch) { return static_cast<int>(ch.real.size() + 2 * ch.pairs.size()); }

long double eval_ld(const Poly& p, int n, long double x) {
  long double s = p[n];
  for (int k = n - 1; k >= 0; --k) s = s * x + p[k];
  return s;
}
long double abs_sum_ld(const Poly& p, int n, long double x) {
  long double s = std::fabs(static_cast<long double>(p[n]));
  const long double ax = std::fabs(x);
  for (int k = n - 1; k >= 0; --k) s = s * ax + std::fabs(static_cast<long double>(p[k]));
  return s;
}

// Tolerance on the relative forward error of the chosen real root at index i (see the header comment).
double forward_tolerance(const Chosen& ch, std::size_t i) {
  const double r = ch.real[i];
  const Poly mod = build(ch, true);
  const double A = static_cast<double>(abs_sum_ld(mod, degree_of(ch), std::fabs(r)));  // A(|r|)
  double dp = std::fabs(ch.lead);  // |p'(r)| = |lead| prod_{j != i} |r - r_j|
  double q = std::fabs(ch.lead);   // |q(r)| without the cluster
  int m = 1;
  double spread = 0.0;  // largest distance from r to another member of its cluster
  for (std::size_t j = 0; j < ch.real.size(); ++j) {
    if (j == i) continue;
    const double dist = std::fabs(r - ch.real[j]);
    dp *= dist;
    if (dist <= 1e-3 * std::fabs(r)) {
      ++m;
      spread = std::max(spread, dist);
    } else {
      q *= dist;
    }
  }
  for (auto [re, im] : ch.pairs) {
    const double d2 = (r - re) * (r - re) + im * im;
    dp *= d2;
    q *= d2;
  }
  const double ar = std::fabs(r) > 0 ? std::fabs(r) : 1.0;
  double tol = (dp > 0) ? 32.0 * kEps * A / (ar * dp) : std::numeric_limits<double>::infinity();
  if (m > 1) {
    const double rho = std::pow(kEps * A / q, 1.0 / m);  // the cluster's perturbation radius
    const double cluster_tol = 64.0 * rho / ar;
    // A cluster whose spread is within its merge radius (16 rho, see the header) may be reported merged: the
    // first-order estimate does not hold there, the cluster bound does.
    tol = spread <= 16.0 * rho ? cluster_tol : std::min(tol, cluster_tol);
  }
  return 1e-13 + tol;
}

double condition(const Chosen& ch, std::size_t i) {
  const double r = ch.real[i];
  const Poly mod = build(ch, true);
  const double A = static_cast<double>(abs_sum_ld(mod, degree_of(ch), std::fabs(r)));
  double dp = std::fabs(ch.lead);
  for (std::size_t j = 0; j < ch.real.size(); ++j)
    if (j != i) dp *= std::fabs(r - ch.real[j]);
  for (auto [re, im] : ch.pairs) dp *= (r - re) * (r - re) + im * im;
  return A / (std::fabs(r) * dp);
}

pavise::PolynomialRoots solve_poly(const Poly& p) {
  pavise::PolynomialRoots out;
  {
    pavise_test::NoHeapScope no_heap;
    out = pavise::solve_quartic(p[4], p[3], p[2], p[1], p[0]);
  }
  return out;
}

struct Stats {
  double max_forward_well = 0.0;   // kappa <= 1e2
  double max_forward_ratio = 0.0;  // error / tolerance, all roots
  double max_backward = 0.0;       // in units of eps
  std::size_t polys = 0;
  void print(const char* name) const {
    std::printf(
        "[%s] %zu polynomials: max forward rel. error (kappa<=1e2) %.3g, max error/tolerance %.3g, "
        "max backward error %.3g eps\n",
        name, polys, max_forward_well, max_forward_ratio, max_backward);
  }
};

std::string describe(const Chosen& ch, const Poly& p, const std::vector<double>& got) {
  char buf[512];
  std::string s = "coefficients a4..a0:";
  for (int k = 4; k >= 0; --k) {
    std::snprintf(buf, sizeof buf, " %.17g", p[k]);
    s += buf;
  }
  s += "; chosen real:";
  for (double r : ch.real) s += " " + std::to_string(r);
  s += "; pairs:";
  for (auto [re, im] : ch.pairs) {
    std::snprintf(buf, sizeof buf, " %.6g+-%.3gi", re, im);
    s += buf;
  }
  s += "; got:";
  for (double z : got) {
    std::snprintf(buf, sizeof buf, " %.17g", z);
    s += buf;
  }
  return s;
}

// Full check of one polynomial against its chosen roots. `ambiguous_pairs`: pairs may appear as double roots.
void check(const Chosen& ch, Stats& st, bool ambiguous_pairs = false) {
  const Poly p = build(ch);
  const int n = degree_of(ch);
  const pavise::PolynomialRoots res = solve_poly(p);
  ++st.polys;
  ASSERT_EQ(res.status, pavise::Status::kOk);
  ASSERT_EQ(res.degree, n);
  std::vector<double> got(res.roots.begin(), res.roots.end());
  for (double z : got) ASSERT_TRUE(std::isfinite(z));
  ASSERT_TRUE(std::is_sorted(got.begin(), got.end()));
  std::vector<double> want = ch.real;
  std::sort(want.begin(), want.end());
  // Ill-conditioned clusters. The rounding of the coefficients moves an m-fold cluster by about
  // rho = 32 (eps A(|z|) / |q(z)|)^(1/m) (q: the factors outside the cluster, cluster = chosen roots within
  // 5 % of z). A pair with Im z <= rho is within rounding of real roots: in its region the solver may report
  // any number of roots of the right parity (at most the cluster size), with a backward error up to 4096 eps.
  std::vector<std::pair<double, double>> regions;  // [lo, hi] on the real line
  for (std::size_t k = 0; k < ch.pairs.size(); ++k) {
    const auto [re, im] = ch.pairs[k];
    const double mod = std::hypot(re, im);
    const double D = 0.05 * mod;
    int m = 0;
    double q = std::fabs(ch.lead);
    for (double r : ch.real) {
      const double dist = std::hypot(re - r, im);
      if (dist <= D)
        ++m;
      else
        q *= dist;
    }
    for (const auto& pr : ch.pairs) {
      const double d1 = std::hypot(re - pr.first, im - pr.second), d2 = std::hypot(re - pr.first, im + pr.second);
      if (d1 <= D)
        ++m;
      else
        q *= d1;
      if (d2 <= D)
        ++m;
      else
        q *= d2;
    }
    const double A = static_cast<double>(abs_sum_ld(build(ch, true), n, mod));
    const double rho = 32.0 * std::pow(kEps * A / q, 1.0 / m);
    if (!(ambiguous_pairs || im <= rho)) continue;
    const double radius = std::max(2.0 * (rho + im), m > 2 ? D : 0.0);
    regions.push_back({re - radius, re + radius});
  }
  // Real clusters of three or more whose spread is below their perturbation radius: the rounded polynomial may
  // have one real root and a complex pair there (the eps^(1/3) splitting of a triple root).
  for (std::size_t i = 0; i < ch.real.size(); ++i) {
    const double r = ch.real[i];
    int m = 0;
    double q = std::fabs(ch.lead), spread = 0;
    for (double x : ch.real) {
      if (std::fabs(x - r) <= 1e-3 * std::fabs(r)) {
        ++m;
        spread = std::max(spread, std::fabs(x - r));
      } else {
        q *= std::fabs(x - r);
      }
    }
    for (auto [re, im] : ch.pairs) q *= (r - re) * (r - re) + im * im;
    if (m < 3) continue;
    const double rho =
        32.0 * std::pow(kEps * static_cast<double>(abs_sum_ld(build(ch, true), n, std::fabs(r))) / q, 1.0 / m);
    if (spread <= rho) regions.push_back({r - 2 * rho, r + 2 * rho});
  }
  for (double z : got) {  // backward error of every reported root
    bool ill = false;
    for (auto [lo, hi] : regions) ill = ill || (z >= lo && z <= hi);
    // Next to an ill-conditioned chosen root (kappa > 1e6: clusters, multiple roots) Newton stalls earlier.
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < ch.real.size(); ++i)
      if (std::fabs(ch.real[i] - z) < std::fabs(ch.real[nearest] - z)) nearest = i;
    if (!ch.real.empty() && !(condition(ch, nearest) <= 1e6)) ill = true;
    const long double s = abs_sum_ld(p, n, z);
    const double be = s > 0 ? static_cast<double>(std::fabs(eval_ld(p, n, z)) / s) : 0.0;
    if (!ill) st.max_backward = std::max(st.max_backward, be / kEps);
    EXPECT_LE(be, (ill ? 4096 : 64) * kEps) << "root " << z << "; " << describe(ch, p, got);
  }
  if (!regions.empty()) {
    auto in_region = [&](double x) {
      for (auto [lo, hi] : regions)
        if (x >= lo && x <= hi) return true;
      return false;
    };
    int chosen_in = 0, got_in = 0;
    for (double r : want) chosen_in += in_region(r) ? 1 : 0;
    for (const auto& pr : ch.pairs) chosen_in += in_region(pr.first) ? 2 : 0;
    for (double z : got) got_in += in_region(z) ? 1 : 0;
    EXPECT_EQ(got_in % 2, chosen_in % 2) << "parity of the roots in an ill-conditioned cluster; "
                                         << describe(ch, p, got);
    EXPECT_LE(got_in, chosen_in);
    want.erase(std::remove_if(want.begin(), want.end(), in_region), want.end());
    got.erase(std::remove_if(got.begin(), got.end(), in_region), got.end());
  }
  ASSERT_EQ(got.size(), want.size()) << "missed or invented real roots: " << describe(ch, p, got);
  // Sorted order is the best matching for two sets of reals (minimises the largest distance).
  // Conditioning is a property of the whole polynomial: evaluate it on all chosen roots (sorted), not only on
  // those left after removing the ambiguous regions.
  Chosen sorted = ch;
  std::sort(sorted.real.begin(), sorted.real.end());
  for (std::size_t k = 0; k < want.size(); ++k) {
    const double r = want[k];
    const std::size_t i =
        static_cast<std::size_t>(std::lower_bound(sorted.real.begin(), sorted.real.end(), r) - sorted.real.begin());
    const std::size_t gi = k;
    const double err = r != 0 ? std::fabs(got[gi] - r) / std::fabs(r) : std::fabs(got[gi]);
    const double tol = forward_tolerance(sorted, i);
    st.max_forward_ratio = std::max(st.max_forward_ratio, err / tol);
    if (condition(sorted, i) <= 1e2) {
      st.max_forward_well = std::max(st.max_forward_well, err);
      EXPECT_LE(err, 1e-12) << "well-conditioned root " << r << " got " << got[gi];
    }
    EXPECT_LE(err, tol) << "root " << r << " got " << got[gi] << " (kappa " << condition(sorted, i) << ") "
                        << describe(ch, p, got);
  }
}

class Rng {
 public:
  explicit Rng(std::uint64_t stream) : g_(pavise_test::seed() * 0x9E3779B97F4A7C15ull + stream) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g_); }
  double log_uniform(double lo_exp, double hi_exp) { return std::pow(10.0, uniform(lo_exp, hi_exp)); }
  double sign() { return uniform(0, 1) < 0.5 ? -1.0 : 1.0; }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(g_); }

 private:
  std::mt19937_64 g_;
};

// Random real roots with mutual relative separation >= sep (of the larger modulus).
std::vector<double> separated_reals(Rng& rng, int count, double lo, double hi, double sep) {
  std::vector<double> r;
  while (static_cast<int>(r.size()) < count) {
    const double x = rng.uniform(lo, hi);
    bool ok = true;
    for (double y : r) ok = ok && std::fabs(x - y) >= sep * std::max({std::fabs(x), std::fabs(y), 1e-300});
    if (ok) r.push_back(x);
  }
  return r;
}

constexpr std::size_t kCiCases = 20000;

TEST(Quartic, FourRealRoots) {
  Rng rng(1);
  Stats st;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    Chosen ch;
    ch.real = separated_reals(rng, 4, -10.0, 10.0, 1e-2);
    ch.lead = rng.sign() * rng.log_uniform(-3, 3);
    check(ch, st);
    if (pavise_quartic_test_stop()) return;
  }
  st.print("four real");
}

TEST(Quartic, RealAndComplexPair) {
  Rng rng(2);
  Stats st;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    Chosen ch;
    ch.real = separated_reals(rng, 2, -10.0, 10.0, 1e-2);
    const double re = rng.uniform(-10, 10);
    ch.pairs.push_back({re, std::max(1e-6, rng.log_uniform(-5, 1)) * std::max(std::fabs(re), 1.0)});
    ch.lead = rng.sign() * rng.log_uniform(-3, 3);
    check(ch, st);
    if (pavise_quartic_test_stop()) return;
  }
  st.print("2 real + pair");
}

TEST(Quartic, TwoComplexPairs) {
  Rng rng(3);
  Stats st;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    Chosen ch;
    for (int k = 0; k < 2; ++k) {
      const double re = rng.uniform(-10, 10);
      ch.pairs.push_back({re, rng.log_uniform(-5, 1) * std::max(std::fabs(re), 1.0)});
    }
    ch.lead = rng.sign() * rng.log_uniform(-3, 3);
    check(ch, st);
    if (pavise_quartic_test_stop()) return;
  }
  st.print("two pairs");
}

TEST(Quartic, RootsOverSixteenOrdersOfMagnitude) {
  Rng rng(4);
  Stats st;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    Chosen ch;
    const int kind = rng.integer(0, 2);
    const int nreal = kind == 0 ? 4 : (kind == 1 ? 2 : 0);
    while (static_cast<int>(ch.real.size()) < nreal) {
      const double x = rng.sign() * rng.log_uniform(-8, 8);
      bool ok = true;
      for (double y : ch.real) ok = ok && std::fabs(x - y) >= 1e-2 * std::max(std::fabs(x), std::fabs(y));
      if (ok) ch.real.push_back(x);
    }
    for (int k = nreal; k < 4; k += 2) {
      const double mod = rng.log_uniform(-8, 8);
      const double ang = rng.uniform(0.01, 3.13);
      ch.pairs.push_back({mod * std::cos(ang), mod * std::sin(ang)});
    }
    ch.lead = rng.sign() * rng.log_uniform(-3, 3);
    check(ch, st);
    if (pavise_quartic_test_stop()) return;
  }
  st.print("1e-8..1e8");
}

// Roots over 140 orders of magnitude: groups far apart are solved on their own scales (quartic.cpp, decouple).
// Scaling the whole polynomial to its largest root used to underflow the small roots' coefficients or their
// products in the resolvent: the fuzzer found a spurious root and a lost one at a spread of 1e81.
TEST(Quartic, RootsOverAHundredAndFortyOrdersOfMagnitude) {
  Rng rng(11);
  Stats st;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases / 4); ++i) {
    Chosen ch;
    const int kind = rng.integer(0, 2);
    const int nreal = kind == 0 ? 4 : (kind == 1 ? 2 : 0);
    while (static_cast<int>(ch.real.size()) < nreal) {
      const double x = rng.sign() * rng.log_uniform(-70, 70);
      bool ok = true;
      for (double y : ch.real) ok = ok && std::fabs(x - y) >= 1e-2 * std::max(std::fabs(x), std::fabs(y));
      if (ok) ch.real.push_back(x);
    }
    for (int k = nreal; k < 4; k += 2) {
      const double mod = rng.log_uniform(-70, 70);
      const double ang = rng.uniform(0.01, 3.13);
      ch.pairs.push_back({mod * std::cos(ang), mod * std::sin(ang)});
    }
    ch.lead = rng.sign() * rng.log_uniform(-3, 3);
    check(ch, st);
    if (pavise_quartic_test_stop()) return;
  }
  st.print("1e-70..1e70");
  // The fuzzer's case: a root at -1.69e61 and one at -1.64e-20 (a complex pair of modulus ~1.6e-20 beside it).
  const double a4 = 2.0001835846924223, a3 = 3.3728885605452226e+61, a2 = -1.712561014573923e-23;
  const double a1 = -2028.0929256649035, a0 = 148.34387569965986;
  pavise::PolynomialRoots r;
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(a4, a3, a2, a1, a0);
  }
  ASSERT_EQ(r.roots.size(), 2u);
  EXPECT_NEAR(r.roots[0] / (-a3 / a4), 1.0, 1e-15);
  EXPECT_NEAR(r.roots[1] / -std::cbrt(a0 / a3), 1.0, 1e-15);  // a3 x^3 + a0 dominate there (others < 1e-18)
}

TEST(Quartic, ClusteredRoots) {
  Rng rng(5);
  Stats st;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    Chosen ch;
    const double r = rng.sign() * rng.log_uniform(-3, 3);
    const int cluster = rng.integer(2, 3);
    ch.real.push_back(r);
    for (int k = 1; k < cluster; ++k) ch.real.push_back(r * (1.0 + rng.sign() * rng.log_uniform(-9, -3)));
    while (ch.real.size() < 4) ch.real.push_back(rng.uniform(-10, 10) * std::max(1.0, std::fabs(r)));
    check(ch, st);
    if (pavise_quartic_test_stop()) return;
  }
  st.print("clustered");
}

TEST(Quartic, ExactMultipleRoots) {
  Rng rng(6);
  Stats st;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    Chosen ch;
    const double r = rng.sign() * rng.log_uniform(-3, 3);
    const double s = rng.sign() * rng.log_uniform(-3, 3);
    switch (rng.integer(0, 4)) {
      case 0:
        ch.real = {r, r, s, s * 1.7 + 1.0};
        break;  // one double root
      case 1:
        ch.real = {r, r, s, s};
        break;  // two double roots
      case 2:
        ch.real = {r, r};
        ch.pairs.push_back({s, std::fabs(s) * rng.log_uniform(-2, 1)});
        break;
      case 3:
        ch.real = {r, r, r, s};
        break;  // triple root
      default:
        ch.real = {r, r, r, r};
        break;  // quadruple root
    }
    if (ch.real.size() == 4 && std::fabs(ch.real[2] - r) < 1e-3 * std::fabs(r))
      continue;  // keep multiplicities as drawn
    ch.lead = rng.sign() * rng.log_uniform(-3, 3);
    check(ch, st);
    if (pavise_quartic_test_stop()) return;
  }
  st.print("multiple");
}

TEST(Quartic, NearRealComplexPairs) {
  Rng rng(7);
  Stats st;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    Chosen ch;
    const double re = rng.sign() * rng.log_uniform(-2, 2);
    ch.pairs.push_back({re, std::fabs(re) * rng.log_uniform(-12, -6.5)});
    ch.real = separated_reals(rng, 2, -10.0, 10.0, 1e-2);
    check(ch, st, /*ambiguous_pairs=*/true);
    if (pavise_quartic_test_stop()) return;
  }
  st.print("near-real pairs");
}

TEST(Quartic, LowerDegreesFromChosenRoots) {
  Rng rng(8);
  Stats st;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    Chosen ch;
    const int deg = rng.integer(1, 3);
    if (deg == 3 && rng.uniform(0, 1) < 0.5) {
      ch.real = {rng.sign() * rng.log_uniform(-4, 4)};
      const double re = rng.uniform(-10, 10);
      ch.pairs.push_back({re, std::max(1.0, std::fabs(re)) * rng.log_uniform(-5, 1)});
    } else {
      while (static_cast<int>(ch.real.size()) < deg) {
        const double x = rng.sign() * rng.log_uniform(-6, 6);
        bool ok = true;
        for (double y : ch.real) ok = ok && std::fabs(x - y) >= 1e-2 * std::max(std::fabs(x), std::fabs(y));
        if (ok) ch.real.push_back(x);
      }
    }
    ch.lead = rng.sign() * rng.log_uniform(-3, 3);
    check(ch, st);  // a4 (and a3...) are exactly zero: handled as lower degree
    if (pavise_quartic_test_stop()) return;
    // The dedicated entry points agree bit for bit.
    const Poly p = build(ch);
    pavise::PolynomialRoots a, b;
    {
      pavise_test::NoHeapScope no_heap;
      a = pavise::solve_quartic(p[4], p[3], p[2], p[1], p[0]);
      b = deg == 3 ? pavise::solve_cubic(p[3], p[2], p[1], p[0]) : pavise::solve_quadratic(p[2], p[1], p[0]);
    }
    ASSERT_EQ(a.roots.size(), b.roots.size());
    for (std::size_t k = 0; k < a.roots.size(); ++k) EXPECT_EQ(a.roots[k], b.roots[k]);
  }
  st.print("degree 1-3");
}

// Multiplying every coefficient by 2^k, or the variable by 2^m, must not change a single bit of the answer
// (beyond the exact 2^m of the roots): the solver's own scaling is by powers of two.
TEST(Quartic, PowerOfTwoScalingIsExact) {
  Rng rng(9);
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    Chosen ch;
    ch.real = separated_reals(rng, 2, -10.0, 10.0, 1e-3);
    const double re = rng.uniform(-10, 10);
    if (rng.uniform(0, 1) < 0.5) {
      ch.pairs.push_back({re, rng.log_uniform(-3, 1)});
    } else {
      ch.real.push_back(re);
      ch.real.push_back(re * 1.5 + 0.3);
    }
    ch.lead = rng.sign() * rng.log_uniform(-3, 3);
    const Poly p = build(ch);
    const int k = rng.integer(-660, 660);  // 2^-660 ~ 1e-199, 2^660 ~ 1e199
    const int m = rng.integer(-60, 60);    // roots times 2^m; coefficient k times 2^(m (4-k))
    Poly pk, pm;
    for (int j = 0; j < 5; ++j) {
      pk[j] = std::ldexp(p[j], k);
      pm[j] = std::ldexp(p[j], m * (4 - j));
    }
    const pavise::PolynomialRoots base = solve_poly(p), rk = solve_poly(pk), rm = solve_poly(pm);
    ASSERT_EQ(base.roots.size(), rk.roots.size());
    ASSERT_EQ(base.roots.size(), rm.roots.size());
    for (std::size_t j = 0; j < base.roots.size(); ++j) {
      EXPECT_EQ(base.roots[j], rk.roots[j]);
      EXPECT_EQ(std::ldexp(base.roots[j], m), rm.roots[j]);
    }
  }
}

// Scaling by decimal powers (inexact) changes the coefficients by rounding only: same roots to the tolerance.
TEST(Quartic, DecimalScaling) {
  Rng rng(10);
  Stats st;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    Chosen ch;
    ch.real = separated_reals(rng, 4, -10.0, 10.0, 1e-2);
    ch.lead = std::pow(10.0, rng.integer(-200, 200)) * rng.sign();
    check(ch, st);
    if (pavise_quartic_test_stop()) return;
  }
  st.print("lead 1e-200..1e200");
}

TEST(Quartic, ArbitraryFiniteCoefficientsGiveFiniteSortedRoots) {
  Rng rng(11);
  double max_backward = 0.0;
  for (std::size_t i = 0; i < pavise_test::cases(kCiCases); ++i) {
    const int spread = rng.uniform(0, 1) < 0.5 ? 40 : 1000;
    Poly p;
    for (double& c : p) {
      const double u = rng.uniform(0, 1);
      c = u < 0.1 ? 0.0 : rng.sign() * std::ldexp(rng.uniform(0.5, 1.0), rng.integer(-spread, spread));
    }
    const pavise::PolynomialRoots r = solve_poly(p);
    ASSERT_EQ(r.status, pavise::Status::kOk);
    int n = 4;
    while (n >= 0 && p[n] == 0.0) --n;
    ASSERT_EQ(r.degree, n);
    ASSERT_LE(static_cast<int>(r.roots.size()) + r.unrepresentable, std::max(n, 0));
    for (std::size_t j = 0; j < r.roots.size(); ++j) {
      ASSERT_TRUE(std::isfinite(r.roots[j]));
      if (j > 0) {
        ASSERT_LE(r.roots[j - 1], r.roots[j]);
      }
      if (spread == 40) {
        const long double s = abs_sum_ld(p, n, r.roots[j]);
        const double be = s > 0 ? static_cast<double>(std::fabs(eval_ld(p, n, r.roots[j])) / s) : 0.0;
        max_backward = std::max(max_backward, be / kEps);
        EXPECT_LE(be, 64 * kEps) << describe(Chosen{}, p, std::vector<double>(r.roots.begin(), r.roots.end()));
      }
    }
  }
  std::printf("[random coefficients] max backward error %.3g eps\n", max_backward);
}

TEST(Quartic, KnownCases) {
  pavise::PolynomialRoots r;
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(1, -10, 35, -50, 24);  // (x-1)(x-2)(x-3)(x-4)
  }
  ASSERT_EQ(r.roots.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.roots[i], i + 1.0, 1e-14);
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(1, 0, 0, 0, 0);  // x^4: exact zero roots, with multiplicity
  }
  ASSERT_EQ(r.roots.size(), 4u);
  for (double z : r.roots) EXPECT_EQ(z, 0.0);
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(1, 0, 0, 0, 1);  // x^4 + 1: no real roots
  }
  EXPECT_EQ(r.roots.size(), 0u);
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(1, -2, 1, 0, 0);  // x^2 (x-1)^2
  }
  ASSERT_EQ(r.roots.size(), 4u);
  EXPECT_EQ(r.roots[0], 0.0);
  EXPECT_EQ(r.roots[1], 0.0);
  EXPECT_NEAR(r.roots[2], 1.0, 1e-7);
  EXPECT_NEAR(r.roots[3], 1.0, 1e-7);
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(1e-100, 1, -3, 2, 0);  // tiny leading coefficient: a huge root -1e100 and 0, 1, 2
  }
  ASSERT_EQ(r.roots.size(), 4u);
  EXPECT_NEAR(r.roots[0] / -1e100, 1.0, 1e-14);
  EXPECT_EQ(r.roots[1], 0.0);
  EXPECT_NEAR(r.roots[2], 1.0, 1e-15);
  EXPECT_NEAR(r.roots[3], 2.0, 1e-15);
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(1e-300, 1e300, 0, 0, -1);  // root ~ -1e600: not representable
  }
  EXPECT_EQ(r.unrepresentable, 1);
  for (double z : r.roots) EXPECT_TRUE(std::isfinite(z));
}

// Regressions from the 100 000-case runs (coefficients as printed by describe(); chosen roots to 6 digits).
TEST(Quartic, ClusterRegressions) {
  auto solve = [](double a4, double a3, double a2, double a1, double a0) {
    pavise::PolynomialRoots r;
    {
      pavise_test::NoHeapScope no_heap;
      r = pavise::solve_quartic(a4, a3, a2, a1, a0);
    }
    return std::vector<double>(r.roots.begin(), r.roots.end());
  };
  // Triple cluster at 53.38577 (spread 3e-7) and a simple root 0.74 % away: the simple root used to be lost
  // (both factors smeared into the cluster). The cluster may show 1 or 3 real roots, the simple one always.
  std::vector<double> z = solve(1, -213.9374870090557, 17163.409801348978, -611978.64164537436, 8182740.1734531904);
  ASSERT_TRUE(z.size() == 2 || z.size() == 4) << z.size();
  EXPECT_NEAR(z.back(), 53.780165, 1e-6);
  for (std::size_t i = 0; i + 1 < z.size(); ++i) EXPECT_NEAR(z[i], 53.38577, 1e-3);
  // Two simple real roots 1 % apart and a complex pair with Im/Re ~ 1 % beside them: the pair's stationary-point
  // analysis used to find the real pair's stationary point and report both real roots twice.
  z = solve(-0.0019232476139529142, -0.049408014785829762, -0.47597826026351986, -2.0379369258178239,
            -3.2720673789089605);
  ASSERT_EQ(z.size(), 2u);
  EXPECT_NEAR(z[0], -6.504007, 1e-6);
  EXPECT_NEAR(z[1], -6.436109, 1e-6);
  // A double root with a complex pair 1.3 % off the real axis next to it (not within its rounding radius, ~2e-4):
  // used to come out as a quadruple root.
  z = solve(0.26476257896411853, 0.80906959861540906, 0.92716959738899307, 0.47223993880823278, 0.090200773074131546);
  ASSERT_EQ(z.size(), 2u);
  EXPECT_NEAR(z[0], -0.763933, 1e-6);
  EXPECT_NEAR(z[1], -0.763933, 1e-6);
}

TEST(Quartic, DegenerateLeadingCoefficients) {
  pavise::PolynomialRoots r;
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(0, 0, 0, 0, 0);
  }
  EXPECT_EQ(r.status, pavise::Status::kOk);
  EXPECT_EQ(r.degree, -1);
  EXPECT_EQ(r.roots.size(), 0u);
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(0, 0, 0, 0, 3);
  }
  EXPECT_EQ(r.degree, 0);
  EXPECT_EQ(r.roots.size(), 0u);
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(0, 0, 0, 2, -3);
  }
  EXPECT_EQ(r.degree, 1);
  ASSERT_EQ(r.roots.size(), 1u);
  EXPECT_EQ(r.roots[0], 1.5);
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(0, 0, 1, 0, -4);
  }
  EXPECT_EQ(r.degree, 2);
  ASSERT_EQ(r.roots.size(), 2u);
  EXPECT_EQ(r.roots[0], -2.0);
  EXPECT_EQ(r.roots[1], 2.0);
  {
    pavise_test::NoHeapScope no_heap;
    r = pavise::solve_quartic(0, 1, -6, 12, -8);  // (x-2)^3
  }
  EXPECT_EQ(r.degree, 3);
  ASSERT_EQ(r.roots.size(), 3u);
  for (double z : r.roots) EXPECT_NEAR(z, 2.0, 1e-5);
}

TEST(Quartic, NonFiniteCoefficientsAreInvalid) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    for (int pos = 0; pos < 5; ++pos) {
      Poly p{1, -2, 3, -4, 5};
      p[pos] = b;
      const pavise::PolynomialRoots r = solve_poly(p);
      EXPECT_EQ(r.status, pavise::Status::kInvalidInput);
      EXPECT_EQ(r.roots.size(), 0u);
    }
    pavise::PolynomialRoots r;
    {
      pavise_test::NoHeapScope no_heap;
      r = pavise::solve_cubic(1, b, 0, 0);
    }
    EXPECT_EQ(r.status, pavise::Status::kInvalidInput);
    {
      pavise_test::NoHeapScope no_heap;
      r = pavise::solve_quadratic(b, 1, 0);
    }
    EXPECT_EQ(r.status, pavise::Status::kInvalidInput);
  }
}

}  // namespace
