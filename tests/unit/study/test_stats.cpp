// The statistics of `evgrid study` (engine/src/study/stats.hpp): known values computed
// independently here (by hand, by brute force over all sign assignments, from long-double erfc,
// published examples), the BCa interval recomputed from its definition, determinism, coverage,
// the direction of the skew correction, and the edge cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "study/stats.hpp"

namespace evgrid::study {
namespace {

constexpr double kNaNd = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfd = std::numeric_limits<double>::infinity();

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Reference Phi from the long-double erfc (independent of the implementation under test).
long double ref_cdf(long double x) { return 0.5L * std::erfc(-x / std::sqrt(2.0L)); }

// Reference quantile: Newton in long double on ref_cdf, started from x0.
long double ref_quantile(long double p, long double x0) {
  const long double pi = 3.141592653589793238462643383279502884L;
  long double x = x0;
  for (int k = 0; k < 6; ++k) {
    const long double f = std::exp(-x * x / 2) / std::sqrt(2 * pi);
    x -= (ref_cdf(x) - p) / f;
  }
  return x;
}

// A uniform in [0, 1) and standard normals (Box-Muller) from mt19937_64, for test data only.
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1p-53; }
double std_normal(std::mt19937_64& g) {
  const double u1 = 1.0 - uniform01(g), u2 = uniform01(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

double plain_mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Linear-interpolation percentile (numpy default) of the sorted s at fraction q.
double ref_percentile(const std::vector<double>& s, double q) {
  const double h = q * static_cast<double>(s.size() - 1);
  const auto j = static_cast<std::size_t>(std::floor(h));
  if (j + 1 >= s.size()) return s.back();
  return s[j] + (h - std::floor(h)) * (s[j + 1] - s[j]);
}

// ---------------------------------------------------------------------------------------------
// The normal distribution

TEST(StudyStatsNormal, QuantileKnownValues) {
  // Textbook values (the exact quantiles of the decimal probabilities; the double arguments are
  // off by < 1e-17, i.e. a few 1e-16 in the result).
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-15);
  EXPECT_NEAR(normal_quantile(0.025), -1.959963984540054, 1e-15);
  EXPECT_NEAR(normal_quantile(0.999), 3.090232306167813, 2e-15);
  EXPECT_NEAR(normal_quantile(0.8413447460685429), 1.0, 1e-15);
  EXPECT_NEAR(normal_quantile(1e-10), -6.361340902404056, 4e-15);
  EXPECT_EQ(normal_quantile(0.5), 0.0);
  EXPECT_EQ(normal_quantile(0.0), -kInfd);
  EXPECT_EQ(normal_quantile(1.0), kInfd);
  EXPECT_TRUE(std::isnan(normal_quantile(-0.1)));
  EXPECT_TRUE(std::isnan(normal_quantile(1.1)));
  EXPECT_TRUE(std::isnan(normal_quantile(kNaNd)));
  // Antisymmetric by construction (0.9 - 0.5 etc. are exact, so 1 - p is).
  for (double p : {0.6, 0.75, 0.9, 0.975, 0.999})
    EXPECT_EQ(bits(normal_quantile(p)), bits(-normal_quantile(1.0 - p))) << p;
}

TEST(StudyStatsNormal, QuantileMatchesLongDoubleNewtonEverywhere) {
  std::mt19937_64 g(11);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const double u = uniform01(g);
    double p = i % 2 == 0 ? u : std::pow(10.0, -300.0 * u);  // uniform, and log-uniform tails
    if (p <= 0.0 || p == 0.5) continue;
    const double x = normal_quantile(p);
    const long double ref = ref_quantile(p, x);
    worst = std::max(worst, static_cast<double>(std::fabs((x - ref) / ref)));
  }
  EXPECT_LT(worst, 1.5e-15);
}

TEST(StudyStatsNormal, CdfKnownValuesAndLongDoubleErfc) {
  EXPECT_NEAR(normal_cdf(-1.0), 0.15865525393145705, 2e-16);
  EXPECT_NEAR(normal_cdf(1.959963984540054), 0.975, 2e-16);
  EXPECT_NEAR(normal_cdf(-10.0) / 7.619853024160527e-24, 1.0, 2e-15);
  EXPECT_EQ(normal_cdf(0.0), 0.5);
  EXPECT_EQ(normal_cdf(-kInfd), 0.0);
  EXPECT_EQ(normal_cdf(kInfd), 1.0);
  EXPECT_TRUE(std::isnan(normal_cdf(kNaNd)));
  double worst_cdf = 0, worst_sf = 0;
  for (int i = 0; i <= 45000; ++i) {
    const double x = -37.0 + i * 1e-3 + 1e-7 * (i % 7);  // both branches, their border at 0.7
    const long double rc = ref_cdf(x);
    worst_cdf = std::max(worst_cdf, static_cast<double>(std::fabs((normal_cdf(x) - rc) / rc)));
    worst_sf = std::max(worst_sf, static_cast<double>(std::fabs((normal_sf(-x) - rc) / rc)));
  }
  EXPECT_LT(worst_cdf, 1.5e-15);
  EXPECT_LT(worst_sf, 1.5e-15);
}

// ---------------------------------------------------------------------------------------------
// describe()

TEST(StudyStatsDescribe, MeanStdMedianByHand) {
  // mean 5, sum of squared deviations 9+1+1+1+0+0+4+16 = 32, std = sqrt(32/7), median (4+5)/2.
  const std::vector<double> x = {2, 4, 4, 4, 5, 5, 7, 9};
  const Describe d = describe(x, 1);
  EXPECT_EQ(d.n, 8u);
  EXPECT_EQ(d.mean, 5.0);
  EXPECT_NEAR(d.std, std::sqrt(32.0 / 7.0), 1e-15);
  EXPECT_EQ(d.median, 4.5);
  EXPECT_LT(d.ci_lo, d.mean);
  EXPECT_GT(d.ci_hi, d.mean);
  // Odd n, unsorted: median the middle value.
  const std::vector<double> y = {3, 1, 2};
  const Describe e = describe(y, 1);
  EXPECT_EQ(e.mean, 2.0);
  EXPECT_EQ(e.std, 1.0);
  EXPECT_EQ(e.median, 2.0);
}

TEST(StudyStatsDescribe, EdgeCases) {
  const Describe empty = describe(std::vector<double>{}, 1);
  EXPECT_EQ(empty.n, 0u);
  for (double v : {empty.mean, empty.std, empty.median, empty.ci_lo, empty.ci_hi})
    EXPECT_TRUE(std::isnan(v));

  const Describe one = describe(std::vector<double>{3.5}, 1);
  EXPECT_EQ(one.n, 1u);
  EXPECT_EQ(one.mean, 3.5);
  EXPECT_EQ(one.median, 3.5);
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_TRUE(std::isnan(one.ci_lo));
  EXPECT_TRUE(std::isnan(one.ci_hi));

  // All equal: exactly the value (0.1 + 0.1 + 0.1 summed and divided by 3 would not be 0.1).
  const Describe same = describe(std::vector<double>{0.1, 0.1, 0.1}, 1);
  EXPECT_EQ(same.n, 3u);
  EXPECT_EQ(same.mean, 0.1);
  EXPECT_EQ(same.median, 0.1);
  EXPECT_EQ(same.std, 0.0);
  EXPECT_EQ(same.ci_lo, 0.1);
  EXPECT_EQ(same.ci_hi, 0.1);

  // Two distinct values: resampled means a, (a+b)/2, b; the sample mean ties with the middle
  // one, so z0 is finite and the interval lies within [a, b].
  const Describe two = describe(std::vector<double>{1.0, 2.0}, 5, 2000);
  EXPECT_EQ(two.mean, 1.5);
  EXPECT_GE(two.ci_lo, 1.0);
  EXPECT_LE(two.ci_hi, 2.0);

  // One resample: every resampled mean on one side or equal -> either a valid or a NaN CI,
  // never an exception or an interval outside the data.
  const Describe b1 = describe(std::vector<double>{1.0, 2.0, 4.0}, 3, 1);
  EXPECT_TRUE(std::isnan(b1.ci_lo) || (b1.ci_lo >= 1.0 && b1.ci_hi <= 4.0));
}

TEST(StudyStatsDescribe, RejectsBadInput) {
  const std::vector<double> ok = {1, 2, 3};
  EXPECT_THROW(describe(std::vector<double>{1, kNaNd, 3}, 1), std::invalid_argument);
  EXPECT_THROW(describe(std::vector<double>{1, kInfd}, 1), std::invalid_argument);
  EXPECT_THROW(describe(ok, 1, 0), std::invalid_argument);
  EXPECT_THROW(describe(ok, 1, 100, 0.0), std::invalid_argument);
  EXPECT_THROW(describe(ok, 1, 100, 1.0), std::invalid_argument);
  EXPECT_THROW(describe(ok, 1, 100, kNaNd), std::invalid_argument);
  EXPECT_THROW(bootstrap_means(ok, 1, 0), std::invalid_argument);
  EXPECT_NO_THROW(describe(ok, 1, 1, 0.5));
}

// The resampling is the documented one: std::mt19937_64(seed), Lemire's multiply-shift with
// rejection, sums in draw order. (Also pins the standard's mt19937_64 check value.)
TEST(StudyStatsDescribe, BootstrapMeansAreTheDocumentedDraws) {
  std::mt19937_64 check;
  check.discard(9999);
  ASSERT_EQ(check(), 9981545732273789042ull);  // [rand.predef]: the 10000th output

  const std::vector<double> x = {0.5, 1.25, 3.0, 7.5, 2.0, 9.75, 4.0};
  const int B = 64;
  const std::vector<double> got = bootstrap_means(x, 987654321, B);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(B));
  std::mt19937_64 g(987654321);
  const std::uint64_t n = x.size();
  const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
  for (int b = 0; b < B; ++b) {
    double s = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      std::uint64_t hi, lo;
      do {
        const std::uint64_t r = g();
        __extension__ const unsigned __int128 p = static_cast<unsigned __int128>(r) * n;
        hi = static_cast<std::uint64_t>(p >> 64);
        lo = static_cast<std::uint64_t>(p);
      } while (lo < threshold);
      s += x[hi];
    }
    EXPECT_EQ(bits(got[b]), bits(s / static_cast<double>(n))) << "resample " << b;
  }
  EXPECT_TRUE(bootstrap_means(std::vector<double>{}, 1, 10).empty());
}

