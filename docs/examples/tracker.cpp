// The worked controller of docs/plugins.md ("The controller contract"): it tracks the dispatch
// plan with the batteries and charges every EV just fast enough to reach its declared target by
// its declared departure. It finds the devices by role, reads only what ControllerInput gives
// (the estimate, the declared device status, the plan), and sends battery and EV setpoints.
// The test suite builds it as a plugin and runs it on ELL day 1 (tests/integration/run_test.cpp,
// Run.TheWorkedControllerOfThePluginGuideTracksThePlan), so this file is known to work.
#include <evgrid/sdk.hpp>

#include <algorithm>
#include <cmath>

class Tracker final : public evgrid::Controller {
 public:
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {p::number("ev_margin_h", "h", 0.5, 0.0, 24.0,
                      "Plan each EV to reach its target this long before its declared departure.")};
  }
  explicit Tracker(const evgrid::ParamSet& ps) : margin_s_(ps.number("ev_margin_h") * 3600.0) {}

  void init(const evgrid::RunInfo&, std::span<const evgrid::DeviceDescription> devices) override {
    batteries_ = evgrid::devices_with_role(devices, evgrid::DeviceRole::Storage);
    stations_ = evgrid::devices_with_role(devices, evgrid::DeviceRole::EvCharging);
  }

  void compute(const evgrid::ControllerInput& in, evgrid::ControllerOutput& out) override {
    // 1. EVs: the power that reaches the declared SoC target at departure - margin, within the
    //    plug's admissible range now. A plug without an EV gets 0 kW.
    double ev_now = 0, ev_next = 0;  // station power measured now and planned for the next step
    for (std::size_t d : stations_) {
      for (std::size_t i = 0; i < in.status[d].size(); ++i) {
        const evgrid::PointStatus& s = in.status[d][i];
        ev_now += s.p_kw;
        double p = 0.0;
        if (s.connected && !std::isnan(s.soc_target) && !std::isnan(s.energy_capacity_kwh)) {
          const double need_kwh = std::max(0.0, s.soc_target - s.soc) * s.energy_capacity_kwh /
                                  (std::isnan(s.charge_efficiency) ? 1.0 : s.charge_efficiency);
          const double left_h = std::max(in.dt_s, s.departure_s - margin_s_ - in.t_s) / 3600.0;
          p = std::isnan(s.departure_s) ? s.p_max_kw : need_kwh / left_h;
        }
        out.setpoints[d][i].p_kw = std::clamp(p, s.p_min_kw, s.p_max_kw);
        ev_next += out.setpoints[d][i].p_kw;
      }
    }
    // 2. The GCP power that makes this period's mean equal the plan: the energy still to draw
    //    over the remaining steps of the period (the steps already elapsed are measured).
    double drawn = 0;  // kW x steps
    for (double p : in.gcp_p_period_kw) drawn += p;
    const int remaining = in.steps_per_period - in.step_in_period;
    const double gcp_target = (in.p_disp_kw * in.steps_per_period - drawn) / remaining;
    // 3. Everything else (PV, loads) as it was over the last step: the estimated GCP power minus
    //    what the batteries and stations drew (persistence; a forecaster would do better).
    double battery_now = 0;
    for (std::size_t d : batteries_)
      for (const evgrid::PointStatus& s : in.status[d]) battery_now += s.p_kw;
    const double rest = in.grid->gcp_p_kw - battery_now - ev_now;
    // 4. The batteries take the difference, shared in proportion to their admissible range.
    double want = gcp_target - rest - ev_next;
    double range = 0;
    for (std::size_t d : batteries_)
      for (const evgrid::PointStatus& s : in.status[d]) range += want > 0 ? s.p_max_kw : -s.p_min_kw;
    for (std::size_t d : batteries_) {
      for (std::size_t i = 0; i < in.status[d].size(); ++i) {
        const evgrid::PointStatus& s = in.status[d][i];
        const double share = range > 0 ? (want > 0 ? s.p_max_kw : -s.p_min_kw) / range : 0.0;
        out.setpoints[d][i].p_kw = std::clamp(want * share, s.p_min_kw, s.p_max_kw);
        out.setpoints[d][i].q_kvar = 0.0;
      }
    }
  }

 private:
  double margin_s_;
  std::vector<std::size_t> batteries_, stations_;
};

EVGRID_PLUGIN(Tracker, controller, "tracker", "1.0.0", "Worked example: batteries track the plan, EVs meet their targets")
