// Forecaster plugin `oracle`: perfect foresight. The forecast is the power the device will have
// (the device's IPreview capability: its traces through its model, at 1 pu), for benchmarks of what a perfect
// forecast is worth. Devices whose future depends on control or state (batteries, charging
// stations) have no IPreview: the first forecast then fails with a message naming them.
//
// Beyond the run's end (a horizon of [clock] forecast_horizon_s at the run's last steps) there is
// nothing to foresee, and the device's traces need not reach there: the oracle previews the steps
// that end by the run's end and holds the last of them for the rest of the horizon.
#include <evgrid/sdk.hpp>

#include <algorithm>
#include <cmath>

namespace {

class Oracle final : public evgrid::Forecaster {
 public:
  explicit Oracle(const evgrid::ParamSet&) {}
  void init(const evgrid::RunInfo& run, const evgrid::DeviceDescription& target) override {
    target_ = target;
    run_end_s_ = run.start_s + run.days * 86400.0;
  }
  void forecast(const evgrid::ForecastRequest& req, evgrid::Forecast& out) override {
    const std::size_t n = static_cast<std::size_t>(req.steps);
    out.p_kw.assign(n, 0.0);
    out.q_kvar.assign(n, 0.0);
    // The steps that end by the run's end (at least the first: the engine never asks after it).
    const double inside = std::floor((run_end_s_ - req.t0_s) / req.dt_s + 1e-9);
    const std::size_t m = std::min(n, static_cast<std::size_t>(std::max(1.0, inside)));
    const evgrid::IPreview* pv = req.device ? evgrid::capability<evgrid::IPreview>(*req.device) : nullptr;
    if (pv == nullptr ||
        !pv->preview(req.t0_s, req.dt_s, std::span<double>(out.p_kw).first(m), std::span<double>(out.q_kvar).first(m))) {
      throw evgrid::Error("oracle: device '" + target_.name + "' (plugin " + target_.plugin +
                          ") cannot be previewed: its power depends on control or state; "
                          "expected an uncontrollable device such as load or pv");
    }
    for (std::size_t i = m; i < n; ++i) {  // after the run's end: the last step held
      out.p_kw[i] = out.p_kw[m - 1];
      out.q_kvar[i] = out.q_kvar[m - 1];
    }
  }

 private:
  evgrid::DeviceDescription target_;
  double run_end_s_ = 0.0;
};

}  // namespace

EVGRID_PLUGIN(Oracle, forecaster, "oracle", "1.0.0", "Perfect foresight of an uncontrollable device")