// The BCa interval, recomputed from its definition (scipy.stats.bootstrap's method='BCa'): the
// leave-one-out jackknife done literally, the reference Phi / Phi^-1 from long-double erfc.
// The integer sample makes many resampled means equal the sample mean exactly (the ties that
// count one half).
TEST(StudyStatsDescribe, BcaIntervalMatchesItsDefinition) {
  std::mt19937_64 g(2024);
  std::vector<double> lognormal(25);
  for (double& v : lognormal) v = std::exp(std_normal(g));  // skewed: a != 0
  const std::vector<double> integers = {1, 2, 2, 3, 3, 3, 4, 9};
  const int B = 4000;
  const std::uint64_t seed = 77;
  for (const std::vector<double>& x : {lognormal, integers}) {
    for (double level : {0.95, 0.8}) {
      const Describe d = describe(x, seed, B, level);
      std::vector<double> boot = bootstrap_means(x, seed, B);
      const double theta = plain_mean(x);
      double below = 0, le = 0;
      for (double m : boot) {
        below += m < theta;
        le += m <= theta;
      }
      const long double z0 = ref_quantile((below + le) / (2.0 * B), 0.0L);
      const std::size_t n = x.size();
      std::vector<double> jack(n);
      for (std::size_t i = 0; i < n; ++i) {
        double s = 0;
        for (std::size_t j = 0; j < n; ++j)
          if (j != i) s += x[j];
        jack[i] = s / static_cast<double>(n - 1);
      }
      const double jdot = plain_mean(jack);
      long double num = 0, den = 0;
      for (double t : jack) {
        const long double u = (n - 1.0L) * (jdot - t);
        num += u * u * u;
        den += u * u;
      }
      const long double a = num / (6.0L * std::pow(den, 1.5L));
      const long double za = ref_quantile((1.0L - level) / 2.0L, -1.0L);
      const long double a1 = ref_cdf(z0 + (z0 + za) / (1 - a * (z0 + za)));
      const long double a2 = ref_cdf(z0 + (z0 - za) / (1 - a * (z0 - za)));
      std::sort(boot.begin(), boot.end());
      const double lo = ref_percentile(boot, static_cast<double>(a1));
      const double hi = ref_percentile(boot, static_cast<double>(a2));
      EXPECT_NEAR(d.ci_lo, lo, 1e-12 * std::fabs(lo)) << x.size() << " " << level;
      EXPECT_NEAR(d.ci_hi, hi, 1e-12 * std::fabs(hi)) << x.size() << " " << level;
      EXPECT_GT(a, 0.0L);  // both samples are right-skewed
      if (x.size() == integers.size()) {
        EXPECT_GT(le - below, 0.02 * B);  // ties do occur
      }
    }
  }
}

