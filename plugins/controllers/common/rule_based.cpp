// Controller plugin rule_based: the industrial default. EVs charge at their most (no setpoint:
// each EV takes what it accepts); the batteries absorb the mismatch between the plan and the
// forecast of everything else: every control step
//   battery power = (GCP power that keeps the dispatch period on plan)
//                   - (forecast of the uncontrolled devices) - (the EVs at their admissible power),
// shared over the batteries in proportion to their admissible range (which keeps the SoC window
// over the step and the ratings), q = 0. It knows neither the grid nor the future beyond one step.
#include <evgrid/sdk.hpp>

#include "baselines.hpp"

namespace {

namespace b = evgrid::baselines;

class RuleBased final : public evgrid::Controller {
 public:
  static std::vector<evgrid::ParamSpec> parameters() { return {}; }
  explicit RuleBased(const evgrid::ParamSet&) {}

  void init(const evgrid::RunInfo&, std::span<const evgrid::DeviceDescription> devices) override {
    batteries_ = evgrid::devices_with_role(devices, evgrid::DeviceRole::Storage);
    stations_ = evgrid::devices_with_role(devices, evgrid::DeviceRole::EvCharging);
    controlled_.assign(devices.size(), false);
    for (std::size_t d : batteries_) controlled_[d] = true;
    for (std::size_t d : stations_) controlled_[d] = true;
  }

  void compute(const evgrid::ControllerInput& in, evgrid::ControllerOutput& out) override {
    double ev_next = 0;  // the EVs at their admissible power over the next step
    for (std::size_t d : stations_)
      for (const evgrid::PointStatus& s : in.status[d])
        if (s.connected) ev_next += s.p_max_kw;
    b::share_over_batteries(in, batteries_, b::gcp_target_kw(in) - b::rest_forecast_kw(in, controlled_) - ev_next, out);
  }

 private:
  std::vector<std::size_t> batteries_, stations_;
  std::vector<bool> controlled_;
};

}  // namespace

EVGRID_PLUGIN(RuleBased, controller, "rule_based", "1.0.0",
              "Industrial default: EVs at their most, the batteries absorb the plan mismatch")
