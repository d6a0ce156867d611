// The statistics of `evgrid study`; stats.hpp is the manual (definitions, failure modes and what
// makes the results the same bit for bit everywhere).

// No fused multiply-add anywhere in this file: a contracted a*b + c rounds once instead of twice,
// so a target with FMA would give other bits. GCC contracts by default in C++ ("fast") wherever
// the target has FMA, clang within expressions. Before the includes so that every function of
// this translation unit (the inlined standard-library ones too) carries the same option.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include "study/stats.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace evgrid::study {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// exp and log from +, -, *, / and exact scalings only (see stats.hpp, "Determinism").

// ln 2 split as fdlibm: kLn2Hi has its 21 low mantissa bits zero, so k * kLn2Hi is exact for
// |k| < 2^11; kLn2Hi + kLn2Lo = ln 2 to about 2^-85.
constexpr double kLn2Hi = 0x1.62e42feep-1;            // 6.93147180369123816490e-01
constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;      // 1.90821492927058770002e-10
constexpr double kInvLn2 = 0x1.71547652b82fep+0;      // 1 / ln 2
constexpr double kSqrtHalf = 0x1.6a09e667f3bcdp-1;    // sqrt(1/2)
constexpr double kInvSqrt2Pi = 0x1.9884533d43651p-2;  // 1 / sqrt(2 pi) = 0.3989422804014327

constexpr double inv_factorial(int k) {
  double f = 1.0;
  for (int i = 2; i <= k; ++i) f *= i;  // exact: 14! < 2^53
  return 1.0 / f;
}

// e^x: x = k ln 2 + r with |r| <= ln2/2 (+ a rounding), e^r by its Taylor polynomial of degree 14
// (truncation < 1e-17 relative), scaled by 2^k. About 1 ulp.
double det_exp(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.782712893384) return kInf;
  if (x < -745.1332191019412) return 0.0;
  const double k = std::floor(x * kInvLn2 + 0.5);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  double p = inv_factorial(14);
  for (int j = 13; j >= 0; --j) p = p * r + inv_factorial(j);
  return std::ldexp(p, static_cast<int>(k));
}

// ln x for finite x > 0: x = 2^e m with m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(f),
// f = (m - 1)/(m + 1), |f| <= 0.1716, by its series to f^25 (truncation < 1e-19). About 1 ulp.
double det_log(double x) {
  int e = 0;
  double m = std::frexp(x, &e);  // m in [1/2, 1)
  if (m < kSqrtHalf) {
    m *= 2.0;
    --e;
  }
  const double f = (m - 1.0) / (m + 1.0);  // m - 1 exact (Sterbenz)
  const double s = f * f;
  double poly = 1.0 / 25.0;
  for (int j = 11; j >= 0; --j) poly = poly * s + 1.0 / (2 * j + 1);
  const double de = e;
  return de * kLn2Hi + (de * kLn2Lo + 2.0 * f * poly);
}

// phi(t) = e^(-t^2/2) / sqrt(2 pi), t >= 0, with t = th + tl, th = t rounded down to 1/16:
// t^2 = th^2 + (t - th)(t + th), th^2 exact, so the rounding of t^2 (relative 1e-16, i.e. an
// absolute error growing with t^2 in the exponent) does not reach the tail.
double phi_pos(double t) {
  if (t > 40.0) return 0.0;  // e^-800 underflows
  const double th = std::floor(t * 16.0) / 16.0;
  const double tl = t - th;  // exact
  return kInvSqrt2Pi * det_exp(-0.5 * th * th) * det_exp(-0.5 * tl * (t + th));
}

// Phi(t) - 1/2 = phi(t) S(t), S = t (1 + t^2/3 (1 + t^2/5 (1 + ...))) (Marsaglia 2004), for
// 0 <= t < 1; 30 terms: t^60/(61!!) is negligible there.
double central_part(double t) {
  const double t2 = t * t;
  double s = 1.0;
  for (int k = 30; k >= 1; --k) s = 1.0 + s * t2 / (2 * k + 1);
  return phi_pos(t) * (t * s);
}