TEST(StudyStatsDescribe, DeterministicForASeedAndSeedSensitive) {
  std::mt19937_64 g(5);
  std::vector<double> x(40);
  for (double& v : x) v = 100.0 + 15.0 * std_normal(g);
  const Describe a = describe(x, 42), b = describe(x, 42), c = describe(x, 43);
  EXPECT_EQ(bits(a.ci_lo), bits(b.ci_lo));
  EXPECT_EQ(bits(a.ci_hi), bits(b.ci_hi));
  EXPECT_EQ(bits(a.mean), bits(c.mean));
  EXPECT_NE(bits(a.ci_lo), bits(c.ci_lo));
  EXPECT_NE(bits(a.ci_hi), bits(c.ci_hi));
}

// Regression pins of exact bits for fixed inputs and seeds: a result that changes on another
// machine or compiler breaks the determinism promise of stats.hpp (the digest below does change
// if stats.cpp is compiled with fused multiply-add contraction); a deliberate change of the
// definitions must update these values and say so. The inputs are built from integers, sqrt
// (correctly rounded) and additions only, so that this file's own compilation (contraction or
// not) cannot move their bits.
std::vector<double> pin_sample(int n, int salt) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x[i] = std::sqrt(static_cast<double>(3 * i * i + 7 * i + salt));
  return x;
}

