// Forecaster plugin `persistence`: the device's latest measured power, held over the horizon
// (whatever its length: beyond the dispatch period, the day and the run alike).
#include <evgrid/sdk.hpp>

namespace {

class Persistence final : public evgrid::Forecaster {
 public:
  explicit Persistence(const evgrid::ParamSet&) {}
  void forecast(const evgrid::ForecastRequest& req, evgrid::Forecast& out) override {
    const evgrid::Setpoint m = evgrid::latest_power(req);
    out.p_kw.assign(static_cast<std::size_t>(req.steps), m.p_kw);
    out.q_kvar.assign(static_cast<std::size_t>(req.steps), m.q_kvar);
  }
};

}  // namespace

EVGRID_PLUGIN(Persistence, forecaster, "persistence", "1.0.0",
              "The device's latest measured power held over the horizon")
