#pragma once
// Declared parameters. A plugin (or a core config section) declares each of its parameters once;
// the declaration drives YAML validation, `vantage describe`, README tables and the resolved config.
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <variant>
#include <vector>

#include <Eigen/Core>

namespace YAML {
class Node;
}

namespace vantage {

enum class ParamType { Bool, Int, Double, String, Vector3, Plugin };
const char* toString(ParamType type);

struct NestedPlugin;
/// A Plugin-typed value: another plugin, with its own validated parameters (decorators such as
/// `robust` wrap an inner scorer this way).
using NestedPluginPtr = std::shared_ptr<const NestedPlugin>;
using ParamValue = std::variant<bool, long long, double, std::string, Eigen::Vector3d, NestedPluginPtr>;

/// Human-readable form of a value, as it would be written in YAML.
std::string formatValue(const ParamValue& value);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  /// nullopt: the parameter may stay unset (ParamSet::has() is false); never "required" —
  /// every parameter has a sensible default or is optional.
  std::optional<ParamValue> default_value;
  std::optional<double> min;  ///< inclusive bounds for Int/Double
  std::optional<double> max;
  std::vector<std::string> choices;  ///< allowed values for String, empty = any
  std::string unit;                  ///< e.g. "m", "deg", "" when dimensionless
  std::string doc;                   ///< one line
  int plugin_role = -1;              ///< Plugin type: the vantage::Role (as int) it must fill
  std::string plugin_default;        ///< Plugin type: the default plugin name

  // Fluent setters so declarations read as one statement.
  ParamSpec& range(double lo, double hi) { min = lo; max = hi; return *this; }
  ParamSpec& atLeast(double lo) { min = lo; return *this; }
  ParamSpec& oneOf(std::vector<std::string> c) { choices = std::move(c); return *this; }
  ParamSpec& withUnit(std::string u) { unit = std::move(u); return *this; }

  /// "in [0, 1]", "one of {a, b}", ">= 0", or "" when unconstrained.
  std::string constraint() const;
  /// Empty when `value` satisfies the range/choices, else the violated constraint.
  std::string check(const ParamValue& value) const;
};

class ParamSchema {
 public:
  ParamSpec& addBool(const std::string& name, bool def, const std::string& doc);
  ParamSpec& addInt(const std::string& name, long long def, const std::string& doc);
  ParamSpec& addDouble(const std::string& name, double def, const std::string& doc);
  ParamSpec& addString(const std::string& name, const std::string& def, const std::string& doc);
  ParamSpec& addVector3(const std::string& name, const Eigen::Vector3d& def, const std::string& doc);
  /// A nested plugin of role `role` (a vantage::Role), e.g. {type: gaussian, sigma: 0.2}.
  ParamSpec& addPlugin(const std::string& name, int role, const std::string& default_type, const std::string& doc);
  /// A parameter without default: unset unless the config gives it.
  ParamSpec& addOptional(const std::string& name, ParamType type, const std::string& doc);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;
  /// Names of all parameters, comma separated (for "expected one of" messages).
  std::string names() const;

 private:
  ParamSpec& add(ParamSpec spec);
  std::vector<ParamSpec> specs_;
};

/// The parameter table of a schema in Markdown (name, type, default, range, unit, description):
/// the table every plugin README and docs/config-reference.md carry, generated from the schema.
std::string markdownTable(const ParamSchema& schema);

/// Validated parameter values: every declared parameter with a default is present.
class ParamSet {
 public:
  ParamSet() = default;
  /// All defaults of `schema`.
  explicit ParamSet(const ParamSchema& schema);

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }

  // Typed access. Asking for an undeclared or unset name, or the wrong type, is a programming
  // error and throws std::logic_error naming the parameter.
  bool getBool(const std::string& name) const;
  long long getInt(const std::string& name) const;
  double getDouble(const std::string& name) const;  ///< Int values convert
  const std::string& getString(const std::string& name) const;
  Eigen::Vector3d getVector3(const std::string& name) const;
  const NestedPlugin& getPlugin(const std::string& name) const;

  /// Values in declaration order of `schema` (for writing the resolved config).
  YAML::Node toYaml(const ParamSchema& schema) const;
  const std::unordered_map<std::string, ParamValue>& values() const { return values_; }

 private:
  const ParamValue& at(const std::string& name) const;
  std::unordered_map<std::string, ParamValue> values_;
};

struct NestedPlugin {
  std::string type;
  ParamSet params;
  const ParamSchema* schema = nullptr;  ///< the plugin's declared schema (owned by the registry)
};

}  // namespace vantage
