// evgrid — the command line. `evgrid --help` lists the subcommands.
#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

#include "cmd_calibrate.hpp"
#include "cmd_loadflow.hpp"
#include "cmd_msg.hpp"
#include "cmd_sensitivities.hpp"
#include "cmd_traffic.hpp"
#include "commands.hpp"
#include "evgrid/plugin.h"

int main(int argc, char** argv) {
  CLI::App app{"evgrid: a testbed for grid-aware control of EV charging stations and batteries"};
  app.require_subcommand(1);
  // EVGRID_VERSION: the project version (engine/src/cli/CMakeLists.txt).
  app.set_version_flag("--version", std::string("evgrid ") + EVGRID_VERSION + " (plugin API " +
                                        std::to_string(EVGRID_PLUGIN_API_VERSION) + ")");
  evgrid::cli::register_run_command(app);
  evgrid::cli::register_validate_command(app);
  evgrid::cli::register_plugins_command(app);
  evgrid::cli::register_synth_command(app);
  evgrid::cli::register_traffic_command(app);
  evgrid::cli::register_calibrate_command(app);
  evgrid::cli::register_msg_commands(app);
  evgrid::cli::register_plan_command(app);
  evgrid::cli::register_loadflow_command(app);
  evgrid::cli::register_sensitivities_command(app);
  evgrid::cli::register_new_command(app);
  evgrid::cli::register_forecast_command(app);
  evgrid::cli::register_compare_command(app);
  evgrid::cli::register_study_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message; a usage error exits 2 like every other bad input (CLI11's own
    // codes, 100 and up, would say nothing to a script), --help and --version 0, a command's
    // RuntimeError its own code.
    const int rc = app.exit(e);
    if (dynamic_cast<const CLI::RuntimeError*>(&e) != nullptr || rc == 0) return rc;
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "evgrid: out of memory" << std::endl;
    return 1;
  } catch (const std::exception& e) {
    // Nothing may end evgrid with an uncaught exception (an abort): an error no command turned
    // into its own message is an internal error.
    std::cerr << "evgrid: internal error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
