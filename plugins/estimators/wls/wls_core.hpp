// The three-phase AC state estimator behind the `wls` and `kalman` estimator plugins: weighted
// least squares over every node voltage of the grid (rectangular coordinates, per unit of each
// node's base) from the site's measurement channels (evgrid/network_model.hpp), with the
// zero-injection nodes as exact equality constraints, bad-data detection by the largest
// normalized residual, and, for `kalman`, a discrete Kalman filter (random-walk process model)
// whose prior enters the same solve.
//
// Measurement model. Voltage and current phasors are linear in the state (V_i = base_i u_i,
// I = sum_j y_tj V_j). Power channels are not: S_i = -V_i conj((Y V)_i), load convention; they make
// the solve a Gauss-Newton iteration. Each real and imaginary part of a reading z is weighted by
// 1 / sigma^2 with sigma = std_rel |z| + std_abs (MeasurementChannel).
//
// Solve. The zero-injection rows C x = 0 hold exactly: the state is x = N xi with N an
// orthonormal basis of C's null space (computed once), so no huge weight spoils the
// conditioning. With h(x) the measurement functions, H their Jacobian, W the weights and
// (kalman) a prior xi- with covariance P- (the last posterior plus the process noise),
//     (N'H'WHN + P-^-1) dxi = N'H'W (z - h(x)) + P-^-1 (xi- - xi),
// solved by Cholesky. G^-1 = (N'H'WHN + P-^-1)^-1 is the covariance of xi (kalman's posterior);
// the residual covariance is Omega = R - HN G^-1 N'H'.
//
// Bad data. After a solve, the normalized residual of each part is |r_i| / sqrt(Omega_ii); the
// channel with the largest one above `lnr_threshold` is removed and the state solved again, up
// to `max_removals` times per step. Critical measurements (Omega_ii ~ 0: their residual is zero
// whatever their error) are never flagged; a removal that would make the grid unobservable is
// undone and ends the search.
//
// Observability. The constructor refuses (std::invalid_argument, naming up to five nodes) a
// channel set that leaves part of the state undetermined: every node must be reached from a
// voltage or current phasor or a power channel through the network and the zero-injection
// nodes, and at least one voltage phasor must fix the angle reference.
//
// Size. Dense linear algebra: the cost of a step grows with the cube of the state's size
// (2 nodes - 2 zero-injection nodes) and the number of channels; meant for the campus and LV
// feeders of evgrid's scenarios (benchmarks/README.md has the ELL figure). The constructor
// refuses a grid above max_nodes (default 1500).
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <evgrid/network_model.hpp>

namespace evgrid::wls {

struct Options {
  double lnr_threshold = 4.0;   ///< normalized-residual threshold for bad data
  int max_removals = 3;         ///< channels removed per step at most
  int max_iterations = 10;      ///< Gauss-Newton iterations (1 suffices without power channels)
  double tolerance_pu = 1e-9;   ///< stop when the largest state change is below this
  bool kalman = false;          ///< discrete Kalman filter over the WLS (random-walk model)
  double process_std_pu = 0.005;///< kalman: std of each state part's change per step, pu
  std::size_t max_nodes = 1500;
};

struct StepReport {
  int iterations = 0;
  std::vector<int> removed;     ///< channels flagged as bad data this step (indices)
  double max_normalized_residual = 0.0;  ///< of the final solve, over the kept channels
  double objective = 0.0;       ///< weighted residual sum of squares of the final solve
};

class StateEstimator {
 public:
  /// Throws std::invalid_argument for an unobservable channel set or a grid above max_nodes.
  StateEstimator(const NetworkModel& net, std::span<const MeasurementChannel> channels, Options options);

  /// Estimates the state from one set of readings (same order as the channels), V, A, kVA.
  /// Returns the node voltages, V (NetworkModel order).
  const std::vector<std::complex<double>>& estimate(std::span<const std::complex<double>> readings);

  /// GCP power (kVA, load convention: > 0 import) and the voltage magnitude (pu) of a node, at
  /// the last estimate.
  std::complex<double> gcp_power_kva() const;
  double node_pu(int node) const;
  const StepReport& report() const { return report_; }
  /// Standard deviation of the real and imaginary part of each node voltage's estimate, pu
  /// (the diagonal of the estimate's covariance), at the last estimate.
  std::vector<double> node_std_pu() const;

 private:
  void linearize(const Eigen::VectorXd& x, std::span<const std::complex<double>> z, Eigen::MatrixXd& H,
                 Eigen::VectorXd& r, Eigen::VectorXd& sigma) const;
  bool solve(std::span<const std::complex<double>> z);
  void check_observable();

  const NetworkModel& net_;
  std::vector<MeasurementChannel> ch_;
  Options opt_;
  std::size_t n_ = 0;                  // nodes
  std::vector<double> base_;           // per node, V
  Eigen::MatrixXd C_;                  // zero-injection rows (2 per node), scaled
  Eigen::MatrixXd N_;                  // orthonormal null space of C_: x = N xi
  std::vector<std::vector<std::pair<int, std::complex<double>>>> y_rows_;  // Y row per node, V-base scaled
  std::vector<bool> active_;
  Eigen::VectorXd x_;                  // [Re u; Im u]
  Eigen::MatrixXd Hn_, Ginv_;          // last solve: H N over the kept channels, (N'H'WHN + prior)^-1
  Eigen::VectorXd r_, sigma_;          // last solve: residuals and sigmas of the kept parts
  Eigen::MatrixXd P_;                  // kalman: posterior covariance of xi
  bool has_prior_ = false;
  std::vector<std::complex<double>> v_;
  StepReport report_;
};

}  // namespace evgrid::wls