TEST(StudyStatsDescribe, PinnedBits) {
  const std::vector<double> x = pin_sample(12, 2);
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    y[i] = x[i] - std::sqrt(static_cast<double>(2 * i + 1)) + 2.5;
  const Describe d = describe(x, 20240601, 2000);
  EXPECT_EQ(bits(d.ci_lo), bits(0x1.04065d31bce9bp+3)) << std::hexfloat << d.ci_lo;
  EXPECT_EQ(bits(d.ci_hi), bits(0x1.dd85206644e74p+3)) << std::hexfloat << d.ci_hi;
  const PairedDiff p = paired(x, y, 7, 2000);
  EXPECT_EQ(bits(p.ci_lo), bits(0x1.59fde3a222a44p-4)) << std::hexfloat << p.ci_lo;
  EXPECT_EQ(bits(p.ci_hi), bits(0x1.5a1d909b0a8b6p+0)) << std::hexfloat << p.ci_hi;
  EXPECT_EQ(bits(p.p_value), bits(0x1.acp-5)) << std::hexfloat << p.p_value;
}

TEST(StudyStatsDescribe, PinnedDigestOfManyResults) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a over the bytes of every result
  auto mix = [&h](double v) {
    const std::uint64_t b = bits(v);
    for (int k = 0; k < 8; ++k) h = (h ^ ((b >> (8 * k)) & 0xff)) * 0x100000001b3ull;
  };
  for (int i = 0; i < 2000; ++i) mix(normal_cdf(static_cast<double>(i - 1652) / 43.0));
  for (int i = 1; i < 2000; ++i) {
    mix(normal_quantile(static_cast<double>(i) / 2000.0));
    mix(normal_quantile(std::ldexp(1.0, -(i % 1000))));
  }
  for (int s = 0; s < 20; ++s) {
    const Describe d = describe(pin_sample(15 + s, s + 1), static_cast<std::uint64_t>(s), 500);
    mix(d.mean);
    mix(d.std);
    mix(d.ci_lo);
    mix(d.ci_hi);
  }
  for (int s = 0; s < 5; ++s) {  // the normal approximation (ties) of the Wilcoxon test
    std::vector<double> dd = pin_sample(60, s);
    for (std::size_t i = 0; i < dd.size(); ++i) dd[i] = std::floor(dd[i]) - 20.0;
    mix(wilcoxon_signed_rank_p(dd));
  }
  EXPECT_EQ(h, 0xca3dade10264baacull) << std::hex << h;
}

