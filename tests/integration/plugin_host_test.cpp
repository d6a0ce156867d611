#include <gtest/gtest.h>

#include <cstdlib>

#include "evgrid/engine/plugin_host.hpp"
#include "evgrid/sdk.hpp"

namespace fs = std::filesystem;
using evgrid::PluginHost;
using evgrid::PluginKind;
using evgrid::PluginLibrary;

namespace {

std::string load_error(const std::string& which) {
  fs::path dir = fs::path(EVGRID_TEST_BAD_PLUGIN_DIR) / which;
  fs::path file = dir / ("evgrid_" + which + ".so");
  try {
    PluginLibrary::open(file);
  } catch (const evgrid::PluginError& e) {
    return e.what();
  }
  return "";
}

TEST(PluginHost, FindsTheBuiltPluginsWithoutEnvironment) {
  unsetenv("EVGRID_PLUGIN_PATH");
  PluginHost host({fs::path(EVGRID_PLUGIN_DIR)});
  auto libs = host.all();
  std::vector<std::string> names;
  for (const auto& l : libs) names.push_back(std::string(evgrid::kind_name(l->kind())) + "/" + l->name());
  for (const char* want : {"device/load", "controller/uncontrolled", "planner/csv_plan", "estimator/ideal",
                           "forecaster/persistence"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  }
  auto load = host.find(PluginKind::Device, "load");
  EXPECT_EQ(load->version(), "1.0.0");
  EXPECT_FALSE(load->parameters().empty());
  EXPECT_EQ(load->parameters()[0].name, "trace");
  EXPECT_TRUE(load->parameters()[0].required());
  EXPECT_EQ(host.problems().size(), 0u);
}

TEST(PluginHost, RefusesAnotherApiVersion) {
  std::string msg = load_error("bad_api_version");
  EXPECT_NE(msg.find("plugin built for plugin API version 999; this evgrid expects version 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("evgrid_bad_api_version.so"), std::string::npos) << msg;
}

TEST(PluginHost, RefusesAnotherDescriptorLayout) {
  std::string msg = load_error("bad_struct_size");
  EXPECT_NE(msg.find("plugin descriptor layout mismatch: descriptor size 16"), std::string::npos) << msg;
}

TEST(PluginHost, RefusesALibraryWithoutEntryPoint) {
  std::string msg = load_error("no_entry");
  EXPECT_NE(msg.find("not an evgrid plugin: it exports no symbol 'evgrid_plugin_entry_v1'"), std::string::npos) << msg;
}

TEST(PluginHost, UnusableLibrariesAreReportedNotFatal) {
  PluginHost host({fs::path(EVGRID_TEST_BAD_PLUGIN_DIR) / "bad_api_version", fs::path(EVGRID_PLUGIN_DIR)});
  EXPECT_NO_THROW(host.find(PluginKind::Device, "load"));
  ASSERT_EQ(host.problems().size(), 1u);
  try {
    host.find(PluginKind::Controller, "future_controller");
    FAIL();
  } catch (const evgrid::PluginError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("no controller plugin named 'future_controller'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("could not load"), std::string::npos) << msg;
    EXPECT_NE(msg.find("API version 999"), std::string::npos) << msg;
  }
}

TEST(PluginHost, EnvironmentPathComesBeforeInstallDir) {
  setenv("EVGRID_PLUGIN_PATH", EVGRID_TEST_PLUGIN_DIR, 1);
  PluginHost host({"/nonexistent-first"});
  ASSERT_GE(host.search_path().size(), 2u);
  EXPECT_EQ(host.search_path()[0], fs::path("/nonexistent-first"));
  EXPECT_EQ(host.search_path()[1], fs::path(EVGRID_TEST_PLUGIN_DIR));
  EXPECT_EQ(host.find(PluginKind::Device, "test_battery")->version(), "1.2.3");
  unsetenv("EVGRID_PLUGIN_PATH");
}

TEST(PluginHost, CreatesAnInstanceWithParameters) {
  PluginHost host({fs::path(EVGRID_TEST_PLUGIN_DIR)});
  auto lib = host.find(PluginKind::Controller, "test_setpoint");
  evgrid::ParamSet ps("test");
  ps.set("p_kw", 3.0, {}, true);
  ps.set("q_kvar", -1.0, {}, true);
  auto ctl = PluginHost::create<evgrid::Controller>(lib, ps);
  evgrid::ControllerOutput out;
  out.setpoints = {{evgrid::Setpoint{}}};
  ctl->compute(evgrid::ControllerInput{}, out);
  EXPECT_EQ(out.setpoints[0][0].p_kw, 3.0);
  EXPECT_EQ(out.setpoints[0][0].q_kvar, -1.0);
}

TEST(PluginHost, MissingParameterIsACleanError) {
  PluginHost host({fs::path(EVGRID_TEST_PLUGIN_DIR)});
  auto lib = host.find(PluginKind::Controller, "test_setpoint");
  evgrid::ParamSet ps("controller (plugin test_setpoint)");  // p_kw missing: a host bug, reported
  EXPECT_THROW(PluginHost::create<evgrid::Controller>(lib, ps), evgrid::PluginError);
}

}  // namespace
