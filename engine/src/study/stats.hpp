// The statistics of `evgrid study` (Monte Carlo runs and controller comparisons): per arm and
// metric a description of the replicates (n, mean, standard deviation, median and the 95 % BCa
// bootstrap confidence interval of the mean), and per arm against a baseline arm the paired
// differences of the same replicates (mean difference, its BCa interval and a two-sided Wilcoxon
// signed-rank p-value).
//
// This header is the manual. Every result is in the units of the input (a p-value and a
// probability have none).
//
// Determinism. For a given input, seed, resample count and level every result is the same
// bit for bit on every machine with IEEE-754 binary64 arithmetic:
//  - the only random generator is std::mt19937_64, which the C++ standard specifies completely
//    (the constructor from one 64-bit seed included); indices are drawn from its raw output by
//    the mapping written out at bootstrap_means() -- no std::*_distribution, whose algorithms are
//    the library's choice;
//  - every sum runs in a fixed order (index order, or draw order within a resample);
//  - no function of the C/C++ math library whose accuracy the standard leaves open is used: the
//    normal CDF and quantile, and the exponential and logarithm inside them, are built here from
//    +, -, *, /, std::sqrt (all correctly rounded under IEEE 754) and the exact std::floor,
//    std::frexp and std::ldexp. A different libm therefore cannot move a bit.
//  - stats.cpp switches off floating-point contraction (fused multiply-add) for itself, since
//    GCC contracts by default in C++ wherever the target has FMA (e.g. aarch64, -march=native);
//    checked: GCC 12 emits no FMA for it even with -march=native or -ffp-contract=fast, clang 14
//    none with -mfma (but an explicit -ffp-contract=fast overrides clang's pragma).
//    Anything that breaks IEEE semantics (-ffast-math, x87 excess precision) voids the promise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

