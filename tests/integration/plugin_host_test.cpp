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
  EXPECT_NE(msg.find("plugin built for plugin API version 999 (it exports evgrid_plugin_entry_v999); this evgrid "
                     "expects version 3"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("evgrid_bad_api_version.so"), std::string::npos) << msg;
}

TEST(PluginHost, RefusesAnotherDescriptorLayout) {
  std::string msg = load_error("bad_struct_size");
  EXPECT_NE(msg.find("plugin descriptor layout mismatch: descriptor size 16"), std::string::npos) << msg;
}

TEST(PluginHost, RefusesALibraryWithoutEntryPoint) {
  std::string msg = load_error("no_entry");
  EXPECT_NE(msg.find("not an evgrid plugin: it exports no symbol 'evgrid_plugin_entry_v3'"), std::string::npos) << msg;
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
  const fs::path first = fs::path(EVGRID_TEST_BAD_PLUGIN_DIR) / "no_entry";
  PluginHost host({first});
  ASSERT_GE(host.search_path().size(), 2u);
  EXPECT_EQ(host.search_path()[0], first);
  EXPECT_EQ(host.search_path()[1], fs::path(EVGRID_TEST_PLUGIN_DIR));
  EXPECT_EQ(host.find(PluginKind::Device, "test_battery")->version(), "1.2.3");
  unsetenv("EVGRID_PLUGIN_PATH");
}

TEST(PluginHost, AMissingPluginFolderIsAnError) {
  unsetenv("EVGRID_PLUGIN_PATH");
  try {
    PluginHost host({"/nonexistent-plugin-folder"});
    FAIL() << "a missing plugin folder was accepted";
  } catch (const evgrid::PluginError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("plugin folder /nonexistent-plugin-folder (plugin path) does not exist"), std::string::npos) << msg;
  }
  setenv("EVGRID_PLUGIN_PATH", (std::string(EVGRID_TEST_PLUGIN_DIR) + ":/nonexistent-env-folder").c_str(), 1);
  try {
    PluginHost host;
    FAIL() << "a missing EVGRID_PLUGIN_PATH folder was accepted";
  } catch (const evgrid::PluginError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("/nonexistent-env-folder (in EVGRID_PLUGIN_PATH) does not exist"), std::string::npos) << msg;
  }
  unsetenv("EVGRID_PLUGIN_PATH");
}

TEST(PluginHost, FindsPluginsByEntryPointWhateverTheirFileNameAndNamesWhatItSkipped) {
  unsetenv("EVGRID_PLUGIN_PATH");
  // test-plugins holds libacme_storage.so (no evgrid_ prefix) beside the evgrid_*.so test plugins;
  // no_entry holds a library without an entry point.
  PluginHost host({fs::path(EVGRID_TEST_PLUGIN_DIR), fs::path(EVGRID_TEST_BAD_PLUGIN_DIR) / "no_entry"});
  auto acme = host.find(PluginKind::Device, "acme_storage");
  EXPECT_EQ(acme->file().filename(), "libacme_storage.so");
  EXPECT_EQ(acme->role(), evgrid::DeviceRole::Storage);
  EXPECT_EQ(host.find(PluginKind::Device, "test_battery")->role(), evgrid::DeviceRole::Storage);
  bool skipped_no_entry = false;
  for (const auto& p : host.skipped()) {
    if (p.file.filename() == "evgrid_no_entry.so") {
      skipped_no_entry = true;
      EXPECT_NE(p.message.find("not an evgrid plugin: it exports no symbol 'evgrid_plugin_entry_v3'"), std::string::npos)
          << p.message;
    }
  }
  EXPECT_TRUE(skipped_no_entry);
  try {
    host.find(PluginKind::Controller, "nothing_of_that_name");
    FAIL();
  } catch (const evgrid::PluginError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("skipped " + (fs::path(EVGRID_TEST_BAD_PLUGIN_DIR) / "no_entry" / "evgrid_no_entry.so").string() +
                       ": not an evgrid plugin"),
              std::string::npos)
        << msg;
  }
}

TEST(PluginHost, AShadowedPluginIsListedAsSkipped) {
  unsetenv("EVGRID_PLUGIN_PATH");
  // The built plugin folder twice under two spellings is one folder; the test folder's
  // test_battery is unique. Shadowing: the plugin folder holds `load`; a copy elsewhere is
  // shadowed by the first.
  const fs::path copy_dir = fs::temp_directory_path() / ("evgrid-shadow-" + std::to_string(getpid()));
  fs::create_directories(copy_dir);
  fs::copy_file(fs::path(EVGRID_PLUGIN_DIR) / "evgrid_device_load.so", copy_dir / "my_load_copy.so",
                fs::copy_options::overwrite_existing);
  PluginHost host({fs::path(EVGRID_PLUGIN_DIR), fs::path(EVGRID_PLUGIN_DIR) / ".", copy_dir});
  EXPECT_EQ(host.search_path().size(), 2u);  // the same folder is searched once
  EXPECT_EQ(host.find(PluginKind::Device, "load")->file().parent_path(), fs::path(EVGRID_PLUGIN_DIR));
  bool shadowed = false;
  for (const auto& p : host.skipped())
    if (p.file == copy_dir / "my_load_copy.so") shadowed = p.message.find("shadowed: device plugin 'load'") != std::string::npos;
  EXPECT_TRUE(shadowed);
  fs::remove_all(copy_dir);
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
