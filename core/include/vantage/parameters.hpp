#pragma once
// Declared parameters. A plugin (or a core config section) declares each parameter once, bound to
// the member that holds it (as OMPL's declareParam binds a setter):
//
//   static void declareParameters(ParamBinder<HillClimb>& p) {
//     p.add("step_m", &HillClimb::step_m_, "distance to the six adjacent views").range(1e-3, 10).withUnit("m");
//     p.require("step_m < max_step_m", [](const HillClimb& h) { return h.step_m_ < h.max_step_m_; },
//               &HillClimb::step_m_, &HillClimb::max_step_m_);
//   }
//
// The default is the member's in-class initializer. The one declaration drives YAML validation
// (types, ranges, choices, cross-field constraints), `vantage describe`, the README tables, the
// resolved config, and writing the validated values into the object before configure().
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <typeindex>
#include <unordered_map>
#include <utility>
#include <variant>
#include <vector>

namespace YAML {
class Node;
}

namespace vantage {

class Plugin;
enum class Role : int;
/// The role a plugin interface fills (specialised in each roles/<role>.hpp).
template <class R>
struct RoleOf;
struct PluginInfo;

enum class ParamType { Bool, Int, Double, String, Vector3, Plugin };
const char* toString(ParamType type);

struct PluginConfig;
/// A Plugin-typed value: another plugin with its own validated parameters (decorators such as
/// `robust` wrap an inner scorer this way).
using PluginConfigPtr = std::shared_ptr<const PluginConfig>;
using ParamValue = std::variant<bool, long long, double, std::string, Eigen::Vector3d, PluginConfigPtr>;

/// Human-readable form of a value, as it would be written in YAML.
std::string formatValue(const ParamValue& value);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  /// nullopt: the parameter may stay unset (an std::optional member); never "required": every
  /// parameter has a sensible default or is optional.
  std::optional<ParamValue> default_value;
  std::optional<double> min;  ///< inclusive bounds for Int/Double
  std::optional<double> max;
  std::vector<std::string> choices;  ///< allowed values for String, empty = any
  std::string unit;                  ///< e.g. "m", "deg", "" when dimensionless
  std::string doc;                   ///< one line
  std::optional<Role> plugin_role;   ///< Plugin type: the role it must fill
  std::string plugin_default;        ///< Plugin type: the default plugin name
  /// Int: what the bound member can hold (an `int` member cannot take 1e10).
  double representable_min = -9.2e18, representable_max = 9.2e18;

  // Fluent setters so declarations read as one statement.
  ParamSpec& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  ParamSpec& atLeast(double lo) {
    min = lo;
    return *this;
  }
  ParamSpec& oneOf(std::vector<std::string> c) {
    choices = std::move(c);
    return *this;
  }
  ParamSpec& withUnit(std::string u) {
    unit = std::move(u);
    return *this;
  }

  /// "in [0, 1]", "one of {a, b}", ">= 0", or "" when unconstrained.
  std::string constraint() const;
  /// Empty when `value` satisfies the range/choices, else the violated constraint.
  std::string check(const ParamValue& value) const;
};

class ParamSet;

/// A constraint between parameters ("min_elevation_deg < max_elevation_deg"). Checked wherever a
/// config is validated (`vantage validate`, `vantage run`, sweep pre-validation).
struct ParamConstraint {
  std::vector<std::string> keys;  ///< the parameters it relates; their values appear in errors
  std::string description;
  std::function<bool(const ParamSet&)> holds;
};

/// Creates and configures the plugin a Plugin-typed parameter names (the mission's factory).
using PluginMaker = std::function<std::shared_ptr<Plugin>(const std::string& key, const PluginConfig& config)>;

class ParamSchema {
 public:
  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;
  /// Names of all parameters, comma separated (for "expected one of" messages).
  std::string names() const;
  const std::vector<ParamConstraint>& constraints() const { return constraints_; }
  /// The first declared constraint `values` violate, or nullptr.
  const ParamConstraint* firstViolated(const ParamSet& values) const;

