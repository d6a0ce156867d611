// Estimator plugins `wls` and `kalman` (the same source; kalman/CMakeLists.txt defines
// EVGRID_KALMAN): the three-phase AC state estimate from the site's measurement channels
// (scenario [measurements]), see wls_core.hpp and README.md.
#include <evgrid/sdk.hpp>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "wls_core.hpp"

namespace {

#ifdef EVGRID_KALMAN
constexpr bool kKalman = true;
#else
constexpr bool kKalman = false;
#endif

class Wls final : public evgrid::Estimator {
 public:
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    std::vector<evgrid::ParamSpec> ps = {
        p::number("lnr_threshold", "", 4.0, 2.0, 100.0,
                  "Bad data: a channel whose largest normalized residual exceeds this is removed and the state solved again."),
        p::integer("max_removals", "", 3, 0, 100, "Bad data: channels removed per control step at most."),
        p::integer("max_iterations", "", 10, 1, 100, "Gauss-Newton iterations per solve (power channels make it nonlinear)."),
        p::integer("max_nodes", "", 1500, 1, 20000, "Largest grid (nodes) the dense solve accepts.")};
    if (kKalman)
      ps.push_back(p::number("process_std_pu", "pu", 0.005, 1e-6, 1.0,
                             "Random-walk process model: standard deviation of each node voltage part's change per control step."));
    return ps;
  }
  explicit Wls(const evgrid::ParamSet& ps) {
    opt_.lnr_threshold = ps.number("lnr_threshold");
    opt_.max_removals = static_cast<int>(ps.integer("max_removals"));
    opt_.max_iterations = static_cast<int>(ps.integer("max_iterations"));
    opt_.max_nodes = static_cast<std::size_t>(ps.integer("max_nodes"));
    opt_.kalman = kKalman;
    if (kKalman) opt_.process_std_pu = ps.number("process_std_pu");
  }
  void init(const evgrid::RunInfo& run) override {
    if (run.network == nullptr)
      throw evgrid::Error(std::string(kKalman ? "kalman" : "wls") +
                          ": the grid is the copper plate; a state estimator needs [grid] model = \"file\" and [measurements]");
    net_ = run.network;
    try {
      se_ = std::make_unique<evgrid::wls::StateEstimator>(*run.network, run.channels, opt_);
      se_mean_ = std::make_unique<evgrid::wls::StateEstimator>(*run.network, run.channels, opt_);
    } catch (const std::invalid_argument& e) {
      throw evgrid::Error(std::string(kKalman ? "kalman" : "wls") + ": " + e.what());
    }
  }
  void estimate(const evgrid::Measurements& m, evgrid::GridState& est) override {
    try {
      est.node_v = se_->estimate(m.channels);   // the state now, where the controller decides
      se_mean_->estimate(m.channels_mean);       // the step's mean, for the GCP power over it
    } catch (const std::exception& e) {
      throw evgrid::Error(std::string(kKalman ? "kalman" : "wls") + " at t = " + std::to_string(m.t_s) + " s: " + e.what());
    }
    const std::complex<double> s0 = se_mean_->gcp_power_kva(), s_now = se_->gcp_power_kva();
    est.gcp_p_kw = s0.real();
    est.gcp_q_kvar = s0.imag();
    est.gcp_p_now_kw = s_now.real();
    est.gcp_q_now_kvar = s_now.imag();
    est.device_voltages.resize(net_->device_nodes.size());
    for (std::size_t d = 0; d < net_->device_nodes.size(); ++d) {
      auto& v = est.device_voltages[d].v_pu;
      for (std::size_t ph = 0; ph < 3; ++ph) {
        const int nd = net_->device_nodes[d][ph];
        v[ph] = nd >= 0 ? se_->node_pu(nd) : evgrid::kNaN;
      }
    }
  }

 private:
  evgrid::wls::Options opt_;
  const evgrid::NetworkModel* net_ = nullptr;
  std::unique_ptr<evgrid::wls::StateEstimator> se_, se_mean_;
};

}  // namespace

#ifdef EVGRID_KALMAN
EVGRID_PLUGIN(Wls, estimator, "kalman", "1.0.0",
              "Discrete Kalman filter over the three-phase WLS state estimate (the seed paper's RTSE)")
#else
EVGRID_PLUGIN(Wls, estimator, "wls", "1.0.0",
              "Three-phase AC weighted-least-squares state estimate from PMUs and meters, with bad-data detection")
#endif
