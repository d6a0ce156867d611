// The WLS / Kalman state estimator (see wls_core.hpp).
#include "wls_core.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace evgrid::wls {

namespace {
using Cx = std::complex<double>;
using Kind = MeasurementChannel::Kind;
}  // namespace

StateEstimator::StateEstimator(const NetworkModel& net, std::span<const MeasurementChannel> channels, Options options)
    : net_(net), ch_(channels.begin(), channels.end()), opt_(options) {
  n_ = net.nodes.size();
  if (n_ == 0) throw std::invalid_argument("the grid has no nodes");
  if (n_ > opt_.max_nodes)
    throw std::invalid_argument("the grid has " + std::to_string(n_) + " nodes; this dense estimator takes at most " +
                                std::to_string(opt_.max_nodes) + " (parameter max_nodes)");
  if (ch_.empty())
    throw std::invalid_argument("the scenario declares no measurement channels; expected a [measurements] table with pmu_buses");
  base_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) base_[i] = net.nodes[i].base_volts;
  y_rows_.assign(n_, {});
  for (const auto& e : net.y) y_rows_[static_cast<std::size_t>(e.row)].push_back({e.col, e.y * base_[static_cast<std::size_t>(e.col)]});
  for (int s : net.source_nodes)
    if (s >= 0)
      for (std::size_t d = 0; d < net.device_nodes.size(); ++d)
        for (int x : net.device_nodes[d])
          if (x == s)
            throw std::invalid_argument("device " + std::to_string(d) + " is at the source (GCP) bus " + net.nodes[static_cast<std::size_t>(s)].bus +
                                        "; the estimator cannot tell its power from the GCP's");
  // Zero-injection rows, each scaled to a largest coefficient of 1.
  std::vector<std::size_t> zi;
  for (std::size_t i = 0; i < n_; ++i)
    if (net.nodes[i].zero_injection) zi.push_back(i);
  C_ = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(2 * zi.size()), static_cast<Eigen::Index>(2 * n_));
  for (std::size_t k = 0; k < zi.size(); ++k) {
    double m = 0;
    for (const auto& [j, a] : y_rows_[zi[k]]) m = std::max(m, std::abs(a));
    if (m == 0) m = 1;
    for (const auto& [j, a0] : y_rows_[zi[k]]) {
      const Cx a = a0 / m;
      const auto r = static_cast<Eigen::Index>(2 * k), jr = static_cast<Eigen::Index>(j), ji = static_cast<Eigen::Index>(n_ + static_cast<std::size_t>(j));
      C_(r, jr) += a.real();
      C_(r, ji) -= a.imag();
      C_(r + 1, jr) += a.imag();
      C_(r + 1, ji) += a.real();
    }
  }
  for (const auto& c : ch_) {
    const bool node_kind = c.kind == Kind::Voltage || c.kind == Kind::Power;
    if (node_kind && (c.node < 0 || static_cast<std::size_t>(c.node) >= n_))
      throw std::invalid_argument("channel " + c.name + ": node out of range");
    if (c.kind == Kind::Current && (c.branch < 0 || static_cast<std::size_t>(c.branch) >= net.branches.size() || c.terminal < 0 ||
                                    static_cast<std::size_t>(c.terminal) >= net.branches[static_cast<std::size_t>(c.branch)].terminals.size()))
      throw std::invalid_argument("channel " + c.name + ": branch or terminal out of range");
  }
  active_.assign(ch_.size(), true);
  // Flat start: 1 pu at the phase angle of each node number, in the source's reference.
  x_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * n_));
  for (std::size_t i = 0; i < n_; ++i) {
    const int num = net.nodes[i].number;
    const double ang = num == 2 ? -2.0 * std::numbers::pi / 3 : num == 3 ? 2.0 * std::numbers::pi / 3 : 0.0;
    const double mag = num >= 1 && num <= 3 ? 1.0 : 0.0;
    x_(static_cast<Eigen::Index>(i)) = mag * std::cos(ang);
    x_(static_cast<Eigen::Index>(n_ + i)) = mag * std::sin(ang);
  }
  // Null space of the zero-injection rows (orthonormal): x = N xi satisfies them exactly.
  if (C_.rows() > 0) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(C_.transpose());
    qr.setThreshold(1e-12);
    const Eigen::Index rank = qr.rank();
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(C_.cols(), C_.cols());
    N_ = Q.rightCols(C_.cols() - rank);
  } else {
    N_ = Eigen::MatrixXd::Identity(C_.cols(), C_.cols());
  }
  x_ = N_ * (N_.transpose() * x_);
  check_observable();
  v_.resize(n_);
}

