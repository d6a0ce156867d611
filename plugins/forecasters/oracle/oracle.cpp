// Forecaster plugin `oracle`: perfect foresight. The forecast is the power the device will have
// (the device's IPreview capability: its traces through its model, at 1 pu), for benchmarks of what a perfect
// forecast is worth. Devices whose future depends on control or state (batteries, charging
// stations) have no IPreview: the first forecast then fails with a message naming them.
#include <evgrid/sdk.hpp>

namespace {

class Oracle final : public evgrid::Forecaster {
 public:
  explicit Oracle(const evgrid::ParamSet&) {}
  void init(const evgrid::RunInfo&, const evgrid::DeviceDescription& target) override { target_ = target; }
  void forecast(const evgrid::ForecastRequest& req, evgrid::Forecast& out) override {
    out.p_kw.assign(static_cast<std::size_t>(req.steps), 0.0);
    out.q_kvar.assign(static_cast<std::size_t>(req.steps), 0.0);
    const evgrid::IPreview* pv = req.device ? evgrid::capability<evgrid::IPreview>(*req.device) : nullptr;
    if (pv == nullptr || !pv->preview(req.t0_s, req.dt_s, out.p_kw, out.q_kvar)) {
      throw evgrid::Error("oracle: device '" + target_.name + "' (plugin " + target_.plugin +
                          ") cannot be previewed: its power depends on control or state; "
                          "expected an uncontrollable device such as load or pv");
    }
  }

 private:
  evgrid::DeviceDescription target_;
};

}  // namespace

EVGRID_PLUGIN(Oracle, forecaster, "oracle", "1.0.0", "Perfect foresight of an uncontrollable device")
