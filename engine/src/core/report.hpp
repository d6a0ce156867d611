// The run's HTML report (report.html in the run directory): the metrics table and the plots a
// paper would show, as one self-contained file with inline SVG (no scripts, no network).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "evgrid/engine/observer.hpp"
#include "metrics.hpp"

namespace evgrid {

struct ReportSeries {
  std::string name;
  std::vector<double> x;  ///< hours since the run start (or any abscissa)
  std::vector<double> y;
};

struct ReportPlot {
  std::string title, x_label, y_label;
  std::vector<ReportSeries> series;
  bool step = false;  ///< draw as a step function (dispatch plan)
};

/// Writes report.html: `title`, the metrics table rows (label, controller, no control) and the
/// plots. Throws RunError if the file cannot be written.
void write_html_report(const std::filesystem::path& file, const std::string& title,
                       const std::vector<std::vector<std::string>>& table,
                       const std::vector<ReportPlot>& plots);

/// Collects what report.html plots beside the metrics: every device's power and every storage
/// device's SoC at each control step. write() is called once the run (and its counterfactual)
/// are done, with the final metrics.json text.
class ReportObserver final : public RunObserver {
 public:
  void on_start(const RunStart& s) override;
  void on_control_step(const ControlStepRecord& r) override;
  void on_physics_state(const PhysicsState& s) override;
  void on_end(const RunEnd& e) override;

  /// Writes `file`: the metrics table from `metrics_text`, the GCP power against the plan and
  /// the error CDF from `run` (and `no_control` if given), the batteries, their SoC, the charging
  /// stations, PV and loads (grouped by role).
  void write(const std::filesystem::path& file, const std::string& title, const std::string& controller_name,
             const std::string& metrics_text, const MetricsObserver& run, const MetricsObserver* no_control) const;

 private:
  void push_power();
  std::vector<DeviceDescription> devices_;
  double start_s_ = 0, period_s_ = 300;
  bool pending_ = false;
  std::vector<double> t_h_;
  std::vector<std::vector<double>> p_, soc_;  // [device][control step]
  std::vector<double> last_p_;
};

}  // namespace evgrid