void StateEstimator::linearize(const Eigen::VectorXd& x, std::span<const std::complex<double>> z, Eigen::MatrixXd& H,
                               Eigen::VectorXd& r, Eigen::VectorXd& sigma) const {
  std::size_t rows = 0;
  for (std::size_t c = 0; c < ch_.size(); ++c) rows += active_[c] ? 2 : 0;
  const auto n2 = static_cast<Eigen::Index>(2 * n_);
  H = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows), n2);
  r.resize(static_cast<Eigen::Index>(rows));
  sigma.resize(static_cast<Eigen::Index>(rows));
  auto u = [&](int j) { return Cx(x(j), x(static_cast<Eigen::Index>(n_) + j)); };
  // d(a u_j): Re += Re a dr - Im a di; Im += Im a dr + Re a di
  auto add_lin = [&](Eigen::Index row, int j, Cx a) {
    const auto jr = static_cast<Eigen::Index>(j), ji = static_cast<Eigen::Index>(n_) + j;
    H(row, jr) += a.real();
    H(row, ji) -= a.imag();
    H(row + 1, jr) += a.imag();
    H(row + 1, ji) += a.real();
  };
  // d(a conj(u_j)): Re += Re a dr + Im a di; Im += Im a dr - Re a di
  auto add_conj = [&](Eigen::Index row, int j, Cx a) {
    const auto jr = static_cast<Eigen::Index>(j), ji = static_cast<Eigen::Index>(n_) + j;
    H(row, jr) += a.real();
    H(row, ji) += a.imag();
    H(row + 1, jr) += a.imag();
    H(row + 1, ji) -= a.real();
  };
  Eigen::Index row = 0;
  for (std::size_t c = 0; c < ch_.size(); ++c) {
    if (!active_[c]) continue;
    const MeasurementChannel& m = ch_[c];
    Cx h{};
    switch (m.kind) {
      case Kind::Voltage: {
        const double b = base_[static_cast<std::size_t>(m.node)];
        h = b * u(m.node);
        add_lin(row, m.node, Cx(b, 0));
        break;
      }
      case Kind::Current: {
        const auto& br = net_.branches[static_cast<std::size_t>(m.branch)];
        const std::size_t k = br.terminals.size(), t = static_cast<std::size_t>(m.terminal);
        for (std::size_t j = 0; j < k; ++j) {
          const int nd = br.terminals[j];
          if (nd < 0) continue;
          const Cx a = br.y[t * k + j] * base_[static_cast<std::size_t>(nd)];
          h += a * u(nd);
          add_lin(row, nd, a);
        }
        break;
      }
      case Kind::Power: {
        // S = -V_i conj(I_i) / 1000, V_i = b_i u_i, I_i = sum_j c_j u_j
        const auto i = static_cast<std::size_t>(m.node);
        const double b = base_[i];
        Cx cur{};
        for (const auto& [j, a] : y_rows_[i]) cur += a * u(j);
        h = -b * u(m.node) * std::conj(cur) / 1000.0;
        add_lin(row, m.node, -b * std::conj(cur) / 1000.0);
        for (const auto& [j, a] : y_rows_[i]) add_conj(row, j, -b * u(m.node) * std::conj(a) / 1000.0);
        break;
      }
    }
    const Cx zc = z[c];
    const double s = m.std_rel * std::abs(zc) + m.std_abs;
    r(row) = zc.real() - h.real();
    r(row + 1) = zc.imag() - h.imag();
    sigma(row) = sigma(row + 1) = s > 0 ? s : 1e-12;
    row += 2;
  }
}