namespace evgrid::study {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Default number of bootstrap resamples, and the default confidence level.
inline constexpr int kDefaultResamples = 10000;
inline constexpr double kDefaultLevel = 0.95;

// ---------------------------------------------------------------------------------------------
// Description of one sample

/// What describe() reports of a sample x_1..x_n. NaN wherever a value is undefined (see
/// describe()).
struct Describe {
  std::size_t n = 0;     ///< number of values
  double mean = kNaN;    ///< (x_1 + ... + x_n) / n, summed in index order
  double std = kNaN;     ///< sample standard deviation, sqrt(sum (x_i - mean)^2 / (n - 1))
  double median = kNaN;  ///< middle sorted value; for even n 0.5 (the two middle ones' sum)
  double ci_lo = kNaN;   ///< lower end of the BCa bootstrap confidence interval of the mean
  double ci_hi = kNaN;   ///< upper end of it
};

/// Describes the sample `x` (each value one replicate of one metric of one arm).
///
/// mean, std (divisor n - 1, two passes: the mean first, then the squared deviations from it,
/// both summed in index order), median (of a sorted copy). The confidence interval at `level`
/// is the BCa bootstrap interval of the mean (Efron 1987; the default method 'BCa' of
/// scipy.stats.bootstrap), from `resamples` resamples drawn with `seed` (bootstrap_means()):
///   theta   = the sample mean, theta*_b the mean of resample b (b = 1..B, B = resamples);
///   z0      = Phi^-1( (#{theta*_b < theta} + #{theta*_b <= theta}) / (2 B) ), i.e. resampled
///             means exactly equal to theta count one half (scipy's percentileofscore 'mean');
///   a       = the jackknife acceleration sum U_i^3 / (6 (sum U_i^2)^(3/2)) with
///             U_i = (n-1)(mean of the leave-one-out means - leave-one-out mean i), which for
///             the mean is exactly x_i - theta; computed in that closed form;
///   z_a     = Phi^-1((1 - level) / 2);
///   alpha_1 = Phi(z0 + (z0 + z_a) / (1 - a (z0 + z_a))),
///   alpha_2 = Phi(z0 + (z0 - z_a) / (1 - a (z0 - z_a)));
///   ci_lo/ci_hi = the alpha_1 / alpha_2 quantiles of theta*_1..theta*_B, by linear
///             interpolation between order statistics as numpy.percentile's default: with the
///             sorted means s_0 <= ... <= s_(B-1) and h = alpha (B - 1), j = floor(h),
///             g = h - j, the value s_j + g (s_(j+1) - s_j) (s_j - (1-g)(s_(j+1) - s_j) from
///             the upper neighbour when g >= 0.5, as numpy).
/// Degenerate samples (no resampling is done for the first three):
///   n = 0                 -> n = 0, everything else NaN;
///   n = 1                 -> mean = median = x_1, std NaN, CI NaN;
///   all values equal (exact equality), n >= 2 -> mean = median = x_1 exactly, std = 0,
///                            CI = [x_1, x_1];
///   every resampled mean strictly on one side of theta (z0 = -inf or +inf; in practice only
///   with very few resamples) -> CI NaN, the rest as usual.
/// As in scipy there is no guard on 1 - a (z0 +- z_a) <= 0; for the mean |a| < 1/6, so that
/// would need |z0 +- z_a| > 6.
/// Throws std::invalid_argument if a value is not finite (NaN or infinite: the caller drops
/// failed runs first), if resamples < 1, or unless 0 < level < 1.
/// Cost: n B index draws and a sort of B means. n = 50, B = 10000: 4.2 ms of CPU on the 2-core
/// development VM, 2.9 ms of which is mt19937_64 itself (5.8 ns per output there).
Describe describe(std::span<const double> x, std::uint64_t seed, int resamples = kDefaultResamples,
                  double level = kDefaultLevel);

/// The B = `resamples` bootstrap means of `x` that describe() and paired() use, in resample
/// order, exactly as drawn from `seed`:
///   the generator is std::mt19937_64 g(seed); resample b = 0..B-1 draws n indices in turn and
///   its mean is (((x[i_1] + x[i_2]) + ...) + x[i_n]) / n, summed in draw order;
///   an index in [0, n) comes from raw 64-bit outputs r of g by Lemire's multiply-shift with
///   rejection: with the 128-bit product r * n, r is rejected (and the next output drawn) while
///   (r * n mod 2^64) < (2^64 mod n); otherwise the index is floor(r * n / 2^64). Every index
///   is then exactly equally likely.
/// Empty `x` -> empty result. Throws std::invalid_argument if resamples < 1 or a value is not
/// finite.
std::vector<double> bootstrap_means(std::span<const double> x, std::uint64_t seed,
                                    int resamples = kDefaultResamples);

// ---------------------------------------------------------------------------------------------
// Paired comparison against a baseline

/// What paired() reports of the paired differences d_i = a_i - b_i.
struct PairedDiff {
  std::size_t n = 0;        ///< number of pairs (zero differences included)
  double mean_diff = kNaN;  ///< mean of the d_i (summed in index order); equals mean(a) - mean(b)
                            ///< up to rounding
  double ci_lo = kNaN;      ///< BCa bootstrap confidence interval of the mean difference
  double ci_hi = kNaN;      ///< (as describe() on the d_i)
  double p_value = kNaN;    ///< two-sided Wilcoxon signed-rank p-value of the d_i
                            ///< (wilcoxon_signed_rank_p)
};

/// Compares arm `a` with the baseline arm `b` over the same replicates: a[i] and b[i] must come
/// from the same replicate (same seed / scenario draw). With d_i = a_i - b_i (in index order):
/// mean_diff, ci_lo and ci_hi are describe(d, seed, resamples, level)'s mean and CI (with its
/// degenerate cases: one pair -> CI NaN; all d_i equal -> CI = [d, d]), p_value is
/// wilcoxon_signed_rank_p(d). n = 0 -> everything NaN (p_value too), n = 0.
/// Throws std::invalid_argument if a and b differ in size, if a value of either is not finite
/// (drop the replicates where either run failed before calling; a difference of two finite
/// values that overflows is rejected likewise), if resamples < 1 or unless 0 < level < 1.
PairedDiff paired(std::span<const double> a, std::span<const double> b, std::uint64_t seed,
                  int resamples = kDefaultResamples, double level = kDefaultLevel);

/// Two-sided p-value of the Wilcoxon signed-rank test of the differences `d` (H0: distribution
/// symmetric about 0), as scipy.stats.wilcoxon with zero_method='wilcox':
///  - differences exactly 0 are dropped; m = the number of the others;
///  - the |d_i| are ranked 1..m, tied values (exact equality, no tolerance) getting the average
///    of their ranks; W = the sum of the ranks of the positive d_i;
///  - if m <= 50 and no two |d_i| are equal: exact p = min(1, 2 min(P(W <= w), P(W >= w))) under
///    H0 (every sign assignment equally likely), the distribution of W counted by dynamic
///    programming over the ranks 1..m (counts are exact integers; m <= 50 keeps them < 2^53);
///  - otherwise the normal approximation: mean m(m+1)/4, variance
///    m(m+1)(2m+1)/24 - sum over tie groups of (t^3 - t)/48 (t = group size), continuity
///    correction 0.5: z = max(|W - m(m+1)/4| - 0.5, 0) / sqrt(variance), p = 2 (1 - Phi(z))
///    (computed as the upper tail, so small p keep their relative accuracy). (scipy's default is
///    correction=False; with correction=True it differs from this only when |W - mean| < 0.5,
///    where this gives 1.)
///  - m = 0 (empty `d` or all differences zero) -> p = 1.
/// Zeros are dropped before the exact test is chosen (scipy's method='auto' instead uses the
/// approximation whenever there are zeros).
/// Throws std::invalid_argument if a value is not finite.
double wilcoxon_signed_rank_p(std::span<const double> d);

// ---------------------------------------------------------------------------------------------
// Seeds

/// A seed for one arm / metric derived from the study's seed, stable across machines, builds and
/// releases: splitmix64(splitmix64(seed) ^ fnv1a64(label)), where fnv1a64 is 64-bit FNV-1a over
/// the bytes of `label` (offset basis 0xcbf29ce484222325, prime 0x100000001b3) and splitmix64(z)
/// is Vigna's finaliser of z + 0x9e3779b97f4a7c15 (the first output of a SplitMix64 generator in
/// state z). Use e.g. derive_seed(study_seed, arm + "/" + metric) so that every arm and metric
/// resamples independently and adding an arm moves nobody else's interval.
std::uint64_t derive_seed(std::uint64_t seed, std::string_view label);

// ---------------------------------------------------------------------------------------------
// The standard normal distribution (used by the above, exposed for tests and reports)

/// Phi(x), the standard normal CDF. Relative error below 1e-15 where Phi(x) >= 1e-300 (measured
/// against a long-double erfc: at most 9.2e-16; the lower tail keeps its relative accuracy, for
/// x > 0 it is 1 - Phi(-x), accurate in absolute terms); below 1e-300 the density is subnormal
/// and the accuracy degrades to 0 at x < -40. -inf -> 0, +inf -> 1, NaN -> NaN.
/// Method: with t = |x|, for t < 0.7 1/2 - phi(t) (t + t^3/3 + t^5/(3*5) + ...) (Marsaglia
/// 2004), else the tail phi(t) / (t + 1/(t + 2/(t + 3/(t + ...)))) (Laplace's continued
/// fraction, evaluated backwards with 20 + floor(450 / t^2) terms); phi(t) = exp(-t^2/2)/sqrt(2 pi)
/// with t^2 split so that its rounding does not reach the tail.
double normal_cdf(double x);

/// Upper tail 1 - Phi(x) with the relative accuracy of normal_cdf(-x).
double normal_sf(double x);

/// Phi^-1(p), the standard normal quantile: Acklam's rational approximation (relative error
/// 1.15e-9) refined by one Halley step on normal_cdf (near p = 1/2 with the difference
/// Phi(x) - p formed without cancellation); relative error below 1e-15 (measured: 6e-16) for
/// 1e-300 <= p < 1; where the density at the result is below 1e-300 (p < ~1e-300), Acklam's
/// value unrefined. Antisymmetric by construction: for p > 1/2 it is -Phi^-1(1 - p) (1 - p
/// exact). 0 -> -inf, 1 -> +inf, p outside [0, 1] or NaN -> NaN.
double normal_quantile(double p);

}  // namespace evgrid::study
