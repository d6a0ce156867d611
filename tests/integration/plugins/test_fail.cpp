// Test controller: fails on purpose at control step `fail_at_step` — with an error (`mode =
// "error"`: the run ends failed, metrics.json says why) or by crashing (`mode = "abort"`: the
// process dies of SIGABRT). For the tests of how a study records failed and crashed runs.
#include <evgrid/sdk.hpp>

#include <cstdlib>
#include <string>

class TestFail final : public evgrid::Controller {
 public:
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {p::integer("fail_at_step", "1", 10, 0, 1000000, "Control step at which to fail."),
            p::string("mode", "error", "error|abort", "error: throw evgrid::Error; abort: crash (SIGABRT).")};
  }
  explicit TestFail(const evgrid::ParamSet& ps) : at_(ps.integer("fail_at_step")), abort_(ps.string("mode") == "abort") {}
  void compute(const evgrid::ControllerInput& in, evgrid::ControllerOutput&) override {
    if (in.k < at_) return;
    if (abort_) std::abort();
    throw evgrid::Error("test_fail: failing on purpose at control step " + std::to_string(in.k));
  }

 private:
  std::int64_t at_;
  bool abort_;
};

EVGRID_PLUGIN(TestFail, controller, "test_fail", "1.0.0", "Test controller: fails at a given control step")
