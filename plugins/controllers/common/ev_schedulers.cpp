// Controller plugins edf, llf, round_robin and equal_share (one source; each plugin's
// CMakeLists.txt sets EVGRID_EV_POLICY): the EV-scheduling baselines of the charging literature
// (the policies of Caltech's ACN-Sim, Lee et al. 2021, re-implemented), given a power budget at
// the GCP from the dispatch plan. Every control step:
//   budget = (GCP power that keeps the dispatch period on plan) - (forecast of everything else);
// the budget is shared over the connected EVs that still need energy, within each plug's
// admissible power, each station's limit and the active-plug slots the station declares, AC
// plugs in whole pilot steps. Batteries idle (storage = "idle", the default: a pure EV scheduler)
// or take what the EVs leave of the budget (storage = "absorb"). None of them knows the grid.
#include <evgrid/sdk.hpp>

#include <algorithm>
#include <numeric>

#include "baselines.hpp"

namespace {

namespace b = evgrid::baselines;

#if EVGRID_EV_POLICY == 1
constexpr const char* kName = "edf";
#elif EVGRID_EV_POLICY == 2
constexpr const char* kName = "llf";
#elif EVGRID_EV_POLICY == 3
constexpr const char* kName = "round_robin";
#elif EVGRID_EV_POLICY == 4
constexpr const char* kName = "equal_share";
#else
#error "EVGRID_EV_POLICY must be 1 (edf), 2 (llf), 3 (round_robin) or 4 (equal_share)"
#endif

class EvScheduler final : public evgrid::Controller {
 public:
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    std::vector<evgrid::ParamSpec> ps = {
        p::string("budget", "plan", "plan|unlimited",
                  "plan: the EVs share the GCP power the dispatch plan leaves them; unlimited: every EV may charge at its most "
                  "(the policy then only orders them within the station limits)."),
        p::string("storage", "idle", "idle|absorb",
                  "idle: batteries get no setpoint (a pure EV scheduler); absorb: they take what the EVs leave of the "
                  "budget, or the surplus when it is negative (as rule_based).")};
    if (EVGRID_EV_POLICY == 3)
      ps.push_back(p::number("increment_kw", "kW", 1.0, 0.01, 1000.0,
                             "Power added to one EV per turn (an AC plug: at least one pilot step)."));
    return ps;
  }
  explicit EvScheduler(const evgrid::ParamSet& ps)
      : unlimited_(ps.string("budget") == "unlimited"),
        absorb_(ps.string("storage") == "absorb"),
        increment_(EVGRID_EV_POLICY == 3 ? ps.number("increment_kw") : 1.0) {}

  void init(const evgrid::RunInfo&, std::span<const evgrid::DeviceDescription> devices) override {
    stations_ = evgrid::devices_with_role(devices, evgrid::DeviceRole::EvCharging);
    batteries_ = evgrid::devices_with_role(devices, evgrid::DeviceRole::Storage);
    controlled_.assign(devices.size(), false);
    for (std::size_t d : stations_) controlled_[d] = true;
    if (absorb_)
      for (std::size_t d : batteries_) controlled_[d] = true;
  }

  void compute(const evgrid::ControllerInput& in, evgrid::ControllerOutput& out) override {
    std::vector<double> left;
    std::vector<b::Plug> plugs = b::ev_plugs(in, stations_, left);
    const double gcp_budget = b::gcp_target_kw(in) - b::rest_forecast_kw(in, controlled_);
    const double budget = unlimited_ ? evgrid::kInf : std::max(0.0, gcp_budget);
    std::vector<std::size_t> order(plugs.size());
    std::iota(order.begin(), order.end(), 0);
#if EVGRID_EV_POLICY == 1
    // Earliest deadline first.
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return plugs[a].departure_s < plugs[c].departure_s; });
    b::allocate_in_order(plugs, order, budget, left);
#elif EVGRID_EV_POLICY == 2
    // Least laxity first: laxity = time to departure - time to deliver the need at full power.
    auto laxity = [&](const b::Plug& p) {
      return (p.departure_s - in.t_s) - (p.p_max_kw > 0 ? p.need_kwh * 3600.0 / p.p_max_kw : evgrid::kInf);
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return laxity(plugs[a]) < laxity(plugs[c]); });
    b::allocate_in_order(plugs, order, budget, left);
