// Test device: a second battery plugin, of another name and built into a library whose file name
// does not follow evgrid_<kind>_<name>.so (libacme_storage.so). It declares the role Storage, so
// the engine's "bess" metrics count it and rt_mpc controls it as a battery, although nothing in
// the engine or in rt_mpc knows its name. A lossy store with an SoC window, single control point.
#include <evgrid/sdk.hpp>

#include <algorithm>
#include <cmath>

class AcmeStorage final : public evgrid::DeviceWith<evgrid::IChannels> {
 public:
  static constexpr evgrid::DeviceRole role = evgrid::DeviceRole::Storage;
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {p::number("rating_kva", "kVA", 50.0, 0.1, 1e4, "Converter rating (P-Q circle)."),
            p::number("energy_kwh", "kWh", 100.0, 0.1, 1e5, "Usable capacity."),
            p::number("soc_start", "1", 0.5, 0.0, 1.0, "Initial SoC."),
            p::number("efficiency", "1", 0.96, 0.5, 1.0, "One-way efficiency, both directions.")};
  }
  explicit AcmeStorage(const evgrid::ParamSet& ps)
      : smax_(ps.number("rating_kva")), cap_(ps.number("energy_kwh")), soc_(ps.number("soc_start")),
        eta_(ps.number("efficiency")) {}
  void init(const evgrid::RunInfo& run, const evgrid::DeviceDescription&) override { dt_ctrl_ = run.dt_ctrl_s; }
  std::vector<std::string> channels() const override { return {"soc"}; }
  void channel_values(std::span<double> out) const override { out[0] = soc_; }
  std::vector<evgrid::PointStatus> status(double) const override {
    evgrid::PointStatus s;
    s.controllable_p = s.controllable_q = true;
    s.p_kw = p_;
    s.q_kvar = q_;
    const double h = dt_ctrl_ / 3600.0;
    s.p_max_kw = std::clamp((kSocMax - soc_) * cap_ / (eta_ * h), 0.0, smax_);
    s.p_min_kw = -std::clamp((soc_ - kSocMin) * cap_ * eta_ / h, 0.0, smax_);
    s.q_min_kvar = -smax_;
    s.q_max_kvar = smax_;
    s.s_max_kva = smax_;
    s.p_rated_kw = smax_;
    s.soc = soc_;
    s.soc_min = kSocMin;
    s.soc_max = kSocMax;
    s.energy_capacity_kwh = cap_;
    s.charge_efficiency = eta_;
    s.discharge_efficiency = eta_;
    return {s};
  }
  void apply(std::span<const evgrid::Setpoint> sp) override {
    p_set_ = std::isnan(sp[0].p_kw) ? 0.0 : sp[0].p_kw;
    q_set_ = std::isnan(sp[0].q_kvar) ? 0.0 : sp[0].q_kvar;
  }
  evgrid::PhasePower step(double, double dt, const evgrid::PortVoltage&) override {
    const double h = dt / 3600.0;
    p_ = std::clamp(p_set_, -smax_, smax_);
    if (p_ > 0) p_ = std::min(p_, std::max(0.0, (kSocMax - soc_) * cap_ / (eta_ * h)));
    if (p_ < 0) p_ = std::max(p_, -std::max(0.0, (soc_ - kSocMin) * cap_ * eta_ / h));
    soc_ += (p_ > 0 ? eta_ * p_ : p_ / eta_) * h / cap_;
    const double qmax = std::sqrt(std::max(0.0, smax_ * smax_ - p_ * p_));
    q_ = std::clamp(q_set_, -qmax, qmax);
    evgrid::PhasePower out;
    for (int ph = 0; ph < 3; ++ph) {
      out.p_kw[ph] = p_ / 3;
      out.q_kvar[ph] = q_ / 3;
    }
    return out;
  }

 private:
  static constexpr double kSocMin = 0.1, kSocMax = 0.9;
  double smax_, cap_, soc_, eta_, dt_ctrl_ = 30;
  double p_ = 0, q_ = 0, p_set_ = 0, q_set_ = 0;
};

EVGRID_PLUGIN(AcmeStorage, device, "acme_storage", "0.3.0", "Test device: a battery plugin of another name")