constexpr double kSeriesLimit = 0.7;  // below it 1/2 - central_part, above the continued fraction

// Upper tail Q(t) = 1 - Phi(t) for t >= 0. Measured against a long-double erfc: relative error
// below 6e-16 down to Q = 1e-300 (below that phi is subnormal).
double upper_tail(double t) {
  // Q >= 0.24 below kSeriesLimit, so the subtraction costs at most a few ulp.
  if (t < kSeriesLimit) return 0.5 - central_part(t);
  if (t > 40.0) return 0.0;
  // Q = phi(t) / (t + 1/(t + 2/(t + 3/(t + ...)))), evaluated from the back; the number of
  // terms (at most 938) keeps the truncation below 1e-16 relative.
  const int terms = 20 + static_cast<int>(450.0 / (t * t));
  double f = t;
  for (int k = terms; k >= 1; --k) f = t + k / f;
  return phi_pos(t) / f;
}

// Acklam's rational approximation of Phi^-1(p) for 0 < p <= 1/2 (relative error 1.15e-9).
double acklam_lower(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * det_log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double q = p - 0.5;
  const double r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// ---------------------------------------------------------------------------------------------
// Resampling

// High and low words of the 128-bit product a * b.
inline void mul_64x64(std::uint64_t a, std::uint64_t b, std::uint64_t& hi, std::uint64_t& lo) {
#if defined(__SIZEOF_INT128__)
  __extension__ using u128 = unsigned __int128;
  const u128 p = static_cast<u128>(a) * b;
  hi = static_cast<std::uint64_t>(p >> 64);
  lo = static_cast<std::uint64_t>(p);
#else
  const std::uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
  const std::uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const std::uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
  hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
  lo = a * b;
#endif
}

// Uniform index in [0, n) from g (n >= 1), Lemire's method as in stats.hpp.
class IndexDraw {
 public:
  explicit IndexDraw(std::uint64_t n) : n_(n), threshold_((0 - n) % n) {}
  std::size_t operator()(std::mt19937_64& g) const {
    std::uint64_t hi = 0, lo = 0;
    mul_64x64(g(), n_, hi, lo);
    while (lo < threshold_) mul_64x64(g(), n_, hi, lo);  // rare: probability (2^64 mod n)/2^64
    return static_cast<std::size_t>(hi);
  }

 private:
  std::uint64_t n_;
  std::uint64_t threshold_;  // 2^64 mod n
};

void check_finite(std::span<const double> x, const char* what) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw std::invalid_argument(std::string(what) + ": value " + std::to_string(i) +
                                  " is not finite (drop failed runs before computing statistics)");
}

void check_options(int resamples, double level, const char* what) {
  if (resamples < 1)
    throw std::invalid_argument(std::string(what) + ": resamples must be >= 1, got " +
                                std::to_string(resamples));
  if (!(level > 0.0 && level < 1.0))
    throw std::invalid_argument(std::string(what) +
                                ": level must lie strictly between 0 and 1, got " +
                                std::to_string(level));
}

std::vector<double> resample_means(std::span<const double> x, std::uint64_t seed, int resamples) {
  std::vector<double> means(static_cast<std::size_t>(resamples));
  const std::size_t n = x.size();
  if (n == 0) return {};
  std::mt19937_64 g(seed);
  const IndexDraw draw(n);
  const double dn = static_cast<double>(n);
  for (double& m : means) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += x[draw(g)];
    m = s / dn;
  }
  return means;
}

// numpy.percentile's default ('linear') of the sorted values s at fraction q in [0, 1].
double percentile_sorted(const std::vector<double>& s, double q) {
  if (std::isnan(q)) return kNaN;
  const double h = q * static_cast<double>(s.size() - 1);
  const double jf = std::floor(h);
  const auto j = static_cast<std::size_t>(jf);
  if (j + 1 >= s.size()) return s.back();
  const double g = h - jf;
  const double lo = s[j], hi = s[j + 1];
  const double diff = hi - lo;
  return g >= 0.5 ? hi - diff * (1.0 - g) : lo + diff * g;
}