// For normal samples of n = 20 the 95 % BCa interval covers the true mean in roughly 95 % of
// trials (BCa is a little liberal at small n: about 93-94 %); 400 trials, binomial sd ~ 1.1 %.
TEST(StudyStatsDescribe, BcaCoverageOfNormalSamples) {
  std::mt19937_64 g(31337);
  const double mu = 10.0, sigma = 2.0;
  int covered = 0;
  const int trials = 400;
  std::vector<double> x(20);
  for (int t = 0; t < trials; ++t) {
    for (double& v : x) v = mu + sigma * std_normal(g);
    const Describe d = describe(x, derive_seed(99, "trial" + std::to_string(t)), 1000);
    covered += d.ci_lo <= mu && mu <= d.ci_hi;
  }
  EXPECT_GE(covered, 360);  // 90 %
  EXPECT_LE(covered, 392);  // 98 %
}

// On a right-skewed sample the BCa interval lies to the right of the percentile interval of the
// same bootstrap distribution (z0 > 0 and a > 0 both push it up); mirrored, to the left.
TEST(StudyStatsDescribe, BcaShiftsWithTheSkew) {
  std::mt19937_64 g(8);
  std::vector<double> x(30);
  for (double& v : x) v = -std::log(1.0 - uniform01(g)) * 3.0;  // exponential, mean 3
  const int B = 5000;
  const std::uint64_t seed = 4;
  std::vector<double> boot = bootstrap_means(x, seed, B);
  std::sort(boot.begin(), boot.end());
  const double pct_lo = ref_percentile(boot, 0.025), pct_hi = ref_percentile(boot, 0.975);
  const Describe d = describe(x, seed, B);
  EXPECT_GT(d.ci_lo, pct_lo);
  EXPECT_GT(d.ci_hi, pct_hi);

  // Mirror image: the resampled means are negated exactly, so the interval mirrors.
  std::vector<double> neg(x.size());
  std::transform(x.begin(), x.end(), neg.begin(), [](double v) { return -v; });
  const Describe m = describe(neg, seed, B);
  EXPECT_NEAR(m.ci_lo, -d.ci_hi, 1e-12 * std::fabs(d.ci_hi));
  EXPECT_NEAR(m.ci_hi, -d.ci_lo, 1e-12 * std::fabs(d.ci_lo));
  EXPECT_LT(m.ci_lo, -pct_hi);
  EXPECT_LT(m.ci_hi, -pct_lo);
}

