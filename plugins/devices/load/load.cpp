// Device plugin `load`: an uncontrollable load following a trace, with ZIP voltage dependence.
#include <evgrid/io/timeseries.hpp>
#include <evgrid/sdk.hpp>

#include <cmath>

namespace {

using evgrid::ParamSet;
using evgrid::ParamSpec;

class Load final : public evgrid::DeviceWith<evgrid::IPreview> {
 public:
  static constexpr evgrid::DeviceRole role = evgrid::DeviceRole::Load;
  static std::vector<ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {
        p::trace("trace", "The [traces.NAME] table with the load's power."),
        p::string("p_column", "p_kw", "", "Column of the total active power, kW (load convention)."),
        p::string("q_column", "", "", "Column of the total reactive power, kvar; \"\" = use power_factor."),
        p::strings("p_phase_columns", "[]",
                   "Per-phase active power columns [a, b, c] in kW, instead of p_column (unbalanced load)."),
        p::strings("q_phase_columns", "[]", "Per-phase reactive power columns [a, b, c] in kvar."),
        p::number("power_factor", "1", 1.0, 0.05, 1.0,
                  "Lagging power factor used when no reactive power column is given."),
        p::number("scale", "1", 1.0, 0.0, 1e6, "Multiplies the trace's powers."),
        p::numbers("zip_p", "1", "[0.0, 0.0, 1.0]", 0.0, 1.0,
                   "Active power ZIP fractions [Z, I, P] (sum 1): P = P0 (Z v^2 + I v + P)."),
        p::numbers("zip_q", "1", "[0.0, 0.0, 1.0]", 0.0, 1.0, "Reactive power ZIP fractions [Z, I, P]."),
    };
  }

  explicit Load(const ParamSet& ps) : ps_(ps) {
    scale_ = ps.number("scale");
    pf_ = ps.number("power_factor");
    for (const char* key : {"zip_p", "zip_q"}) {
      const auto& z = ps.numbers(key);
      if (z.size() != 3) ps.fail(key, "expected 3 fractions [Z, I, P], got " + std::to_string(z.size()));
      if (std::fabs(z[0] + z[1] + z[2] - 1.0) > 1e-9) ps.fail(key, "the fractions [Z, I, P] must sum to 1");
    }
    zp_ = ps.numbers("zip_p");
    zq_ = ps.numbers("zip_q");
    for (const char* key : {"p_phase_columns", "q_phase_columns"}) {
      auto n = ps.strings(key).size();
      if (n != 0 && n != 3) ps.fail(key, "expected 3 column names [a, b, c], got " + std::to_string(n));
    }
  }

  void init(const evgrid::RunInfo& run, const evgrid::DeviceDescription& self) override {
    trace_ = &run.traces->trace(ps_.string("trace"));
    auto col = [&](const std::string& key, const std::string& name) {
      try {
        return trace_->column(name);
      } catch (const evgrid::Error& e) {
        ps_.fail(key, e.what());
      }
    };
    for (int ph = 0; ph < evgrid::kPhases; ++ph) {
      connected_[ph] = self.phases.find(static_cast<char>('a' + ph)) != std::string::npos;
    }
    n_conn_ = 0;
    for (bool c : connected_) n_conn_ += c ? 1 : 0;
    const auto& pcols = ps_.strings("p_phase_columns");
    const auto& qcols = ps_.strings("q_phase_columns");
    per_phase_ = !pcols.empty();
    if (per_phase_) {
      for (int ph = 0; ph < 3; ++ph) {
        p_cols_[ph] = col("p_phase_columns", pcols[ph]);
        if (!qcols.empty()) q_cols_[ph] = col("q_phase_columns", qcols[ph]);
        if (!connected_[ph] && trace_->values(p_cols_[ph]) != std::vector<double>(trace_->size(), 0.0)) {
          ps_.fail("p_phase_columns", "phase " + std::string(1, static_cast<char>('a' + ph)) +
                                         " has power but the device connects to phases " + self.phases);
        }
      }
      has_q_ = !qcols.empty();
    } else {
      p_col_ = col("p_column", ps_.string("p_column"));
      has_q_ = !ps_.string("q_column").empty();
      if (has_q_) q_col_ = col("q_column", ps_.string("q_column"));
    }
    const double t_end = run.start_s + run.days * 86400.0;
    if (trace_->extrapolation() == evgrid::io::Extrapolation::error &&
        (trace_->first_time() > run.start_s || trace_->last_time() < t_end)) {
      ps_.fail("trace", "trace '" + ps_.string("trace") + "' (" + trace_->source() +
                            ") does not cover the run: expected samples from " +
                            evgrid::io::format_iso8601(run.start_s, run.utc_offset_min) + " to " +
                            evgrid::io::format_iso8601(t_end, run.utc_offset_min));
    }
  }

