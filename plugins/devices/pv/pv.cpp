// Device plugin `pv`: a PV plant driven by GHI and air-temperature traces (evgrid/models/pv.hpp).
// Output: generation, so P <= 0 (load convention), split evenly over the device's phases, Q = 0.
#include <evgrid/io/timeseries.hpp>
#include <evgrid/models/pv.hpp>
#include <evgrid/models/pv_params.hpp>
#include <evgrid/models/solar.hpp>
#include <evgrid/sdk.hpp>

#include <cmath>

namespace {

using evgrid::ParamSet;
using evgrid::ParamSpec;
namespace m = evgrid::models;

class Pv final : public evgrid::DeviceWith<evgrid::IChannels, evgrid::IPreview> {
 public:
  static constexpr evgrid::DeviceRole role = evgrid::DeviceRole::Generation;
  static std::vector<ParamSpec> parameters() {
    namespace p = evgrid::param;
    std::vector<ParamSpec> s = {
        p::trace("ghi_trace", "The [traces.NAME] table with the global horizontal irradiance."),
        p::string("ghi_column", "ghi_wm2", "", "Column of GHI in ghi_trace, W/m2 (negative values count as 0)."),
        p::optional_trace("temp_trace", "Trace with the air temperature; \"\" = ghi_trace."),
        p::string("temp_column", "temp_air_c", "", "Column of the air temperature, degC."),
        p::string("wind_column", "", "", "Column of the wind speed in m/s in ghi_trace; \"\" = use wind_speed_ms."),
        p::number("wind_speed_ms", "m/s", 1.0, 0.0, 60.0, "Constant wind speed when wind_column is \"\"."),
        p::number("max_substep_s", "s", 60.0, 1.0, 3600.0,
                  "A step is split in ceil(dt / max_substep_s) equal parts, each evaluated with the "
                  "trace means over it and the sun at its middle; the step returns their average."),
    };
    for (ParamSpec& p : m::pv_plant_params()) s.push_back(std::move(p));
    return s;
  }

  explicit Pv(const ParamSet& ps) : ps_(ps) {
    const m::PvConfig c = m::pv_config_from_params(ps);
    site_ = c.site;
    plant_ = c.plant;
    sun_.pressure_hpa = m::pressure_from_altitude_hpa(site_.altitude_m);
    wind_ = ps.number("wind_speed_ms");
    max_substep_ = ps.number("max_substep_s");
  }

  void init(const evgrid::RunInfo& run, const evgrid::DeviceDescription& self) override {
    const std::string ghi_name = ps_.string("ghi_trace");
    const std::string temp_name = ps_.string("temp_trace").empty() ? ghi_name : ps_.string("temp_trace");
    ghi_ = &run.traces->trace(ghi_name);
    temp_ = &run.traces->trace(temp_name);
    auto col = [&](const evgrid::io::TimeSeries* ts, const std::string& key) {
      try {
        return ts->column(ps_.string(key));
      } catch (const evgrid::Error& e) {
        ps_.fail(key, e.what());
      }
    };
    ghi_col_ = col(ghi_, "ghi_column");
    temp_col_ = col(temp_, "temp_column");
    has_wind_ = !ps_.string("wind_column").empty();
    if (has_wind_) wind_col_ = col(ghi_, "wind_column");
    const double t_end = run.start_s + run.days * 86400.0;
    for (auto [ts, key] : {std::pair{ghi_, "ghi_trace"}, std::pair{temp_, "temp_trace"}}) {
      if (ts->extrapolation() == evgrid::io::Extrapolation::error &&
          (ts->first_time() > run.start_s || ts->last_time() < t_end)) {
        ps_.fail(ps_.string("temp_trace").empty() ? "ghi_trace" : key,
                 "trace (" + ts->source() + ") does not cover the run: expected samples from " +
                     evgrid::io::format_iso8601(run.start_s, run.utc_offset_min) + " to " +
                     evgrid::io::format_iso8601(t_end, run.utc_offset_min));
      }
    }
    n_conn_ = 0;
    for (int ph = 0; ph < evgrid::kPhases; ++ph) {
      connected_[ph] = self.phases.find(static_cast<char>('a' + ph)) != std::string::npos;
      n_conn_ += connected_[ph] ? 1 : 0;
    }
    if (n_conn_ == 0) ps_.fail("ghi_trace", "the device connects to no phase (phases = \"" + self.phases + "\")");
  }