// ---------------------------------------------------------------------------------------------
// Wilcoxon signed-rank

// Exact two-sided p by enumerating all 2^m sign assignments of the ranks 1..m (no ties).
double brute_force_p(std::vector<double> d) {
  d.erase(std::remove(d.begin(), d.end(), 0.0), d.end());
  const std::size_t m = d.size();
  if (m == 0) return 1.0;
  std::vector<std::size_t> order(m);
  for (std::size_t i = 0; i < m; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return std::fabs(d[i]) < std::fabs(d[j]); });
  long w = 0;
  for (std::size_t r = 0; r < m; ++r)
    if (d[order[r]] > 0) w += static_cast<long>(r + 1);
  std::uint64_t le = 0, ge = 0;
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << m); ++mask) {
    long s = 0;
    for (std::size_t r = 0; r < m; ++r)
      if (mask >> r & 1) s += static_cast<long>(r + 1);
    le += s <= w;
    ge += s >= w;
  }
  return std::min(1.0, 2.0 * static_cast<double>(std::min(le, ge)) /
                           static_cast<double>(std::uint64_t{1} << m));
}

// Normal approximation computed from the definitions: average ranks by counting, tie groups by
// counting, continuity correction 0.5, p from the long-double erfc.
double approx_p(const std::vector<double>& d0) {
  std::vector<double> d;
  for (double v : d0)
    if (v != 0.0) d.push_back(v);
  const double m = static_cast<double>(d.size());
  double w = 0, ties = 0;
  for (double v : d) {
    double less = 0, equal = 0;
    for (double u : d) {
      less += std::fabs(u) < std::fabs(v);
      equal += std::fabs(u) == std::fabs(v);
    }
    if (v > 0) w += less + (equal + 1) / 2;
    ties += (equal * equal - 1) / 48.0;  // each member of a group of t adds (t^2-1)/48
  }
  const double var = m * (m + 1) * (2 * m + 1) / 24 - ties;
  const double z = std::max(std::fabs(w - m * (m + 1) / 4) - 0.5, 0.0) / std::sqrt(var);
  return static_cast<double>(std::erfc(static_cast<long double>(z) / std::sqrt(2.0L)));
}

TEST(StudyStatsWilcoxon, PublishedExampleDarwin) {
  // Darwin's Zea mays data as in Fisher (1935), the example of scipy.stats.wilcoxon's manual:
  // W- = 24, exact two-sided p = 0.041259765625 (= 1352/32768).
  const std::vector<double> d = {6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75};
  EXPECT_EQ(wilcoxon_signed_rank_p(d), 0.041259765625);
  EXPECT_EQ(brute_force_p(d), 0.041259765625);
}

TEST(StudyStatsWilcoxon, ExactMatchesBruteForceEnumeration) {
  std::mt19937_64 g(3);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t m = 1 + trial % 14;
    std::vector<double> d(m);
    // Continuous values: no ties; a shift so that both signs and lopsided cases occur.
    const double shift = (trial % 5) * 0.4 - 0.6;
    for (double& v : d) v = std_normal(g) + shift;
    EXPECT_EQ(wilcoxon_signed_rank_p(d), brute_force_p(d)) << "trial " << trial;
  }
  // A larger one (2^20 assignments), and the all-positive extreme: p = 2 / 2^m.
  std::vector<double> d(20);
  for (double& v : d) v = std_normal(g) + 0.5;
  EXPECT_EQ(wilcoxon_signed_rank_p(d), brute_force_p(d));
  const std::vector<double> pos = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(wilcoxon_signed_rank_p(pos), 2.0 / 1024.0);
}