  /// The type the schema was declared for (by ParamBinder<T>).
  std::type_index boundType() const { return bound_type_; }
  /// Writes `values` into `object`, which must be of boundType(). Plugin-typed parameters are
  /// created by `make` (nullptr: left alone).
  void apply(void* object, const ParamSet& values, const PluginMaker& make = nullptr) const;
  /// Same for a plugin whose schema this is.
  void apply(Plugin& plugin, const ParamSet& values, const PluginMaker& make = nullptr) const;

 private:
  template <class T>
  friend class ParamBinder;
  struct Binding {
    std::function<void(void*, const ParamValue&)> set;  // non-plugin parameters
    std::function<void(void*, std::shared_ptr<Plugin>)> set_plugin;
  };
  ParamSpec& add(ParamSpec spec, Binding binding);
  std::vector<ParamSpec> specs_;
  // Shared so that constraints (which apply values to a scratch object) survive copies.
  std::shared_ptr<std::vector<Binding>> bindings_ = std::make_shared<std::vector<Binding>>();
  std::vector<ParamConstraint> constraints_;
  std::type_index bound_type_ = typeid(void);
  std::function<void*(Plugin&)> downcast_;
};

/// The parameter table of a schema in Markdown (name, type, default, range, unit, description),
/// followed by its constraints: the table every plugin README and docs/config-reference.md carry.
std::string markdownTable(const ParamSchema& schema);

/// Validated parameter values: every declared parameter with a default is present.
class ParamSet {
 public:
  ParamSet() = default;
  /// All defaults of `schema`.
  explicit ParamSet(const ParamSchema& schema);

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
  /// Asking for an undeclared or unset name is a programming error (std::logic_error).
  const ParamValue& at(const std::string& name) const;

  // Typed access (for tools and tests; plugins get their values in bound members).
  bool getBool(const std::string& name) const;
  long long getInt(const std::string& name) const;
  double getDouble(const std::string& name) const;  ///< Int values convert
  const std::string& getString(const std::string& name) const;
  Eigen::Vector3d getVector3(const std::string& name) const;
  const PluginConfig& getPlugin(const std::string& name) const;

  /// Values in declaration order of `schema` (for writing the resolved config).
  YAML::Node toYaml(const ParamSchema& schema) const;
  const std::unordered_map<std::string, ParamValue>& values() const { return values_; }

 private:
  std::unordered_map<std::string, ParamValue> values_;
};

/// A plugin chosen in a config: its type name and validated parameters.
struct PluginConfig {
  std::string type;
  ParamSet params;
  const PluginInfo* info = nullptr;  ///< where it comes from (owned by the registry)
};

// --- binding ---------------------------------------------------------------------------------

