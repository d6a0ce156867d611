// evgrid/engine/plugin_host.hpp — finds, checks and loads plugin shared libraries.
//
// Search path, in order: the scenario's `plugin_path` entries, then the directories in the
// environment variable EVGRID_PLUGIN_PATH (':'-separated), then the install folder
// <dir of the evgrid binary>/../lib/evgrid/plugins — which, in the build tree, is where the
// plugins are built, so `build/.../bin/evgrid` finds them without any environment variable.
// A folder named in plugin_path, --plugin-path or EVGRID_PLUGIN_PATH that does not exist is a
// PluginError; the install folder is skipped when absent (a program outside the evgrid layout).
//
// A plugin library is any shared library (*.so, *.so.N) in one of these directories that exports
// the entry point evgrid_plugin_entry_v<N> (read from its dynamic symbol table before anything
// is loaded), whatever its file name. Other shared libraries are skipped and listed by
// skipped() with the reason; when two libraries declare the same kind and name, the first in
// search order is used and the other is listed as shadowed.
//
// Loading checks the C entry point (evgrid/plugin.h): another API version, another descriptor
// layout or a device without a role is a PluginError that names the file, what it found and what
// this evgrid expects.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "evgrid/params.hpp"
#include "evgrid/plugin.h"
#include "evgrid/types.hpp"

namespace evgrid {

enum class PluginKind { Device, Forecaster, Controller, Planner, Estimator };

const char* kind_name(PluginKind k);  ///< "device", "forecaster", ...
std::optional<PluginKind> kind_from_name(const std::string& s);

class PluginHost;

/// A loaded plugin library. Keeps the library mapped while alive; instances it created must be
/// destroyed first (PluginInstance holds a shared_ptr to its library for that reason).
class PluginLibrary {
 public:
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  /// Opens and checks one file. Throws PluginError.
  static std::shared_ptr<PluginLibrary> open(const std::filesystem::path& file);

  const std::filesystem::path& file() const { return file_; }
  const EvgridPluginDescriptor& descriptor() const { return *desc_; }
  PluginKind kind() const { return kind_; }
  std::string name() const { return desc_->name; }
  std::string version() const { return desc_->version; }
  std::string summary() const { return desc_->summary; }
  /// A device plugin's declared role (DeviceRole::Other for the other kinds, which have none).
  DeviceRole role() const {
    return kind_ == PluginKind::Device ? static_cast<DeviceRole>(desc_->device_role) : DeviceRole::Other;
  }
  /// The declared parameters, copied from the descriptor.
  const std::vector<ParamSpec>& parameters() const { return params_; }

 private:
  PluginLibrary() = default;
  /// open() without the entry-point check (the caller made it).
  static std::shared_ptr<PluginLibrary> load(const std::filesystem::path& file);
  friend class PluginHost;
  static std::vector<ParamSpec> read_specs(const std::filesystem::path& file,
                                           const EvgridParamSpec* specs, uint32_t n, int depth);
  std::filesystem::path file_;
  void* handle_ = nullptr;
  const EvgridPluginDescriptor* desc_ = nullptr;
  PluginKind kind_ = PluginKind::Device;
  std::vector<ParamSpec> params_;
};

/// One instance of a plugin, of base type T (evgrid::Device, evgrid::Controller, ...).
template <class T>
class PluginInstance {
 public:
  PluginInstance() = default;
  PluginInstance(std::shared_ptr<PluginLibrary> lib, T* obj) : lib_(std::move(lib)), obj_(obj) {}
  PluginInstance(PluginInstance&& o) noexcept : lib_(std::move(o.lib_)), obj_(o.obj_) {
    o.obj_ = nullptr;
  }
  PluginInstance& operator=(PluginInstance&& o) noexcept {
    if (this != &o) {
      reset();
      lib_ = std::move(o.lib_);
      obj_ = o.obj_;
      o.obj_ = nullptr;
    }
    return *this;
  }
  ~PluginInstance() { reset(); }
  T* operator->() const { return obj_; }
  T& operator*() const { return *obj_; }
  T* get() const { return obj_; }
  explicit operator bool() const { return obj_ != nullptr; }
  const PluginLibrary& library() const { return *lib_; }

 private:
  void reset() {
    if (obj_ != nullptr) lib_->descriptor().destroy(static_cast<void*>(obj_));
    obj_ = nullptr;
  }
  std::shared_ptr<PluginLibrary> lib_;
  T* obj_ = nullptr;
};

/// Something found on the search path that could not be used (for `evgrid plugins`).
struct PluginProblem {
  std::filesystem::path file;
  std::string message;
};

class PluginHost {
 public:
  /// `extra_dirs` come first (a scenario's plugin_path, --plugin-path; already absolute).
  /// Throws PluginError if one of them or of EVGRID_PLUGIN_PATH is not a directory.
  explicit PluginHost(std::vector<std::filesystem::path> extra_dirs = {});

  /// The directories searched, in order (existing or not).
  const std::vector<std::filesystem::path>& search_path() const { return dirs_; }

  /// Every usable plugin on the search path (first of each kind+name), sorted by kind and name.
  std::vector<std::shared_ptr<PluginLibrary>> all();
  /// Files that export an evgrid entry point but could not be used (another API version,
  /// another layout, a failed load), with the reason.
  const std::vector<PluginProblem>& problems();
  /// Shared libraries on the search path that were not used, with the reason: no evgrid entry
  /// point (not a plugin), or shadowed by a plugin of the same kind and name found earlier.
  const std::vector<PluginProblem>& skipped();

  /// The plugin of that kind and name. Throws PluginError saying what was asked for, where it
  /// looked and what it found (other kinds of that name, or the available names of that kind).
  std::shared_ptr<PluginLibrary> find(PluginKind kind, const std::string& name);
  /// Any kind; nullptr when none. Used by `evgrid plugins --describe NAME`.
  std::vector<std::shared_ptr<PluginLibrary>> find_any(const std::string& name);

  /// Creates an instance from validated parameters. Throws InputError when the plugin rejects
  /// its parameters (its message), PluginError on any other failure.
  template <class T>
  static PluginInstance<T> create(const std::shared_ptr<PluginLibrary>& lib,
                                  const ParamSet& params) {
    return PluginInstance<T>(lib, static_cast<T*>(create_raw(*lib, params)));
  }

  /// The default install folder: <dir of this executable>/../lib/evgrid/plugins.
  static std::filesystem::path install_dir();

 private:
  static void* create_raw(const PluginLibrary& lib, const ParamSet& params);
  void scan();
  std::vector<std::filesystem::path> dirs_;
  bool scanned_ = false;
  std::vector<std::shared_ptr<PluginLibrary>> libs_;
  std::vector<PluginProblem> problems_;
  std::vector<PluginProblem> skipped_;
};

/// Formats a plugin's parameter table for `evgrid plugins --describe`.
std::string describe_plugin(const PluginLibrary& lib);

}  // namespace evgrid