// describe() without the argument checks; x finite.
Describe describe_unchecked(std::span<const double> x, std::uint64_t seed, int resamples,
                            double level) {
  Describe r;
  const std::size_t n = x.size();
  r.n = n;
  if (n == 0) return r;
  if (n == 1) {
    r.mean = r.median = x[0];
    return r;
  }
  if (std::all_of(x.begin(), x.end(), [&](double v) { return v == x[0]; })) {
    r.mean = r.median = r.ci_lo = r.ci_hi = x[0];
    r.std = 0.0;
    return r;
  }
  const double dn = static_cast<double>(n);
  double sum = 0.0;
  for (double v : x) sum += v;
  const double mean = sum / dn;
  double m2 = 0.0, m3 = 0.0;  // sums of the squared and cubed deviations
  for (double v : x) {
    const double u = v - mean;
    const double u2 = u * u;
    m2 += u2;
    m3 += u2 * u;
  }
  r.mean = mean;
  r.std = std::sqrt(m2 / (dn - 1.0));

  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  r.median = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);

  // BCa interval of the mean.
  std::vector<double> boot = resample_means(x, seed, resamples);
  std::size_t below = 0, at_or_below = 0;
  for (double m : boot) {
    below += m < mean ? 1 : 0;
    at_or_below += m <= mean ? 1 : 0;
  }
  const double frac =
      static_cast<double>(below + at_or_below) / (2.0 * static_cast<double>(resamples));
  if (frac <= 0.0 || frac >= 1.0) return r;  // z0 infinite: CI NaN
  const double z0 = normal_quantile(frac);
  const double a = m3 / (6.0 * m2 * std::sqrt(m2));
  const double alpha = (1.0 - level) / 2.0;
  const double z_alpha = normal_quantile(alpha);
  const double num1 = z0 + z_alpha;
  const double num2 = z0 - z_alpha;
  const double alpha_1 = normal_cdf(z0 + num1 / (1.0 - a * num1));
  const double alpha_2 = normal_cdf(z0 + num2 / (1.0 - a * num2));
  std::sort(boot.begin(), boot.end());
  r.ci_lo = percentile_sorted(boot, alpha_1);
  r.ci_hi = percentile_sorted(boot, alpha_2);
  return r;
}

double wilcoxon_unchecked(std::span<const double> d) {
  std::vector<double> nz;  // the non-zero differences, by |d|
  nz.reserve(d.size());
  for (double v : d)
    if (v != 0.0) nz.push_back(v);
  const std::size_t m = nz.size();
  if (m == 0) return 1.0;
  std::sort(nz.begin(), nz.end(), [](double p, double q) { return std::fabs(p) < std::fabs(q); });

  // W = sum of the (average) ranks of the positive differences; tie groups for the variance.
  double w = 0.0;
  double tie_term = 0.0;  // sum of t^3 - t over the tie groups
  bool ties = false;
  for (std::size_t i = 0; i < m;) {
    std::size_t j = i + 1;
    while (j < m && std::fabs(nz[j]) == std::fabs(nz[i])) ++j;
    const double t = static_cast<double>(j - i);
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k)
      if (nz[k] > 0.0) w += rank;
    if (j - i > 1) {
      ties = true;
      tie_term += t * t * t - t;
    }
    i = j;
  }

  const double dm = static_cast<double>(m);
  if (!ties && m <= 50) {
    // counts[s] = number of subsets of the ranks 1..m with sum s (exact: < 2^50).
    const std::size_t total = m * (m + 1) / 2;
    std::vector<std::uint64_t> counts(total + 1, 0);
    counts[0] = 1;
    for (std::size_t rank = 1; rank <= m; ++rank)
      for (std::size_t s = rank * (rank + 1) / 2; s >= rank; --s) counts[s] += counts[s - rank];
    const auto wi = static_cast<std::size_t>(w);
    std::uint64_t le = 0, ge = 0;
    for (std::size_t s = 0; s <= total; ++s) {
      if (s <= wi) le += counts[s];
      if (s >= wi) ge += counts[s];
    }
    const double p = 2.0 * std::ldexp(static_cast<double>(std::min(le, ge)), -static_cast<int>(m));
    return std::min(1.0, p);
  }
  const double mean_w = dm * (dm + 1.0) / 4.0;
  const double var_w = dm * (dm + 1.0) * (2.0 * dm + 1.0) / 24.0 - tie_term / 48.0;
  const double z = std::max(std::fabs(w - mean_w) - 0.5, 0.0) / std::sqrt(var_w);
  return std::min(1.0, 2.0 * normal_sf(z));
}

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

