// evgrid/params.hpp — declared plugin parameters and the validated values a plugin receives.
//
// A plugin declares its parameters as a list of ParamSpec (name, type, unit, default, range,
// doc). Before a run the host checks the scenario's table for the plugin against that list: an
// unknown key, a wrong type, a value out of range, a missing required key or a path that does not
// exist is an InputError "FILE:LINE: ..." naming the plugin. The plugin then receives a ParamSet
// holding every declared parameter (given or defaulted), already of the declared type.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "evgrid/errors.hpp"
#include "evgrid/plugin.h"

namespace evgrid {

enum class ParamType : std::uint32_t {
  Double = EVGRID_PARAM_DOUBLE,
  Int = EVGRID_PARAM_INT,
  Bool = EVGRID_PARAM_BOOL,
  String = EVGRID_PARAM_STRING,
  Path = EVGRID_PARAM_PATH,
  Trace = EVGRID_PARAM_TRACE,
  DoubleArray = EVGRID_PARAM_DOUBLE_ARRAY,
  StringArray = EVGRID_PARAM_STRING_ARRAY,
  TableArray = EVGRID_PARAM_TABLE_ARRAY,
};

/// Human-readable name of a type, as used in error messages ("a number", "a string", ...).
const char* param_type_name(ParamType t);

/// Declaration of one parameter (the C++ side of EvgridParamSpec).
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  std::string unit;            ///< "kW", "s", "1" for dimensionless, "" for none
  std::string default_value;   ///< TOML literal; empty = required
  double min = -HUGE_VAL;      ///< inclusive, numbers only
  double max = HUGE_VAL;       ///< inclusive, numbers only
  std::string choices;         ///< strings: "a|b|c", empty = any
  std::string doc;
  std::vector<ParamSpec> fields;  ///< TableArray: the keys of each table
  bool required() const { return default_value.empty(); }
};

/// Convenience constructors for plugin authors:
///   evgrid::param::number("p_max_kw", "kW", 100.0, 0.0, 1e6, "Rated power.")
namespace param {
ParamSpec number(std::string name, std::string unit, double def, double min, double max,
                 std::string doc);
ParamSpec required_number(std::string name, std::string unit, double min, double max,
                          std::string doc);
ParamSpec integer(std::string name, std::string unit, std::int64_t def, double min, double max,
                  std::string doc);
ParamSpec boolean(std::string name, bool def, std::string doc);
ParamSpec string(std::string name, std::string def, std::string choices, std::string doc);
ParamSpec required_string(std::string name, std::string choices, std::string doc);
ParamSpec path(std::string name, std::string doc);          ///< required file path
ParamSpec optional_path(std::string name, std::string doc); ///< file path, "" = none
ParamSpec trace(std::string name, std::string doc);         ///< required trace name
ParamSpec optional_trace(std::string name, std::string doc);///< trace name, "" = none
ParamSpec numbers(std::string name, std::string unit, std::string def, double min, double max,
                  std::string doc);  ///< def is a TOML array literal such as "[1, 2]"
ParamSpec strings(std::string name, std::string def, std::string doc);
/// An array of tables, e.g. plugs = [{name = "ccs1", p_max_kw = 150}, ...]; each table is
/// checked against `fields` like a plugin table. Required (may be an empty array).
ParamSpec tables(std::string name, std::vector<ParamSpec> fields, std::string doc);
}  // namespace param

class ParamSet;

/// Where a value came from, for error messages.
struct SourceLocation {
  std::filesystem::path file;
  int line = 0;
};

/// The validated parameter values of one plugin instance. Every declared parameter is present.
/// Getters throw evgrid::Error when asked for an undeclared name or the wrong type (a plugin bug,
/// not a user error).
class ParamSet {
 public:
  using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<double>,
                             std::vector<std::string>, std::shared_ptr<const std::vector<ParamSet>>>;

  ParamSet() = default;
  /// `owner` names the plugin instance in messages, e.g. "devices.office (plugin load)".
  explicit ParamSet(std::string owner) : owner_(std::move(owner)) {}

  double number(const std::string& name) const;  ///< Double or Int parameter, as double
  std::int64_t integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& string(const std::string& name) const;  ///< String or Trace
  std::filesystem::path path(const std::string& name) const; ///< absolute path
  const std::vector<double>& numbers(const std::string& name) const;
  const std::vector<std::string>& strings(const std::string& name) const;
  /// TableArray: one ParamSet per table, in file order, every field present.
  const std::vector<ParamSet>& tables(const std::string& name) const;

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  /// True when the scenario gave the value (false: the declared default is used).
  bool given(const std::string& name) const;

  /// Throws InputError at the scenario line of `name` (or the plugin's table when the value was
  /// defaulted): for a plugin's own consistency checks, e.g. "soc_min must be below soc_max".
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;

  const std::string& owner() const { return owner_; }

  // Host side.
  void set(const std::string& name, Value v, SourceLocation where, bool given);
  const std::map<std::string, Value>& values() const { return values_; }
  SourceLocation location(const std::string& name) const;
  void set_table_location(SourceLocation where) { table_location_ = std::move(where); }

 private:
  const Value& get(const std::string& name) const;
  std::string owner_;
  std::map<std::string, Value> values_;
  std::map<std::string, SourceLocation> where_;
  std::map<std::string, bool> given_;
  SourceLocation table_location_;
};

}  // namespace evgrid