namespace detail {
template <class M>
struct ParamTraits;
template <>
struct ParamTraits<bool> {
  static constexpr ParamType kType = ParamType::Bool;
  static ParamValue to(bool v) { return v; }
  static bool from(const ParamValue& v) { return std::get<bool>(v); }
};
template <class I>
struct IntTraits {
  static constexpr ParamType kType = ParamType::Int;
  static ParamValue to(I v) { return static_cast<long long>(v); }
  static I from(const ParamValue& v) { return static_cast<I>(std::get<long long>(v)); }
};
template <>
struct ParamTraits<int> : IntTraits<int> {};
template <>
struct ParamTraits<long long> : IntTraits<long long> {};
template <>
struct ParamTraits<unsigned long> : IntTraits<unsigned long> {};
template <>
struct ParamTraits<double> {
  static constexpr ParamType kType = ParamType::Double;
  static ParamValue to(double v) { return v; }
  static double from(const ParamValue& v) {
    if (auto* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
    return std::get<double>(v);
  }
};
/// The double with the fewest decimal digits that rounds to `v` (0.005f -> 0.005, not 0.00499999989).
double shortestDouble(float v);
template <>
struct ParamTraits<float> {
  static constexpr ParamType kType = ParamType::Double;
  static ParamValue to(float v) { return shortestDouble(v); }
  static float from(const ParamValue& v) { return static_cast<float>(ParamTraits<double>::from(v)); }
};
template <>
struct ParamTraits<std::string> {
  static constexpr ParamType kType = ParamType::String;
  static ParamValue to(const std::string& v) { return v; }
  static std::string from(const ParamValue& v) { return std::get<std::string>(v); }
};
template <>
struct ParamTraits<Eigen::Vector3d> {
  static constexpr ParamType kType = ParamType::Vector3;
  static ParamValue to(const Eigen::Vector3d& v) { return v; }
  static Eigen::Vector3d from(const ParamValue& v) { return std::get<Eigen::Vector3d>(v); }
};
template <class M>
struct IsOptional : std::false_type {};
template <class M>
struct IsOptional<std::optional<M>> : std::true_type {};
}  // namespace detail

/// Declares the parameters of T (a plugin or a config struct) bound to its members; see the
/// header comment. Names are checked here: a constraint naming an undeclared member, or a name
/// declared twice, is a std::logic_error when the schema is built (the registry builds every
/// plugin's schema when it scans the plugin folder, so such a typo never reaches a mission).
template <class T>
class ParamBinder {
 public:
  explicit ParamBinder(ParamSchema& schema) : schema_(schema), defaults_(std::make_unique<T>()) {
    schema_.bound_type_ = typeid(T);
    if constexpr (std::is_base_of_v<Plugin, T>)
      schema_.downcast_ = [](Plugin& p) -> void* { return static_cast<void*>(static_cast<T*>(&p)); };
  }

  /// A parameter held in `member`; its default is the member's value in a default T. An
  /// std::optional member makes an optional parameter (unset unless the config gives it).
  template <class M, class B>
  ParamSpec& add(const std::string& name, M B::*base_member, const std::string& doc) {
    static_assert(std::is_base_of_v<B, T>, "bind a member of the class (or of a base of it)");
    M T::*member = base_member;
    ParamSpec spec;
    spec.name = name;
    spec.doc = doc;
    ParamSchema::Binding b;
    if constexpr (detail::IsOptional<M>::value) {
      using V = typename M::value_type;
      spec.type = detail::ParamTraits<V>::kType;
      if ((defaults_.get()->*member).has_value())
        spec.default_value = detail::ParamTraits<V>::to(*(defaults_.get()->*member));
      b.set = [member](void* o, const ParamValue& v) { static_cast<T*>(o)->*member = detail::ParamTraits<V>::from(v); };
      limits<V>(spec);
    } else {
      spec.type = detail::ParamTraits<M>::kType;
      spec.default_value = detail::ParamTraits<M>::to(defaults_.get()->*member);
      b.set = [member](void* o, const ParamValue& v) { static_cast<T*>(o)->*member = detail::ParamTraits<M>::from(v); };
      limits<M>(spec);
    }
    remember(member, name);
    return schema_.add(std::move(spec), std::move(b));
  }

  /// A string parameter mapped onto an enum (or any value) member: `options` pairs each
  /// accepted word with its value; the default is the word of the member's default value.
  template <class E, class B>
  ParamSpec& choice(const std::string& name, E B::*base_member, std::vector<std::pair<std::string, E>> options,
                    const std::string& doc) {
    static_assert(std::is_base_of_v<B, T>, "bind a member of the class (or of a base of it)");
    E T::*member = base_member;
    ParamSpec spec;
    spec.name = name;
    spec.doc = doc;
    spec.type = ParamType::String;
    for (const auto& [word, value] : options) {
      spec.choices.push_back(word);
      if (value == defaults_.get()->*member && !spec.default_value) spec.default_value = ParamValue(word);
    }
    if (!spec.default_value) throw std::logic_error("parameter '" + name + "': the member's default is not a choice");
    ParamSchema::Binding b;
    b.set = [member, options](void* o, const ParamValue& v) {
      const auto& word = std::get<std::string>(v);
      for (const auto& [w, value] : options)
        if (w == word) static_cast<T*>(o)->*member = value;
    };
    remember(member, name);
    return schema_.add(std::move(spec), std::move(b));
  }