void StateEstimator::check_observable() {
  bool angle_ref = false;
  for (const auto& c : ch_) angle_ref = angle_ref || c.kind == Kind::Voltage;
  if (!angle_ref)
    throw std::invalid_argument("no voltage phasor among the channels: the angle reference is not observable; expected a PMU (pmu_buses)");
  Eigen::MatrixXd H;
  Eigen::VectorXd r, sigma;
  std::vector<std::complex<double>> one(ch_.size(), Cx(1.0, 0.0));
  linearize(x_, one, H, r, sigma);
  Eigen::MatrixXd M = H * N_;
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    const double s = M.row(i).cwiseAbs().maxCoeff();
    if (s > 0) M.row(i) /= s;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M);
  qr.setThreshold(1e-10);
  if (qr.rank() == M.cols()) return;
  // Nodes the kernel reaches: the unobservable part.
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  lu.setThreshold(1e-10);
  const Eigen::MatrixXd ker = N_ * lu.kernel();
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n_ && names.size() < 5; ++i) {
    double w = 0;
    for (Eigen::Index k = 0; k < ker.cols(); ++k)
      w += std::abs(ker(static_cast<Eigen::Index>(i), k)) + std::abs(ker(static_cast<Eigen::Index>(n_ + i), k));
    if (w > 1e-8) names.push_back(net_.nodes[i].bus + "." + static_cast<char>('a' + std::clamp(net_.nodes[i].number, 1, 26) - 1));
  }
  std::string list;
  for (const auto& s : names) list += (list.empty() ? "" : ", ") + s;
  throw std::invalid_argument("the measurement channels do not make the grid observable (rank " + std::to_string(qr.rank()) + " of " +
                              std::to_string(M.cols()) + "); unobservable nodes include " + list +
                              "; expected PMUs or power meters reaching them (measurements.pmu_buses, power_buses)");
}

bool StateEstimator::solve(std::span<const std::complex<double>> z) {
  // In the zero-injection null space: x = N xi (N orthonormal, C N = 0).
  const Eigen::Index m = N_.cols();
  Eigen::MatrixXd H;
  Eigen::VectorXd r, sigma;
  Eigen::VectorXd xi = N_.transpose() * x_;
  const Eigen::VectorXd xi_prior = xi;
  const bool prior = opt_.kalman && has_prior_;
  Eigen::MatrixXd Pinv;
  if (prior) Pinv = (P_ + Eigen::MatrixXd::Identity(m, m) * (opt_.process_std_pu * opt_.process_std_pu)).inverse();
  bool has_power = false;
  for (std::size_t c = 0; c < ch_.size(); ++c) has_power = has_power || (active_[c] && ch_[c].kind == Kind::Power);
  const int iters = has_power ? opt_.max_iterations : 1;
  report_.iterations = 0;
  Eigen::LLT<Eigen::MatrixXd> llt;
  for (int it = 0; it < iters; ++it) {
    linearize(N_ * xi, z, H, r, sigma);
    Hn_ = H * N_;
    const Eigen::VectorXd w = sigma.array().square().inverse();
    Eigen::MatrixXd G = Hn_.transpose() * w.asDiagonal() * Hn_;
    Eigen::VectorXd rhs = Hn_.transpose() * (w.asDiagonal() * r);
    if (prior) {
      G += Pinv;
      rhs += Pinv * (xi_prior - xi);
    }
    llt.compute(G);
    if (llt.info() != Eigen::Success) return false;
    // Unobservable after a removal: G is (numerically) singular.
    const Eigen::VectorXd d = llt.solve(rhs);
    if (!d.allFinite()) return false;
    const auto diag = llt.matrixLLT().diagonal();  // L's diagonal, without forming L
    const double dmin = diag.minCoeff(), dmax = diag.maxCoeff();
    if (!(dmin > 1e-7 * dmax)) return false;
    xi += d;
    ++report_.iterations;
    if (d.cwiseAbs().maxCoeff() < opt_.tolerance_pu) break;
  }
  if (has_power) {  // the Jacobian and weights at the final point
    linearize(N_ * xi, z, H, r, sigma);
    Hn_ = H * N_;
    Eigen::MatrixXd G = Hn_.transpose() * sigma.array().square().inverse().matrix().asDiagonal() * Hn_;
    if (prior) G += Pinv;
    llt.compute(G);
  } else {
    linearize(N_ * xi, z, H, r, sigma);
  }
  r_ = r;
  sigma_ = sigma;
  report_.objective = (r.array() / sigma.array()).square().sum();
  x_ = N_ * xi;
  // The estimate's covariance in xi: G^-1.
  Ginv_ = llt.solve(Eigen::MatrixXd::Identity(m, m));
  return true;
}