double normal_sf(double x) {
  if (std::isnan(x)) return x;
  return x >= 0.0 ? upper_tail(x) : 1.0 - upper_tail(-x);
}

double normal_cdf(double x) {
  if (std::isnan(x)) return x;
  return x <= 0.0 ? upper_tail(-x) : 1.0 - upper_tail(x);
}

double normal_quantile(double p) {
  if (!(p >= 0.0 && p <= 1.0)) return kNaN;
  if (p == 0.0) return -kInf;
  if (p == 1.0) return kInf;
  if (p == 0.5) return 0.0;
  if (p > 0.5) return -normal_quantile(1.0 - p);  // 1 - p exact for p >= 1/2
  double x = acklam_lower(p);                     // x < 0
  const double density = phi_pos(-x);
  if (density < 1e-300) return x;  // so far out that the refinement would lose itself
  // Halley: e = Phi(x) - p, u = e / phi(x), x <- x - u / (1 + x u / 2). Near p = 1/2 the
  // difference is formed as (1/2 - p) - (1/2 - Phi(x)), both parts accurate (1/2 - p exact for
  // p >= 1/4), so that a small x keeps its relative accuracy.
  const double t = -x;
  const double e = p >= 0.25 && t < 1.0 ? (0.5 - p) - central_part(t) : upper_tail(t) - p;
  const double u = e / density;
  x -= u / (1.0 + 0.5 * x * u);
  return x;
}

std::vector<double> bootstrap_means(std::span<const double> x, std::uint64_t seed, int resamples) {
  if (resamples < 1)
    throw std::invalid_argument("bootstrap_means: resamples must be >= 1, got " +
                                std::to_string(resamples));
  check_finite(x, "bootstrap_means");
  return resample_means(x, seed, resamples);
}

Describe describe(std::span<const double> x, std::uint64_t seed, int resamples, double level) {
  check_options(resamples, level, "describe");
  check_finite(x, "describe");
  return describe_unchecked(x, seed, resamples, level);
}

PairedDiff paired(std::span<const double> a, std::span<const double> b, std::uint64_t seed,
                  int resamples, double level) {
  if (a.size() != b.size())
    throw std::invalid_argument("paired: the arms differ in size (" + std::to_string(a.size()) +
                                " vs " + std::to_string(b.size()) +
                                " replicates); pair the replicates before comparing");
  check_options(resamples, level, "paired");
  check_finite(a, "paired (arm)");
  check_finite(b, "paired (baseline)");
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  check_finite(d, "paired (difference)");
  PairedDiff r;
  r.n = d.size();
  if (d.empty()) return r;
  const Describe s = describe_unchecked(d, seed, resamples, level);
  r.mean_diff = s.mean;
  r.ci_lo = s.ci_lo;
  r.ci_hi = s.ci_hi;
  r.p_value = wilcoxon_unchecked(d);
  return r;
}

double wilcoxon_signed_rank_p(std::span<const double> d) {
  check_finite(d, "wilcoxon_signed_rank_p");
  return wilcoxon_unchecked(d);
}

std::uint64_t derive_seed(std::uint64_t seed, std::string_view label) {
  return splitmix64(splitmix64(seed) ^ fnv1a64(label));
}

}  // namespace evgrid::study
