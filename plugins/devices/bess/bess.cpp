// Device plugin `bess`: a battery energy storage system behind a four-quadrant converter.
//
// Load convention: p > 0 charges (consumption from the grid), p < 0 discharges. The state of
// charge integrates the power with separate efficiencies:
//     charging:    dSoC/dt = eta_charge * p / E            (p > 0)
//     discharging: dSoC/dt = p / (eta_discharge * E)       (p < 0)
// so the energy drawn from the grid while charging is stored at eta_charge and the energy
// delivered to the grid while discharging costs 1/eta_discharge of stored energy.
// The battery management keeps the SoC inside [soc_min, soc_max]: status() reports the active
// power range that stays inside the window over the next control step, and step() reduces the
// power in a physics step that would leave the window so that the SoC stops exactly on the bound.
// The converter limits |p + jq| <= s_max_kva (P-Q circle) and |p| <= p_max_kw; an optional ramp
// limits how fast p moves toward its setpoint (kW/s). Without a setpoint the battery idles
// (p = 0, q = 0). A setpoint holds until the next one.
#include <evgrid/sdk.hpp>

#include <algorithm>
#include <cmath>

namespace {

class Bess final : public evgrid::DeviceWith<evgrid::IChannels> {
 public:
  static constexpr evgrid::DeviceRole role = evgrid::DeviceRole::Storage;
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {
        p::required_number("capacity_kwh", "kWh", 0.1, 1e6, "Usable energy capacity E."),
        p::required_number("s_max_kva", "kVA", 0.1, 1e6, "Converter apparent-power rating (P-Q circle)."),
        p::number("p_max_kw", "kW", 0.0, 0.0, 1e6, "Active power limit; 0 = s_max_kva."),
        p::number("soc_init", "1", 0.5, 0.0, 1.0, "SoC at the start of the run."),
        p::number("soc_min", "1", 0.2, 0.0, 1.0, "Lower bound of the SoC window."),
        p::number("soc_max", "1", 0.9, 0.0, 1.0, "Upper bound of the SoC window."),
        p::number("eta_charge", "1", 0.95, 0.5, 1.0, "Charging efficiency (stored / drawn)."),
        p::number("eta_discharge", "1", 0.95, 0.5, 1.0, "Discharging efficiency (delivered / taken from store)."),
        p::number("ramp_kw_per_s", "kW/s", 0.0, 0.0, 1e6, "Active power ramp limit; 0 = none."),
        p::number("response_time_s", "s", 0.3, 0.0, 60.0,
                  "Time constant of the converter's first-order response to a new active-power setpoint "
                  "(63 % after one time constant; the default delivers 95 % within 1 s, the full-delivery "
                  "time of fast frequency-response services); 0 = it follows at once."),
    };
  }

  explicit Bess(const evgrid::ParamSet& ps)
      : cap_(ps.number("capacity_kwh")), smax_(ps.number("s_max_kva")),
        pmax_(ps.number("p_max_kw") > 0 ? ps.number("p_max_kw") : ps.number("s_max_kva")),
        soc_(ps.number("soc_init")), soc_min_(ps.number("soc_min")), soc_max_(ps.number("soc_max")),
        eta_c_(ps.number("eta_charge")), eta_d_(ps.number("eta_discharge")),
        ramp_(ps.number("ramp_kw_per_s")), tau_(ps.number("response_time_s")) {
    if (soc_min_ >= soc_max_) ps.fail("soc_min", "must be below soc_max");
    if (soc_ < soc_min_ || soc_ > soc_max_) ps.fail("soc_init", "must be inside [soc_min, soc_max]");
    if (pmax_ > smax_) ps.fail("p_max_kw", "must not exceed s_max_kva");
  }

  void init(const evgrid::RunInfo& run, const evgrid::DeviceDescription& self) override {
    dt_ctrl_ = run.dt_ctrl_s;
    nph_ = 0;
    for (int ph = 0; ph < 3; ++ph) {
      conn_[ph] = self.phases.find(static_cast<char>('a' + ph)) != std::string::npos;
      nph_ += conn_[ph] ? 1 : 0;
    }
  }

  std::vector<std::string> channels() const override { return {"soc", "p_set_kw"}; }
  void channel_values(std::span<double> out) const override {
    out[0] = soc_;
    out[1] = p_set_;
  }

