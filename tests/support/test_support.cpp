#include "test_support.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "vantage/errors.hpp"

namespace vantage::test {

const PluginRegistry& registry() {
  static const PluginRegistry r({VANTAGE_TEST_PLUGIN_DIR});
  return r;
}

PlanningContext makeContext(const WorldModel& map, const Box3d& workspace, const View& start) {
  ContextSpec spec;
  spec.workspace = workspace;
  spec.uav.start = start;
  return spec.make(map);
}

namespace {
PluginConfig configOf(const PlanningContext& ctx, Role role, const std::string& type, const std::string& yaml) {
  return PluginFactory(registry(), ctx).config(role, type, yaml);
}
}  // namespace

std::shared_ptr<Scorer> makeScorer(const PlanningContext& ctx, const std::string& type, const std::string& yaml) {
  return PluginFactory(registry(), ctx).scorer(configOf(ctx, Role::Scorer, type, yaml));
}
std::shared_ptr<Initializer> makeInitializer(const PlanningContext& ctx, const std::string& type,
                                             const std::string& yaml) {
  return PluginFactory(registry(), ctx).initializer(configOf(ctx, Role::Initializer, type, yaml));
}
std::shared_ptr<CollisionChecker> makeCollisionChecker(const PlanningContext& ctx, const std::string& type,
                                                       const std::string& yaml) {
  return PluginFactory(registry(), ctx).collisionChecker(configOf(ctx, Role::CollisionChecker, type, yaml));
}
std::shared_ptr<Optimizer> makeOptimizer(const PlanningContext& ctx, const std::string& type, Scorer& scorer,
                                         const CollisionChecker& collision, const std::string& yaml) {
  return PluginFactory(registry(), ctx).optimizer(configOf(ctx, Role::Optimizer, type, yaml), scorer, collision);
}
std::shared_ptr<PathPlanner> makePathPlanner(const PlanningContext& ctx, const std::string& type,
                                             const CollisionChecker& collision, const std::string& yaml) {
  return PluginFactory(registry(), ctx).pathPlanner(configOf(ctx, Role::PathPlanner, type, yaml), collision);
}
std::shared_ptr<Executor> makeExecutor(const PlanningContext& ctx, const std::string& type, const sim::Scene* scene,
                                       const std::string& yaml) {
  return PluginFactory(registry(), ctx).executor(configOf(ctx, Role::Executor, type, yaml), scene);
}
std::shared_ptr<Modeler> makeModeler(const PlanningContext& ctx, const std::string& type, const std::string& yaml) {
  return PluginFactory(registry(), ctx).modeler(configOf(ctx, Role::Modeler, type, yaml));
}

std::string quickMissionYaml(const std::string& name, int max_views) {
  return "name: " + name +
         "\nseed: 1\nscene: {name: thesis_validation}\ntarget: {scale: 1.5}\ntermination: {max_views: " +
         std::to_string(max_views) +
         "}\nexecutor: {type: sim_uav, positioning: none}\nmodeler: {type: pose_icp, method: none}\n"
         "output: {save_clouds: false}\n";
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string requiredParams(Role role, const std::string& type) {
  if (type != "python") return "";
  if (role == Role::Scorer) return "module: numpy_gaussian, path: '" + sourcePath("tests/plugins/scorer/python") + "'";
  if (role == Role::Initializer)
    return "module: ring_views, path: '" + sourcePath("tests/plugins/initializer/python") + "'";
  return "";
}

std::string withRequired(Role role, const std::string& type, const std::string& yaml) {
  const std::string extra = requiredParams(role, type);
  if (extra.empty()) return yaml;
  const std::string inner = yaml.substr(1, yaml.size() - 2);  // yaml is "{...}"
  return "{" + extra + (inner.find_first_not_of(' ') == std::string::npos ? "" : ", " + inner) + "}";
}

std::string sourcePath(const std::string& relative) { return std::string(VANTAGE_SOURCE_DIR) + "/" + relative; }

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string tempDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string leaf = name;
  if (info) leaf += std::string("_") + info->test_suite_name() + "_" + info->name();
  for (auto& c : leaf)
    if (c == '/') c = '_';
  const auto dir = std::filesystem::temp_directory_path() / ("vantage_test_" + leaf);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace vantage::test