  std::vector<std::string> channels() const override {
    return {"ghi_wm2", "poa_wm2", "t_cell_c", "p_dc_kw"};
  }
  void channel_values(std::span<double> out) const override {
    const double v[4] = {ghi_avg_, poa_avg_, t_cell_avg_, p_dc_avg_};
    for (std::size_t i = 0; i < out.size() && i < 4; ++i) out[i] = v[i];
  }

  std::vector<evgrid::PointStatus> status(double) const override {
    evgrid::PointStatus s;
    s.p_kw = s.p_min_kw = s.p_max_kw = p_total_;
    return {s};
  }

  /// Averages over [t, t + dt) of AC power, GHI, POA, cell temperature and DC power.
  struct Interval {
    double p_ac = 0, ghi = 0, poa = 0, t_cell = 0, p_dc = 0;
  };
  Interval evaluate(double t, double dt, std::size_t& gh, std::size_t& th, std::size_t& wh) const {
    const int n = std::max(1, static_cast<int>(std::ceil(dt / max_substep_ - 1e-9)));
    const double h = dt / n;
    Interval s;
    m::SolarOptions so = sun_;
    for (int i = 0; i < n; ++i) {
      const double a = t + i * h, b = a + h;
      const double g = ghi_->mean_over(ghi_col_, a, b, gh);
      const double ta = temp_->mean_over(temp_col_, a, b, th);
      const double ws = has_wind_ ? std::fmax(0.0, ghi_->mean_over(wind_col_, a, b, wh)) : wind_;
      so.temperature_c = ta;
      const m::SolarPosition sun =
          m::solar_position(0.5 * (a + b), site_.latitude_deg, site_.longitude_deg, so);
      const m::PvResult<double> r = m::pv_power(plant_, m::erbs_sky(g, sun), ta, ws);
      s.p_ac += r.p_ac_kw / n;
      s.ghi += std::fmax(g, 0.0) / n;
      s.poa += r.poa_wm2 / n;
      s.t_cell += r.t_cell_c / n;
      s.p_dc += r.p_dc_kw / n;
    }
    return s;
  }

  bool preview(double t0, double dt, std::span<double> p_kw, std::span<double> q_kvar) const override {
    std::size_t gh = ghi_hint_, th = temp_hint_, wh = wind_hint_;
    for (std::size_t i = 0; i < p_kw.size(); ++i) {
      p_kw[i] = -evaluate(t0 + static_cast<double>(i) * dt, dt, gh, th, wh).p_ac;
      q_kvar[i] = 0.0;
    }
    return true;
  }

  evgrid::PhasePower step(double t, double dt, const evgrid::PortVoltage&) override {
    const Interval s = evaluate(t, dt, ghi_hint_, temp_hint_, wind_hint_);
    ghi_avg_ = s.ghi;
    poa_avg_ = s.poa;
    t_cell_avg_ = s.t_cell;
    p_dc_avg_ = s.p_dc;
    p_total_ = -s.p_ac;  // generation: negative in the load convention
    evgrid::PhasePower out;
    for (int ph = 0; ph < evgrid::kPhases; ++ph) {
      if (connected_[ph]) out.p_kw[ph] = p_total_ / n_conn_;
    }
    return out;
  }

 private:
  ParamSet ps_;
  m::PvSite site_;
  m::PvPlant<double> plant_;
  m::SolarOptions sun_;
  double wind_ = 1.0, max_substep_ = 60.0;
  const evgrid::io::TimeSeries* ghi_ = nullptr;
  const evgrid::io::TimeSeries* temp_ = nullptr;
  std::size_t ghi_col_ = 0, temp_col_ = 0, wind_col_ = 0;
  std::size_t ghi_hint_ = 0, temp_hint_ = 0, wind_hint_ = 0;
  bool has_wind_ = false;
  std::array<bool, 3> connected_{true, true, true};
  int n_conn_ = 3;
  double p_total_ = 0.0, ghi_avg_ = 0.0, poa_avg_ = 0.0, t_cell_avg_ = 0.0, p_dc_avg_ = 0.0;
};

}  // namespace

EVGRID_PLUGIN(Pv, device, "pv", "1.0.0",
              "PV plant from GHI and air temperature: Erbs, Hay-Davies, Faiman, inverter clipping")