#elif EVGRID_EV_POLICY == 3
    // Round robin: one increment per EV in turn, starting one EV later every step (fair over
    // time), until the budget or every EV is exhausted.
    if (!plugs.empty()) std::rotate(order.begin(), order.begin() + static_cast<long>(turn_++ % plugs.size()), order.end());
    double budget_left = budget;
    std::vector<double> want(plugs.size(), 0.0);
    for (bool any = true; any && budget_left > 1e-9;) {
      any = false;
      for (std::size_t j : order) {
        b::Plug& p = plugs[j];
        const double step = std::max(increment_, p.p_step_kw);
        const double room = std::min({p.p_max_kw - want[j], budget_left, left[p.station]});
        if (room <= 1e-9) continue;
        const double add = std::min(step, room);
        want[j] += add;
        budget_left -= add;
        left[p.station] -= add;
        any = true;
      }
    }
    for (std::size_t j = 0; j < plugs.size(); ++j) plugs[j].p_kw = b::realizable_kw(plugs[j], want[j]);
#else
    // Equal share: water-filling, every EV the same power up to its own maximum, each station's
    // plugs water-filled within the station's limit; the level found by bisection.
    auto station_total = [&](std::size_t s, double level, std::vector<double>* alloc) {
      auto fill = [&](double l) {
        double t = 0;
        for (std::size_t j = 0; j < plugs.size(); ++j)
          if (plugs[j].station == s) t += std::min(plugs[j].p_max_kw, l);
        return t;
      };
      double l = level;
      if (fill(l) > left[s]) {  // the station's limit binds: its own lower level
        double lo = 0, hi = level;
        for (int it = 0; it < 60; ++it) (fill(0.5 * (lo + hi)) > left[s] ? hi : lo) = 0.5 * (lo + hi);
        l = lo;
      }
      if (alloc)
        for (std::size_t j = 0; j < plugs.size(); ++j)
          if (plugs[j].station == s) (*alloc)[j] = std::min(plugs[j].p_max_kw, l);
      return fill(l);
    };
    auto total = [&](double level) {
      double t = 0;
      for (std::size_t s = 0; s < left.size(); ++s) t += station_total(s, level, nullptr);
      return t;
    };
    double hi = 0;
    for (const b::Plug& p : plugs) hi = std::max(hi, p.p_max_kw);
    double level = hi;
    if (total(hi) > budget) {
      double lo = 0;
      for (int it = 0; it < 60; ++it) (total(0.5 * (lo + hi)) > budget ? hi : lo) = 0.5 * (lo + hi);
      level = lo;
    }
    std::vector<double> alloc(plugs.size(), 0.0);
    for (std::size_t s = 0; s < left.size(); ++s) station_total(s, level, &alloc);
    for (std::size_t j = 0; j < plugs.size(); ++j) plugs[j].p_kw = b::realizable_kw(plugs[j], alloc[j]);
#endif
    b::write_setpoints(in, stations_, plugs, out);
    if (absorb_) {
      double ev = 0;
      for (const b::Plug& p : plugs) ev += p.p_kw;
      b::share_over_batteries(in, batteries_, gcp_budget - ev, out);
    }
  }

 private:
  bool unlimited_, absorb_;
  double increment_;
  std::size_t turn_ = 0;
  std::vector<std::size_t> stations_, batteries_;
  std::vector<bool> controlled_;
};

}  // namespace

#if EVGRID_EV_POLICY == 1
EVGRID_PLUGIN(EvScheduler, controller, "edf", "1.0.0", "EV scheduling baseline: earliest deadline first within the plan's GCP budget")
#elif EVGRID_EV_POLICY == 2
EVGRID_PLUGIN(EvScheduler, controller, "llf", "1.0.0", "EV scheduling baseline: least laxity first within the plan's GCP budget")
#elif EVGRID_EV_POLICY == 3
EVGRID_PLUGIN(EvScheduler, controller, "round_robin", "1.0.0", "EV scheduling baseline: round robin increments within the plan's GCP budget")
#else
EVGRID_PLUGIN(EvScheduler, controller, "equal_share", "1.0.0", "EV scheduling baseline: equal share (water-filling) within the plan's GCP budget")
#endif