  /// A nested plugin of R's role (e.g. std::shared_ptr<Scorer>), created and configured by the
  /// mission before this object's configure(): {type: NAME, ...its parameters}.
  template <class R, class B>
  ParamSpec& plugin(const std::string& name, std::shared_ptr<R> B::*base_member, const std::string& default_type,
                    const std::string& doc) {
    static_assert(std::is_base_of_v<B, T>, "bind a member of the class (or of a base of it)");
    std::shared_ptr<R> T::*member = base_member;
    ParamSpec spec;
    spec.name = name;
    spec.doc = doc;
    spec.type = ParamType::Plugin;
    spec.plugin_role = RoleOf<R>::value;
    spec.plugin_default = default_type;
    ParamSchema::Binding b;
    b.set_plugin = [member, name](void* o, std::shared_ptr<Plugin> p) {
      auto typed = std::dynamic_pointer_cast<R>(p);
      if (!typed) throw std::logic_error("parameter '" + name + "': the nested plugin does not fill its role");
      static_cast<T*>(o)->*member = std::move(typed);
    };
    remember(member, name);
    return schema_.add(std::move(spec), std::move(b));
  }

  /// A constraint across parameters: `holds` sees an object with the validated values applied.
  /// `keys` are the members it relates (their names and values appear in the error).
  template <class... Keys>
  void require(const std::string& description, std::function<bool(const T&)> holds, Keys... keys) {
    ParamConstraint c;
    c.description = description;
    (c.keys.push_back(nameOf(keys)), ...);
    auto bindings = schema_.bindings_;
    std::vector<std::string> names;
    for (const auto& s : schema_.specs_) names.push_back(s.name);
    c.holds = [holds, bindings, names](const ParamSet& values) {
      auto scratch = std::make_unique<T>();
      for (std::size_t i = 0; i < names.size(); ++i)
        if (values.has(names[i]) && (*bindings)[i].set) (*bindings)[i].set(scratch.get(), values.at(names[i]));
      return holds(*scratch);
    };
    schema_.constraints_.push_back(std::move(c));
  }

 private:
  template <class V>
  static void limits(ParamSpec& spec) {
    if constexpr (std::is_integral_v<V> && !std::is_same_v<V, bool>) {
      spec.representable_min = double(std::numeric_limits<V>::min());
      spec.representable_max = std::min(9.2e18, double(std::numeric_limits<V>::max()));
    }
  }
  template <class M, class B>
  std::ptrdiff_t offsetOf(M B::*base_member) const {
    M T::*member = base_member;
    return reinterpret_cast<const char*>(&(defaults_.get()->*member)) - reinterpret_cast<const char*>(defaults_.get());
  }
  template <class M>
  void remember(M T::*member, const std::string& name) {
    offsets_.emplace_back(offsetOf(member), name);
  }
  template <class M, class B>
  std::string nameOf(M B::*member) const {
    const std::ptrdiff_t off = offsetOf(member);
    for (const auto& [o, n] : offsets_)
      if (o == off) return n;
    throw std::logic_error("a constraint names a member that is not a declared parameter");
  }

  ParamSchema& schema_;
  std::unique_ptr<T> defaults_;
  std::vector<std::pair<std::ptrdiff_t, std::string>> offsets_;
};

/// The schema of T: T::declareParameters(ParamBinder<T>&) run on a fresh binder.
template <class T>
ParamSchema schemaOf() {
  ParamSchema schema;
  ParamBinder<T> binder(schema);
  T::declareParameters(binder);
  return schema;
}

}  // namespace vantage
