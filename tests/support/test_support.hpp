#pragma once
// Shared helpers for the tests: the real plugin registry and a minimal mission context.
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "vantage/config.hpp"
#include "vantage/context.hpp"
#include "vantage/registry.hpp"
#include "vantage/world_model.hpp"

namespace vantage::test {

/// The registry over the build's plugin folder (the plugins a user gets).
const PluginRegistry& registry();

/// A context over `map` with the Primesense camera, a 0.3 m target cube at (0, 0, 1) and an
/// open 6 x 6 x 3 m workspace; roles unset.
MissionContext makeContext(WorldModel& map);

/// Creates and configures plugin `name` of `role` with parameters from YAML text (defaults
/// for the rest), validated against its schema.
template <class T>
std::shared_ptr<T> makePlugin(Role role, const std::string& name, MissionContext& ctx, const std::string& yaml = "{}") {
  const PluginInfo& info = registry().find(role, name);
  ParamSet params = validateParams(info.schema, YAML::Load(yaml), "<test>", toString(role), {"type"}, &registry());
  auto p = registry().create<T>(role, name);
  configurePlugin(*p, role, ctx, params);
  return p;
}

/// Path of a file in the source tree.
std::string sourcePath(const std::string& relative);
/// A fresh, empty temporary directory for one test.
std::string tempDir(const std::string& name);

}  // namespace vantage::test
