#pragma once
// Shared helpers for the tests: the real plugin registry, a planning context and plugin makers.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vantage/config.hpp"
#include "vantage/context.hpp"
#include "vantage/plugin_factory.hpp"
#include "vantage/registry.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/world_model.hpp"

namespace vantage::test {

/// True in the sanitizer build (scripts/sanitize), where code runs 5-20x slower: the heaviest
/// numerical tests use a smaller sample there (the Release build runs them in full), since that
/// job looks for memory and undefined-behaviour errors, not for numerical coverage.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

/// Fails the test where an evaluated view's optical axis does not point at `p` (to 1e-12).
inline void expectEveryViewFaces(const std::vector<EvaluatedView>& views, const Eigen::Vector3d& p) {
  for (const auto& e : views)
    EXPECT_NEAR(e.view.forward().dot((p - e.view.position_m).normalized()), 1.0, 1e-12)
        << "view at " << e.view.position_m.transpose();
}

/// The registry over the build's plugin folder (the plugins a user gets).
const PluginRegistry& registry();

/// What a test context is made of; change a field, then make(map).
struct ContextSpec {
  CameraModel camera = CameraModel::primesense();
  TargetVolume target = TargetVolume({{0, 0, 1.0}, 0.1, 0.2}, 1.5, TargetVolume::Shape::Cube);
  Box3d workspace = Box3d(Eigen::Vector3d(-3, -3, 0.1), Eigen::Vector3d(3, 3, 3));
  UavModel uav = [] {
    UavModel u;
    u.start = View({2, 0, 0.5}, kPi, 0);
    return u;
  }();
  std::uint64_t seed = 7;
  int threads = 2;
  PlanningContext make(const WorldModel& map) const {
    return PlanningContext(map, camera, target, workspace, uav, seed, threads);
  }
};

/// A context over `map` with the Primesense camera, a 0.3 m target cube at (0, 0, 1), an open
/// 6 x 6 x 3 m workspace (z from 0.1), the UAV starting at (2, 0, 0.5) facing -x, seed 7, 2 threads.
PlanningContext makeContext(const WorldModel& map,
                            const Box3d& workspace = Box3d(Eigen::Vector3d(-3, -3, 0.1), Eigen::Vector3d(3, 3, 3)),
                            const View& start = View({2, 0, 0.5}, kPi, 0));

/// Plugins of the build by type, with parameters from YAML text (defaults for the rest),
/// validated and configured as a mission would.
std::shared_ptr<Scorer> makeScorer(const PlanningContext& ctx, const std::string& type, const std::string& yaml = "{}");
std::shared_ptr<Initializer> makeInitializer(const PlanningContext& ctx, const std::string& type,
                                             const std::string& yaml = "{}");
std::shared_ptr<CollisionChecker> makeCollisionChecker(const PlanningContext& ctx, const std::string& type,
                                                       const std::string& yaml = "{}");
std::shared_ptr<Optimizer> makeOptimizer(const PlanningContext& ctx, const std::string& type, Scorer& scorer,
                                         const CollisionChecker& collision, const std::string& yaml = "{}");
std::shared_ptr<PathPlanner> makePathPlanner(const PlanningContext& ctx, const std::string& type,
                                             const CollisionChecker& collision, const std::string& yaml = "{}");
std::shared_ptr<Executor> makeExecutor(const PlanningContext& ctx, const std::string& type, const sim::Scene* scene,
                                       const std::string& yaml = "{}");
std::shared_ptr<Modeler> makeModeler(const PlanningContext& ctx, const std::string& type,
                                     const std::string& yaml = "{}");

/// A short thesis mission's YAML without its plugins' lines: the validation scene, `max_views`
/// views, exact positioning, the prior-pose modeller, no clouds written. Append the roles to try.
std::string quickMissionYaml(const std::string& name, int max_views);
/// The message of the vantage::Error `f` throws ("(no error)" when it throws none).
std::string errorOf(const std::function<void()>& f);

/// Parameters a plugin cannot run without (none for most; the python plugins' test modules), as
/// a YAML mapping's entries: "" or e.g. "module: numpy_gaussian, path: '...'".
std::string requiredParams(Role role, const std::string& type);
/// `yaml` (a mapping) with requiredParams(role, type) added.
std::string withRequired(Role role, const std::string& type, const std::string& yaml = "{}");

/// Path of a file in the source tree.
std::string sourcePath(const std::string& relative);
/// A fresh, empty temporary directory for one test.
std::string tempDir(const std::string& name);
/// A file's bytes ("" when it cannot be read).
std::string readFile(const std::string& path);

}  // namespace vantage::test
