// The seed paper's own "without control" figures (its Table of tracking errors): the controlled
// run with the batteries' contribution removed and the AC load flow solved again at every
// physics step, everything else (EV charging as controlled, PV, loads) as it was. Beside the
// testbed's own counterfactual (a second run with no controller, where the EVs charge as they
// request), it shows how much of the no-control error is the batteries' and how the paper's
// factors were built. Internal to the engine; metrics.json "no_control_paper".
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "evgrid/engine/observer.hpp"

namespace evgrid {

class StorageRemovedReplay final : public RunObserver {
 public:
  void on_start(const RunStart& s) override;
  void on_control_step(const ControlStepRecord& r) override;
  void on_physics_state(const PhysicsState& s) override;

  /// Solves the grid of `sc` again at every recorded physics step with every storage device's
  /// power set to zero, and returns the metrics section of that replay: "tracking",
  /// "tracking_30s", "energy" and "grid" (the EV and battery figures would be the controlled
  /// run's and are left out). Throws RunError if a solve fails.
  nlohmann::ordered_json replay(const Scenario& sc) const;

 private:
  const Scenario* scenario_ = nullptr;
  std::vector<DeviceDescription> devices_;
  std::vector<std::string> columns_;
  struct Step {
    std::int64_t k;
    double p_disp_kw;
    int step_in_period;
  };
  std::vector<Step> steps_;
  std::vector<double> t_s_;
  double dt_s_ = 0;
  std::vector<PhasePower> power_;  // [physics step][device], flattened
};

}  // namespace evgrid
