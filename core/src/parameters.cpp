#include "vantage/parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "vantage/registry.hpp"

namespace vantage {

const char* toString(ParamType type) {
  switch (type) {
    case ParamType::Bool:
      return "bool";
    case ParamType::Int:
      return "int";
    case ParamType::Double:
      return "double";
    case ParamType::String:
      return "string";
    case ParamType::Vector3:
      return "vector3";
    case ParamType::Plugin:
      return "plugin";
  }
  return "?";
}

namespace {
std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}
}  // namespace

namespace detail {
double shortestDouble(float v) {
  for (int digits = 1; digits < 10; ++digits) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", digits, double(v));
    const double d = std::strtod(buf, nullptr);
    if (static_cast<float>(d) == v) return d;
  }
  return double(v);
}
}  // namespace detail

std::string formatValue(const ParamValue& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(long long i) const { return std::to_string(i); }
    std::string operator()(double d) const { return formatNumber(d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const Eigen::Vector3d& v) const {
      return "[" + formatNumber(v.x()) + ", " + formatNumber(v.y()) + ", " + formatNumber(v.z()) + "]";
    }
    std::string operator()(const PluginConfigPtr& p) const { return p ? "{type: " + p->type + "}" : "(none)"; }
  };
  return std::visit(Visitor{}, value);
}

std::string ParamSpec::constraint() const {
  if (!choices.empty()) {
    std::string s = "one of {";
    for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
    return s + "}";
  }
  if (min && max) return "in [" + formatNumber(*min) + ", " + formatNumber(*max) + "]";
  if (min) return ">= " + formatNumber(*min);
  if (max) return "<= " + formatNumber(*max);
  return "";
}

std::string ParamSpec::check(const ParamValue& value) const {
  double v = 0;
  if (auto* i = std::get_if<long long>(&value))
    v = static_cast<double>(*i);
  else if (auto* d = std::get_if<double>(&value))
    v = *d;
  else if (auto* s = std::get_if<std::string>(&value)) {
    if (choices.empty()) return "";
    for (const auto& c : choices)
      if (c == *s) return "";
    return constraint();
  } else if (auto* e = std::get_if<Eigen::Vector3d>(&value)) {
    return e->allFinite() ? "" : "three finite numbers";
  } else {
    return "";
  }
  if (!std::isfinite(v)) return "a finite number";
  if ((min && v < *min) || (max && v > *max)) return constraint();
  if (type == ParamType::Int && (v < representable_min || v > representable_max))
    return "in [" + formatNumber(representable_min) + ", " + formatNumber(representable_max) +
           "] (what the parameter can hold)";
  return "";
}

ParamSpec& ParamSchema::add(ParamSpec spec, Binding binding) {
  for (const auto& s : specs_)
    if (s.name == spec.name) throw std::logic_error("parameter '" + spec.name + "' declared twice");
  specs_.push_back(std::move(spec));
  bindings_->push_back(std::move(binding));
  return specs_.back();
}

const ParamSpec* ParamSchema::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

std::string ParamSchema::names() const {
  std::string s;
  for (std::size_t i = 0; i < specs_.size(); ++i) s += (i ? ", " : "") + specs_[i].name;
  return s.empty() ? "(none)" : s;
}

const ParamConstraint* ParamSchema::firstViolated(const ParamSet& values) const {
  for (const auto& c : constraints_)
    if (!c.holds(values)) return &c;
  return nullptr;
}

void ParamSchema::apply(void* object, const ParamSet& values, const PluginMaker& make) const {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const ParamSpec& spec = specs_[i];
    if (!values.has(spec.name)) continue;
    const Binding& b = (*bindings_)[i];
    if (spec.type == ParamType::Plugin) {
      if (make) b.set_plugin(object, make(spec.name, values.getPlugin(spec.name)));
    } else {
      b.set(object, values.at(spec.name));
    }
  }
}

void ParamSchema::apply(Plugin& plugin, const ParamSet& values, const PluginMaker& make) const {
  if (!downcast_) throw std::logic_error("this schema was not declared for a plugin");
  apply(downcast_(plugin), values, make);
}

std::string markdownTable(const ParamSchema& schema) {
  std::string t = "| parameter | type | default | range | unit | description |\n|---|---|---|---|---|---|\n";
  if (schema.specs().empty()) return t + "| (none) | | | | | |\n";
  for (const auto& s : schema.specs()) {
    const std::string def = s.type == ParamType::Plugin ? "{type: " + s.plugin_default + "}"
                            : s.default_value           ? formatValue(*s.default_value)
                                                        : "(unset)";
    t += "| `" + s.name + "` | " + toString(s.type) + " | `" + def + "` | " + s.constraint() + " | " + s.unit + " | " +
         s.doc + " |\n";
  }
  if (!schema.constraints().empty()) {
    t += "\nConstraints:";
    for (const auto& c : schema.constraints()) t += " `" + c.description + "`;";
    t.back() = '\n';
  }
  return t;
}

ParamSet::ParamSet(const ParamSchema& schema) {
  for (const auto& s : schema.specs())
    if (s.default_value) values_[s.name] = *s.default_value;
}

const ParamValue& ParamSet::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("parameter '" + name + "' is not set");
  return it->second;
}

template <class T>
static const T& typed(const ParamValue& v, const std::string& name, const char* want) {
  if (auto* p = std::get_if<T>(&v)) return *p;
  throw std::logic_error("parameter '" + name + "' is not of type " + want);
}

bool ParamSet::getBool(const std::string& name) const { return typed<bool>(at(name), name, "bool"); }
long long ParamSet::getInt(const std::string& name) const { return typed<long long>(at(name), name, "int"); }
double ParamSet::getDouble(const std::string& name) const {
  const auto& v = at(name);
  if (auto* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  return typed<double>(v, name, "double");
}
const std::string& ParamSet::getString(const std::string& name) const {
  return typed<std::string>(at(name), name, "string");
}
Eigen::Vector3d ParamSet::getVector3(const std::string& name) const {
  return typed<Eigen::Vector3d>(at(name), name, "vector3");
}
const PluginConfig& ParamSet::getPlugin(const std::string& name) const {
  const PluginConfigPtr& p = typed<PluginConfigPtr>(at(name), name, "plugin");
  if (!p) throw std::logic_error("parameter '" + name + "' holds no plugin");
  return *p;
}

YAML::Node ParamSet::toYaml(const ParamSchema& schema) const {
  YAML::Node node(YAML::NodeType::Map);
  for (const auto& spec : schema.specs()) {
    auto it = values_.find(spec.name);
    if (it == values_.end()) continue;
    const ParamValue& v = it->second;
    if (auto* b = std::get_if<bool>(&v))
      node[spec.name] = *b;
    else if (auto* i = std::get_if<long long>(&v))
      node[spec.name] = *i;
    else if (auto* d = std::get_if<double>(&v))
      node[spec.name] = *d;
    else if (auto* s = std::get_if<std::string>(&v))
      node[spec.name] = *s;
    else if (auto* e = std::get_if<Eigen::Vector3d>(&v)) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (int k = 0; k < 3; ++k) seq.push_back((*e)[k]);
      seq.SetStyle(YAML::EmitterStyle::Flow);
      node[spec.name] = seq;
    } else if (auto* np = std::get_if<PluginConfigPtr>(&v)) {
      YAML::Node inner(YAML::NodeType::Map);
      inner["type"] = (*np)->type;
      if ((*np)->info)
        for (const auto& kv : (*np)->params.toYaml((*np)->info->schema)) inner[kv.first] = kv.second;
      node[spec.name] = inner;
    }
  }
  return node;
}

}  // namespace vantage