TEST(StudyStatsWilcoxon, ZerosDroppedAndDegenerate) {
  const std::vector<double> with_zeros = {0.0, 1.5, -0.25, 0.0, 3.0, 2.25, -0.0, 4.5};
  const std::vector<double> without = {1.5, -0.25, 3.0, 2.25, 4.5};
  EXPECT_EQ(wilcoxon_signed_rank_p(with_zeros), wilcoxon_signed_rank_p(without));
  EXPECT_EQ(wilcoxon_signed_rank_p(without), brute_force_p(without));
  EXPECT_EQ(wilcoxon_signed_rank_p(std::vector<double>{0.0, 0.0, 0.0}), 1.0);
  EXPECT_EQ(wilcoxon_signed_rank_p(std::vector<double>{}), 1.0);
  EXPECT_EQ(wilcoxon_signed_rank_p(std::vector<double>{2.0}), 1.0);
  EXPECT_THROW(wilcoxon_signed_rank_p(std::vector<double>{1.0, kNaNd}), std::invalid_argument);
  // Symmetric in the sign of the differences.
  std::vector<double> flipped(without.size());
  std::transform(without.begin(), without.end(), flipped.begin(), [](double v) { return -v; });
  EXPECT_EQ(wilcoxon_signed_rank_p(flipped), wilcoxon_signed_rank_p(without));
}

TEST(StudyStatsWilcoxon, TiesUseTheCorrectedNormalApproximation) {
  // Ties in |d| (including +/- pairs): normal approximation with tie-corrected variance.
  const std::vector<double> d = {1, -1, 2, 2, 2, 3, -3, 4, 5, 5, 6, 7, -2, 8, 9};
  const double p = wilcoxon_signed_rank_p(d);
  EXPECT_NEAR(p, approx_p(d), 1e-14);
  // Only exact equality counts as a tie: 1 and nextafter(1) are distinct -> exact test.
  const std::vector<double> near = {1.0, std::nextafter(1.0, 2.0), -2.0, 3.0, 4.0, 5.0};
  EXPECT_EQ(wilcoxon_signed_rank_p(near), brute_force_p(near));
  // All |d| equal and all positive: one tie group of 10.
  const std::vector<double> same(10, 3.0);
  EXPECT_NEAR(wilcoxon_signed_rank_p(same), approx_p(same), 1e-14);
}

TEST(StudyStatsWilcoxon, LargeSampleUsesTheNormalApproximation) {
  std::mt19937_64 g(17);
  for (std::size_t m : {51u, 80u, 300u}) {
    std::vector<double> d(m);
    for (double& v : d) v = std_normal(g) + 0.2;
    EXPECT_NEAR(wilcoxon_signed_rank_p(d), approx_p(d), 1e-13) << m;
  }
  // Tiny p keep their relative accuracy (upper tail, not 1 - cdf).
  std::vector<double> d(200);
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = 1.0 + static_cast<double>(i);
  const double p = wilcoxon_signed_rank_p(d), ref = approx_p(d);
  EXPECT_GT(p, 0.0);
  EXPECT_NEAR(p / ref, 1.0, 1e-12);
  // The boundary: 50 without ties is exact (matches the DP-free check p = 2/2^50 when all
  // positive), 51 approximate.
  std::vector<double> fifty(50);
  for (std::size_t i = 0; i < 50; ++i) fifty[i] = 1.0 + static_cast<double>(i);
  EXPECT_EQ(wilcoxon_signed_rank_p(fifty), std::ldexp(2.0, -50));
}

// ---------------------------------------------------------------------------------------------
// paired()

