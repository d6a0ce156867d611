#include "run_files.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "evgrid/errors.hpp"

namespace evgrid {

namespace fs = std::filesystem;

void TimeseriesFile::on_start(const RunStart& s) {
  rec_ = std::make_unique<Recorder>(file_, std::vector<std::string>(s.columns.begin(), s.columns.end()), offset_);
}

void TimeseriesFile::on_physics_step(const PhysicsStepRecord& r) {
  rec_->begin_row(r.t_s);
  for (double v : r.values) rec_->value(v);
  rec_->end_row();
}

void TimeseriesFile::close() {
  if (rec_) rec_->close();
}

void SessionsFile::on_end(const RunEnd& e) {
  std::string s =
      "session_id,station,plug,arrival,departure,energy_kwh,soc_arrival,soc_departure,soc_target,"
      "target_met,capacity_kwh,unmet_kwh,note\n";
  for (const SessionRecord& r : e.sessions) {
    s += csv_field(r.session_id) + "," + csv_field(r.station) + "," + csv_field(r.plug) + ",";
    append_local_time(s, r.arrival_s, offset_);
    s += ',';
    append_local_time(s, r.departure_s, offset_);
    for (double v : {r.energy_kwh, r.soc_arrival, r.soc_departure, r.soc_target}) {
      s += ',';
      append_number(s, v);
    }
    s += r.target_met ? ",true," : ",false,";
    append_number(s, r.capacity_kwh);
    s += ',';
    append_number(s, r.unmet_kwh);
    s += "," + csv_field(r.note) + "\n";
  }
  std::ofstream f(file_, std::ios::binary);
  f << s;
  if (!f) throw RunError("cannot write " + file_.string());
}

void write_tracking_files(const fs::path& dir, double start_s, double period_s, int utc_offset_min,
                          const MetricsObserver& run, const MetricsObserver* nc) {
  const MetricsObserver::Periods& p = run.periods();
  std::string s = nc ? "time,p_disp_kw,p_gcp_kw,error_kw,no_control_p_gcp_kw,no_control_error_kw\n"
                     : "time,p_disp_kw,p_gcp_kw,error_kw\n";
  for (std::size_t y = 0; y < p.error.size(); ++y) {
    append_local_time(s, start_s + static_cast<double>(y) * period_s, utc_offset_min);
    for (double v : {p.disp[y], p.mean[y], p.error[y]}) {
      s += ',';
      append_number(s, v);
    }
    if (nc) {
      const MetricsObserver::Periods& q = nc->periods();
      s += ',';
      append_number(s, y < q.mean.size() ? q.mean[y] : kNaN);
      s += ',';
      append_number(s, y < q.error.size() ? q.error[y] : kNaN);
    }
    s += '\n';
  }
  auto write = [&](const fs::path& f, const std::string& text) {
    std::ofstream o(f, std::ios::binary);
    o << text;
    if (!o) throw RunError("cannot write " + f.string());
  };
  write(dir / "tracking_errors.csv", s);
  auto cdf = [](std::vector<double> e) {
    for (double& x : e) x = std::fabs(x);
    std::sort(e.begin(), e.end());
    return e;
  };
  const std::vector<double> a = cdf(p.error);
  const std::vector<double> b = nc ? cdf(nc->periods().error) : std::vector<double>{};
  s = nc ? "probability,abs_error_kw,no_control_abs_error_kw\n" : "probability,abs_error_kw\n";
  for (std::size_t i = 0; i < a.size(); ++i) {
    append_number(s, static_cast<double>(i + 1) / static_cast<double>(a.size()));
    s += ',';
    append_number(s, a[i]);
    if (nc) {
      s += ',';
      append_number(s, i < b.size() ? b[i] : kNaN);
    }
    s += '\n';
  }
  write(dir / "tracking_cdf.csv", s);
}

}  // namespace evgrid
