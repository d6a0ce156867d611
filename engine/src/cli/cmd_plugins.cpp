#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "evgrid/engine/plugin_host.hpp"

namespace evgrid::cli {

void register_plugins_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("plugins", "List the plugins found, or describe one");
  auto describe = std::make_shared<std::string>();
  auto dirs = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--describe", *describe, "Print the parameters of plugin NAME");
  cmd->add_option("--plugin-path", *dirs, "Search this directory first (repeatable)");
  cmd->callback([=] {
    std::vector<std::filesystem::path> extra;
    for (const std::string& d : *dirs) extra.push_back(std::filesystem::absolute(d).lexically_normal());
    std::unique_ptr<PluginHost> host_ptr;
    try {
      host_ptr = std::make_unique<PluginHost>(extra);
    } catch (const Error& e) {
      fail(std::string("--plugin-path / EVGRID_PLUGIN_PATH: ") + e.what(), 2);
    }
    PluginHost& host = *host_ptr;
    if (!describe->empty()) {
      auto libs = host.find_any(*describe);
      if (libs.empty()) {
        std::string msg = "no plugin named '" + *describe + "'; searched:";
        for (const auto& d : host.search_path()) msg += " " + d.string();
        fail(msg, 2);
      }
      for (const auto& l : libs) std::cout << describe_plugin(*l);
      return;
    }
    auto libs = host.all();
    for (const auto& l : libs) {
      const std::string kind = l->kind() == PluginKind::Device
                                   ? std::string("device/") + role_name(l->role())
                                   : std::string(kind_name(l->kind()));
      std::printf("%-20s %-22s %-8s %s\n", kind.c_str(), l->name().c_str(), l->version().c_str(),
                  l->summary().c_str());
    }
    if (libs.empty()) {
      std::string msg = "no plugins found; searched:";
      for (const auto& d : host.search_path()) msg += " " + d.string();
      std::cerr << msg << "\n";
    }
    for (const auto& p : host.problems()) std::cerr << "warning: " << p.message << "\n";
    for (const auto& p : host.skipped()) std::cerr << "skipped " << p.file.string() << ": " << p.message << "\n";
  });
}

}  // namespace evgrid::cli
