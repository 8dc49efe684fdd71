#include "test_support.hpp"

#include <filesystem>

namespace vantage::test {

const PluginRegistry& registry() {
  static const PluginRegistry r({VANTAGE_TEST_PLUGIN_DIR});
  return r;
}

MissionContext makeContext(WorldModel& map) {
  MissionContext ctx;
  ctx.map = &map;
  ctx.camera = CameraModel::primesense();
  ctx.target = TargetVolume({{0, 0, 1.0}, 0.1, 0.2}, 1.5, TargetVolume::Shape::Cube);
  ctx.workspace = Box3d(Eigen::Vector3d(-3, -3, 0.1), Eigen::Vector3d(3, 3, 3));
  ctx.uav.start = View({2, 0, 0.5}, kPi, 0);
  ctx.seed = 7;
  ctx.threads = 2;
  ctx.registry = &registry();
  return ctx;
}

std::string sourcePath(const std::string& relative) { return std::string(VANTAGE_SOURCE_DIR) + "/" + relative; }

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