const std::vector<std::complex<double>>& StateEstimator::estimate(std::span<const std::complex<double>> z) {
  if (z.size() != ch_.size())
    throw std::invalid_argument("expected " + std::to_string(ch_.size()) + " readings, got " + std::to_string(z.size()));
  for (std::size_t c = 0; c < z.size(); ++c)
    if (!std::isfinite(z[c].real()) || !std::isfinite(z[c].imag()))
      throw std::invalid_argument("reading of channel " + ch_[c].name + " is not finite");
  std::fill(active_.begin(), active_.end(), true);
  report_.removed.clear();
  const Eigen::VectorXd x_prev = x_;
  if (!solve(z)) {
    x_ = x_prev;
    throw std::runtime_error("the estimation system is singular with every channel (a reading made it so)");
  }
  for (int k = 0; k <= opt_.max_removals; ++k) {
    // Normalized residuals over the kept channels' parts: Omega_ii = sigma_i^2 - (Hn G^-1 Hn')_ii.
    double worst = 0;
    int worst_c = -1;
    Eigen::Index row = 0;
    for (std::size_t c = 0; c < ch_.size(); ++c) {
      if (!active_[c]) continue;
      for (int part = 0; part < 2; ++part, ++row) {
        const double s2 = sigma_(row) * sigma_(row);
        const double omega = s2 - Hn_.row(row).dot(Ginv_ * Hn_.row(row).transpose());
        if (omega < 1e-6 * s2) continue;  // critical: its residual says nothing
        const double rn = std::abs(r_(row)) / std::sqrt(omega);
        if (rn > worst) {
          worst = rn;
          worst_c = static_cast<int>(c);
        }
      }
    }
    report_.max_normalized_residual = worst;
    if (worst <= opt_.lnr_threshold || worst_c < 0 || k == opt_.max_removals) break;
    const Eigen::VectorXd x_keep = x_, r_keep = r_, s_keep = sigma_;
    const Eigen::MatrixXd g_keep = Ginv_, h_keep = Hn_;
    const StepReport rep_keep = report_;
    active_[static_cast<std::size_t>(worst_c)] = false;
    x_ = x_prev;
    if (!solve(z)) {  // unobservable without it: keep it, stop
      active_[static_cast<std::size_t>(worst_c)] = true;
      x_ = x_keep;
      r_ = r_keep;
      sigma_ = s_keep;
      Ginv_ = g_keep;
      Hn_ = h_keep;
      report_ = rep_keep;
      break;
    }
    report_.removed.push_back(worst_c);
  }
  if (opt_.kalman) {
    P_ = Ginv_;
    has_prior_ = true;
  }
  for (std::size_t i = 0; i < n_; ++i)
    v_[i] = base_[i] * Cx(x_(static_cast<Eigen::Index>(i)), x_(static_cast<Eigen::Index>(n_ + i)));
  return v_;
}

std::complex<double> StateEstimator::gcp_power_kva() const {
  Cx s{};
  for (int k : net_.source_nodes) {
    if (k < 0) continue;
    Cx cur{};
    for (const auto& [j, a] : y_rows_[static_cast<std::size_t>(k)])
      cur += a * Cx(x_(j), x_(static_cast<Eigen::Index>(n_) + j));
    s += v_[static_cast<std::size_t>(k)] * std::conj(cur);
  }
  return s / 1000.0;
}

double StateEstimator::node_pu(int node) const { return std::abs(v_.at(static_cast<std::size_t>(node))) / base_[static_cast<std::size_t>(node)]; }

std::vector<double> StateEstimator::node_std_pu() const {
  const Eigen::MatrixXd L = N_ * Ginv_.llt().matrixL().toDenseMatrix();  // E = L L'
  std::vector<double> out(n_);
  for (std::size_t i = 0; i < n_; ++i)
    out[i] = std::sqrt(0.5 * (L.row(static_cast<Eigen::Index>(i)).squaredNorm() + L.row(static_cast<Eigen::Index>(n_ + i)).squaredNorm()));
  return out;
}

}  // namespace evgrid::wls
