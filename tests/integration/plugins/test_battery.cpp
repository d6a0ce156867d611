// Test device: an ideal store with a controllable active power in [-p_max_kw, p_max_kw] and a
// converter circle s_max_kva; SoC integrates the power without losses.
#include <evgrid/sdk.hpp>

#include <cmath>

class TestBattery final : public evgrid::DeviceWith<evgrid::IChannels> {
 public:
  static constexpr evgrid::DeviceRole role = evgrid::DeviceRole::Storage;
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {p::number("p_max_kw", "kW", 10.0, 0.0, 1e4, "Power rating."),
            p::number("s_max_kva", "kVA", 12.0, 0.0, 1e4, "Converter rating."),
            p::number("capacity_kwh", "kWh", 20.0, 0.1, 1e5, "Capacity."),
            p::number("soc0", "1", 0.5, 0.0, 1.0, "Initial SoC.")};
  }
  explicit TestBattery(const evgrid::ParamSet& ps)
      : pmax_(ps.number("p_max_kw")), smax_(ps.number("s_max_kva")),
        cap_(ps.number("capacity_kwh")), soc_(ps.number("soc0")) {}
  std::vector<std::string> channels() const override { return {"soc"}; }
  void channel_values(std::span<double> out) const override { out[0] = soc_; }
  std::vector<evgrid::PointStatus> status(double) const override {
    evgrid::PointStatus s;
    s.controllable_p = s.controllable_q = true;
    s.p_kw = p_;
    s.q_kvar = q_;
    s.p_min_kw = -pmax_;
    s.p_max_kw = pmax_;
    s.q_min_kvar = -smax_;
    s.q_max_kvar = smax_;
    s.s_max_kva = smax_;
    s.soc = soc_;
    s.energy_capacity_kwh = cap_;
    return {s};
  }
  void apply(std::span<const evgrid::Setpoint> sp) override {
    if (!std::isnan(sp[0].p_kw)) p_ = sp[0].p_kw;
    if (!std::isnan(sp[0].q_kvar)) q_ = sp[0].q_kvar;
  }
  evgrid::PhasePower step(double, double dt, const evgrid::PortVoltage&) override {
    soc_ += p_ * dt / 3600.0 / cap_;
    evgrid::PhasePower out;
    for (int ph = 0; ph < 3; ++ph) {
      out.p_kw[ph] = p_ / 3;
      out.q_kvar[ph] = q_ / 3;
    }
    return out;
  }

 private:
  double pmax_, smax_, cap_, soc_, p_ = 0, q_ = 0;
};

EVGRID_PLUGIN(TestBattery, device, "test_battery", "1.2.3", "Test device: lossless store")
