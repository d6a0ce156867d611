// Estimator plugin `noisy`: the true state with Gaussian measurement noise of given standard
// deviations on the GCP powers and the device-bus voltage magnitudes (and one common magnitude
// error on the full state the engine linearizes at), seeded from the run's seed
// (the same scenario and seed give the same noise).
#include <evgrid/io/synthetic.hpp>
#include <evgrid/sdk.hpp>

#include <cmath>

namespace {

class Noisy final : public evgrid::Estimator {
 public:
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {p::number("p_std_kw", "kW", 1.0, 0.0, 1e4, "Standard deviation of the GCP active power error."),
            p::number("q_std_kvar", "kvar", 1.0, 0.0, 1e4, "Standard deviation of the GCP reactive power error."),
            p::number("v_std_pu", "pu", 0.001, 0.0, 0.1, "Standard deviation of the voltage magnitude error.")};
  }
  explicit Noisy(const evgrid::ParamSet& ps)
      : p_std_(ps.number("p_std_kw")), q_std_(ps.number("q_std_kvar")), v_std_(ps.number("v_std_pu")) {}
  void init(const evgrid::RunInfo& run) override { rng_ = evgrid::io::Rng(run.seed); }
  void estimate(const evgrid::Measurements& m, evgrid::GridState& est) override {
    est = m.grid;
    est.gcp_p_kw += p_std_ * rng_.normal();
    est.gcp_q_kvar += q_std_ * rng_.normal();
    est.gcp_p_now_kw += p_std_ * rng_.normal();
    est.gcp_q_now_kvar += q_std_ * rng_.normal();
    for (auto& v : est.device_voltages) {
      for (double& x : v.v_pu) {
        if (std::isfinite(x)) x += v_std_ * rng_.normal();
      }
    }
    // The full state (where the engine linearizes the grid model): the true state scaled by one
    // common factor with the same error distribution. An independent error per node would not
    // satisfy the network equations: 0.001 pu across a short cable is hundreds of amperes of
    // phantom current in the model's line rows. (A real estimator's state is consistent; wls.)
    const double common = 1.0 + v_std_ * rng_.normal();
    for (auto& v : est.node_v) v *= common;
  }

 private:
  double p_std_, q_std_, v_std_;
  evgrid::io::Rng rng_{0};
};

}  // namespace

EVGRID_PLUGIN(Noisy, estimator, "noisy", "1.0.0", "The true state plus seeded Gaussian measurement noise")