  std::vector<evgrid::PointStatus> status(double) const override {
    evgrid::PointStatus s;
    s.controllable_p = s.controllable_q = true;
    s.p_kw = p_;
    s.q_kvar = q_;
    const double h = dt_ctrl_ / 3600.0;
    // Powers that keep the SoC in the window over a whole control step.
    double p_hi = std::max(0.0, (soc_max_ - soc_) * cap_ / (eta_c_ * h));
    double p_lo = -std::max(0.0, (soc_ - soc_min_) * cap_ * eta_d_ / h);
    s.p_max_kw = std::min(pmax_, p_hi);
    s.p_min_kw = std::max(-pmax_, p_lo);
    if (ramp_ > 0) {
      s.p_max_kw = std::max(s.p_min_kw, std::min(s.p_max_kw, p_ + ramp_ * dt_ctrl_));
      s.p_min_kw = std::min(s.p_max_kw, std::max(s.p_min_kw, p_ - ramp_ * dt_ctrl_));
    }
    s.q_min_kvar = -smax_;
    s.q_max_kvar = smax_;
    s.s_max_kva = smax_;
    s.p_rated_kw = pmax_;
    s.soc = soc_;
    s.soc_min = soc_min_;
    s.soc_max = soc_max_;
    s.energy_capacity_kwh = cap_;
    s.charge_efficiency = eta_c_;
    s.discharge_efficiency = eta_d_;
    return {s};
  }

  void apply(std::span<const evgrid::Setpoint> sp) override {
    p_set_ = std::isnan(sp[0].p_kw) ? 0.0 : sp[0].p_kw;
    q_set_ = std::isnan(sp[0].q_kvar) ? 0.0 : sp[0].q_kvar;
  }

  evgrid::PhasePower step(double, double dt, const evgrid::PortVoltage&) override {
    double p = std::clamp(p_set_, -pmax_, pmax_);
    if (ramp_ > 0) p = std::clamp(p, p_ - ramp_ * dt, p_ + ramp_ * dt);
    double p_end = p;
    const double target = p;
    if (tau_ > 0) {
      // First-order response from the converter's output at the step's start towards p: the
      // step's mean and its end value (exact for a constant target over the step).
      const double decay = std::exp(-dt / tau_);
      p_end = p + (p_out_ - p) * decay;
      p = p + (p_out_ - p) * (tau_ / dt) * (1.0 - decay);
      // Settled: below a microwatt from the target the converter is at it (no endless decay
      // towards zero through subnormal numbers).
      if (std::fabs(p_end - target) < 1e-9) p_end = target;
    }
    const double p_unlimited = p;
    // Converter circle: keep p, limit q.
    const double qmax = std::sqrt(std::max(0.0, smax_ * smax_ - p * p));
    double q = std::clamp(q_set_, -qmax, qmax);
    // Battery management: stop exactly on the SoC bounds.
    const double h = dt / 3600.0;
    if (p > 0) {
      const double room = (soc_max_ - soc_) * cap_ / (eta_c_ * h);
      p = std::min(p, std::max(0.0, room));
      soc_ = p == room ? soc_max_ : soc_ + eta_c_ * p * h / cap_;
    } else if (p < 0) {
      const double avail = (soc_ - soc_min_) * cap_ * eta_d_ / h;
      p = std::max(p, -std::max(0.0, avail));
      soc_ = -p == avail ? soc_min_ : soc_ + p * h / (eta_d_ * cap_);
    }
    // Where the battery management cut the power at an SoC bound, the output is held there.
    p_out_ = p == p_unlimited ? p_end : p;
    p_ = p;
    q_ = q;
    evgrid::PhasePower out;
    for (int ph = 0; ph < 3; ++ph) {
      if (!conn_[ph]) continue;
      out.p_kw[ph] = p / nph_;
      out.q_kvar[ph] = q / nph_;
    }
    return out;
  }

 private:
  double cap_, smax_, pmax_, soc_, soc_min_, soc_max_, eta_c_, eta_d_, ramp_, tau_;
  double p_out_ = 0;  // the converter's output at the end of the last step (response_time_s)
  double dt_ctrl_ = 30;
  double p_ = 0, q_ = 0, p_set_ = 0, q_set_ = 0;
  std::array<bool, 3> conn_{true, true, true};
  int nph_ = 3;
};

}  // namespace

EVGRID_PLUGIN(Bess, device, "bess", "1.0.0",
              "Battery storage: SoC window, charge/discharge efficiencies, P-Q circle, ramp")