  std::vector<evgrid::PointStatus> status(double) const override {
    evgrid::PointStatus s;
    s.p_kw = last_.p_total_kw();
    s.q_kvar = last_.q_total_kvar();
    s.p_min_kw = s.p_max_kw = s.p_kw;
    s.q_min_kvar = s.q_max_kvar = s.q_kvar;
    return {s};
  }

  bool preview(double t0, double dt, std::span<double> p_kw, std::span<double> q_kvar) const override {
    for (std::size_t i = 0; i < p_kw.size(); ++i) {
      const evgrid::PhasePower b = nominal(t0 + static_cast<double>(i) * dt, dt);
      p_kw[i] = b.p_total_kw();
      q_kvar[i] = b.q_total_kvar();
    }
    return true;
  }

  evgrid::PhasePower step(double t, double dt, const evgrid::PortVoltage& v) override {
    const evgrid::PhasePower nom = nominal(t, dt);
    evgrid::PhasePower out;
    for (int ph = 0; ph < 3; ++ph) {
      if (!connected_[ph]) continue;
      const double vm = std::isfinite(v.v_pu[ph]) ? v.v_pu[ph] : 1.0;
      out.p_kw[ph] = nom.p_kw[ph] * (zp_[0] * vm * vm + zp_[1] * vm + zp_[2]);
      out.q_kvar[ph] = nom.q_kvar[ph] * (zq_[0] * vm * vm + zq_[1] * vm + zq_[2]);
    }
    last_ = out;
    return out;
  }

 private:
  /// Per-phase power at 1 pu: the trace's mean over [t, t + dt), scaled.
  evgrid::PhasePower nominal(double t, double dt) const {
    evgrid::PhasePower out;
    const double qfac = std::sqrt(1.0 - pf_ * pf_) / pf_;
    std::array<double, 3> p0{}, q0{};
    if (per_phase_) {
      for (int ph = 0; ph < 3; ++ph) {
        p0[ph] = scale_ * trace_->mean_over(p_cols_[ph], t, t + dt);
        q0[ph] = has_q_ ? scale_ * trace_->mean_over(q_cols_[ph], t, t + dt) : p0[ph] * qfac;
      }
    } else {
      const double p = scale_ * trace_->mean_over(p_col_, t, t + dt);
      const double q = has_q_ ? scale_ * trace_->mean_over(q_col_, t, t + dt) : p * qfac;
      for (int ph = 0; ph < 3; ++ph) {
        if (!connected_[ph]) continue;
        p0[ph] = p / n_conn_;
        q0[ph] = q / n_conn_;
      }
    }
    out.p_kw = p0;
    out.q_kvar = q0;
    return out;
  }

  ParamSet ps_;
  const evgrid::io::TimeSeries* trace_ = nullptr;
  double scale_ = 1, pf_ = 1;
  std::vector<double> zp_, zq_;
  bool per_phase_ = false, has_q_ = false;
  std::size_t p_col_ = 0, q_col_ = 0;
  std::array<std::size_t, 3> p_cols_{}, q_cols_{};
  std::array<bool, 3> connected_{true, true, true};
  int n_conn_ = 3;
  evgrid::PhasePower last_;
};

}  // namespace

EVGRID_PLUGIN(Load, device, "load", "1.0.0",
              "Uncontrollable load from a trace (balanced or per phase) with ZIP voltage dependence")
