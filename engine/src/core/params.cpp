#include "evgrid/params.hpp"

#include <charconv>

namespace evgrid {

const char* param_type_name(ParamType t) {
  switch (t) {
    case ParamType::Double: return "a number";
    case ParamType::Int: return "an integer";
    case ParamType::Bool: return "a boolean (true or false)";
    case ParamType::String: return "a string";
    case ParamType::Path: return "a file path (string)";
    case ParamType::Trace: return "the name of a [traces.NAME] table (string)";
    case ParamType::DoubleArray: return "an array of numbers";
    case ParamType::StringArray: return "an array of strings";
    case ParamType::TableArray: return "an array of tables";
  }
  return "a value";
}

namespace param {

static std::string number_literal(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back to v
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // stays a TOML float
  return s;
}

static std::string string_literal(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

ParamSpec number(std::string name, std::string unit, double def, double min, double max,
                 std::string doc) {
  return {std::move(name), ParamType::Double, std::move(unit), number_literal(def), min, max, "",
          std::move(doc), {}};
}
ParamSpec required_number(std::string name, std::string unit, double min, double max,
                          std::string doc) {
  return {std::move(name), ParamType::Double, std::move(unit), "", min, max, "", std::move(doc), {}};
}
ParamSpec integer(std::string name, std::string unit, std::int64_t def, double min, double max,
                  std::string doc) {
  return {std::move(name), ParamType::Int, std::move(unit), std::to_string(def), min, max, "",
          std::move(doc), {}};
}
ParamSpec boolean(std::string name, bool def, std::string doc) {
  return {std::move(name), ParamType::Bool, "", def ? "true" : "false", -HUGE_VAL, HUGE_VAL, "",
          std::move(doc), {}};
}
ParamSpec string(std::string name, std::string def, std::string choices, std::string doc) {
  return {std::move(name), ParamType::String, "", string_literal(def), -HUGE_VAL, HUGE_VAL,
          std::move(choices), std::move(doc), {}};
}
ParamSpec required_string(std::string name, std::string choices, std::string doc) {
  return {std::move(name), ParamType::String, "", "", -HUGE_VAL, HUGE_VAL, std::move(choices),
          std::move(doc), {}};
}
ParamSpec path(std::string name, std::string doc) {
  return {std::move(name), ParamType::Path, "", "", -HUGE_VAL, HUGE_VAL, "", std::move(doc), {}};
}
ParamSpec optional_path(std::string name, std::string doc) {
  return {std::move(name), ParamType::Path, "", "\"\"", -HUGE_VAL, HUGE_VAL, "", std::move(doc), {}};
}
ParamSpec trace(std::string name, std::string doc) {
  return {std::move(name), ParamType::Trace, "", "", -HUGE_VAL, HUGE_VAL, "", std::move(doc), {}};
}
ParamSpec optional_trace(std::string name, std::string doc) {
  return {std::move(name), ParamType::Trace, "", "\"\"", -HUGE_VAL, HUGE_VAL, "", std::move(doc), {}};
}
ParamSpec numbers(std::string name, std::string unit, std::string def, double min, double max,
                  std::string doc) {
  return {std::move(name), ParamType::DoubleArray, std::move(unit), std::move(def), min, max, "",
          std::move(doc), {}};
}
ParamSpec strings(std::string name, std::string def, std::string doc) {
  return {std::move(name), ParamType::StringArray, "", std::move(def), -HUGE_VAL, HUGE_VAL, "",
          std::move(doc), {}};
}

ParamSpec tables(std::string name, std::vector<ParamSpec> fields, std::string doc) {
  return {std::move(name), ParamType::TableArray, "", "", -HUGE_VAL, HUGE_VAL, "", std::move(doc),
          std::move(fields)};
}

}  // namespace param

const ParamSet::Value& ParamSet::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    throw Error(owner_ + ": plugin asked for parameter '" + name + "', which it does not declare");
  }
  return it->second;
}

template <class T>
static const T& as(const ParamSet::Value& v, const std::string& owner, const std::string& name,
                   const char* what) {
  if (const T* p = std::get_if<T>(&v)) return *p;
  throw Error(owner + ": parameter '" + name + "' is not " + what);
}

double ParamSet::number(const std::string& name) const {
  const Value& v = get(name);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return as<double>(v, owner_, name, "a number");
}
std::int64_t ParamSet::integer(const std::string& name) const {
  return as<std::int64_t>(get(name), owner_, name, "an integer");
}
bool ParamSet::boolean(const std::string& name) const {
  return as<bool>(get(name), owner_, name, "a boolean");
}
const std::string& ParamSet::string(const std::string& name) const {
  return as<std::string>(get(name), owner_, name, "a string");
}
std::filesystem::path ParamSet::path(const std::string& name) const {
  return std::filesystem::path(as<std::string>(get(name), owner_, name, "a path"));
}
const std::vector<double>& ParamSet::numbers(const std::string& name) const {
  return as<std::vector<double>>(get(name), owner_, name, "an array of numbers");
}
const std::vector<std::string>& ParamSet::strings(const std::string& name) const {
  return as<std::vector<std::string>>(get(name), owner_, name, "an array of strings");
}

const std::vector<ParamSet>& ParamSet::tables(const std::string& name) const {
  return *as<std::shared_ptr<const std::vector<ParamSet>>>(get(name), owner_, name, "an array of tables");
}

bool ParamSet::given(const std::string& name) const {
  auto it = given_.find(name);
  return it != given_.end() && it->second;
}

SourceLocation ParamSet::location(const std::string& name) const {
  auto it = where_.find(name);
  // A value's own line, or the command-line argument (--set, no line) that gave it.
  if (it != where_.end() && (it->second.line > 0 || (!it->second.file.empty() && it->second.file != table_location_.file)))
    return it->second;
  return table_location_;
}

void ParamSet::fail(const std::string& name, const std::string& message) const {
  SourceLocation where = location(name);
  throw InputError(where.file, where.line, owner_ + ": " + name + ": " + message);
}

void ParamSet::set(const std::string& name, Value v, SourceLocation where, bool given) {
  values_[name] = std::move(v);
  where_[name] = std::move(where);
  given_[name] = given;
}

}  // namespace evgrid