TEST(StudyStatsPaired, DifferencesOfTheSameReplicates) {
  std::mt19937_64 g(12);
  std::vector<double> a(30), b(30);
  for (std::size_t i = 0; i < a.size(); ++i) {
    b[i] = 50.0 + 5.0 * std_normal(g);
    a[i] = b[i] - 1.0 + 0.8 * std_normal(g);  // a is 1 lower, paired noise small
  }
  const PairedDiff p = paired(a, b, 21);
  EXPECT_EQ(p.n, 30u);
  EXPECT_NEAR(p.mean_diff, plain_mean(a) - plain_mean(b), 1e-12);
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  const Describe dd = describe(d, 21);
  EXPECT_EQ(bits(p.mean_diff), bits(dd.mean));
  EXPECT_EQ(bits(p.ci_lo), bits(dd.ci_lo));
  EXPECT_EQ(bits(p.ci_hi), bits(dd.ci_hi));
  EXPECT_EQ(bits(p.p_value), bits(wilcoxon_signed_rank_p(d)));
  EXPECT_LT(p.ci_hi, 0.0);  // clearly lower
  EXPECT_LT(p.p_value, 1e-4);
  // Against itself: all differences zero.
  const PairedDiff self = paired(a, a, 21);
  EXPECT_EQ(self.mean_diff, 0.0);
  EXPECT_EQ(self.ci_lo, 0.0);
  EXPECT_EQ(self.ci_hi, 0.0);
  EXPECT_EQ(self.p_value, 1.0);
}

TEST(StudyStatsPaired, EdgeCasesAndErrors) {
  const std::vector<double> a = {1, 2, 3}, b = {1, 2};
  EXPECT_THROW(paired(a, b, 1), std::invalid_argument);
  EXPECT_THROW(paired(std::vector<double>{1, kNaNd}, std::vector<double>{1, 2}, 1),
               std::invalid_argument);
  EXPECT_THROW(paired(std::vector<double>{1, 2}, std::vector<double>{kInfd, 2}, 1),
               std::invalid_argument);
  EXPECT_THROW(paired(std::vector<double>{1.7e308}, std::vector<double>{-1.7e308}, 1),
               std::invalid_argument);  // the difference overflows
  EXPECT_THROW(paired(a, a, 1, 0), std::invalid_argument);
  const PairedDiff empty = paired(std::vector<double>{}, std::vector<double>{}, 1);
  EXPECT_EQ(empty.n, 0u);
  for (double v : {empty.mean_diff, empty.ci_lo, empty.ci_hi, empty.p_value})
    EXPECT_TRUE(std::isnan(v));
  const PairedDiff one = paired(std::vector<double>{5}, std::vector<double>{3}, 1);
  EXPECT_EQ(one.n, 1u);
  EXPECT_EQ(one.mean_diff, 2.0);
  EXPECT_TRUE(std::isnan(one.ci_lo));
  EXPECT_EQ(one.p_value, 1.0);
}

// ---------------------------------------------------------------------------------------------
// derive_seed()

std::uint64_t ref_splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
std::uint64_t ref_fnv1a64(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

TEST(StudyStatsSeeds, DeriveSeedIsTheDocumentedMix) {
  // Published check values of the two components.
  ASSERT_EQ(ref_splitmix64(0), 0xe220a8397b1dcdafull);  // SplitMix64's first output from 0
  ASSERT_EQ(ref_fnv1a64(""), 0xcbf29ce484222325ull);
  ASSERT_EQ(ref_fnv1a64("a"), 0xaf63dc4c8601ec8cull);  // FNV-1a test vectors
  ASSERT_EQ(ref_fnv1a64("foobar"), 0x85944171f73967e8ull);
  for (std::uint64_t s : {0ull, 1ull, 42ull, 0xffffffffffffffffull})
    for (std::string_view l : {"", "arm0/peak_kw", "arm1/peak_kw", "baseline/energy"})
      EXPECT_EQ(derive_seed(s, l), ref_splitmix64(ref_splitmix64(s) ^ ref_fnv1a64(l)));
  EXPECT_NE(derive_seed(1, "a"), derive_seed(1, "b"));
  EXPECT_NE(derive_seed(1, "a"), derive_seed(2, "a"));
  EXPECT_EQ(derive_seed(7, "x/y"), derive_seed(7, "x/y"));
}

}  // namespace
}  // namespace evgrid::study
