#include "vantage/plugin.hpp"

#include <cstdio>
#include <thread>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/parallel.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/roles/initializer.hpp"
#include "vantage/roles/modeler.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/roles/path_planner.hpp"
#include "vantage/roles/scorer.hpp"

namespace vantage {

// Out-of-line destructors anchor each role's vtable and typeinfo in the core library, so
// dynamic_cast works across plugin libraries.
Plugin::~Plugin() = default;
Initializer::~Initializer() = default;
Scorer::~Scorer() = default;
Optimizer::~Optimizer() = default;
PathPlanner::~PathPlanner() = default;
CollisionChecker::~CollisionChecker() = default;
Executor::~Executor() = default;
Modeler::~Modeler() = default;

static const char* kRoleNames[kRoleCount] = {"initializer",       "scorer",   "optimizer", "path_planner",
                                             "collision_checker", "executor", "modeler"};

const char* toString(Role role) { return kRoleNames[static_cast<int>(role)]; }

bool parseRole(const std::string& s, Role& role) {
  for (int i = 0; i < kRoleCount; ++i)
    if (s == kRoleNames[i]) {
      role = static_cast<Role>(i);
      return true;
    }
  return false;
}

const char* toString(ViewKind kind) {
  switch (kind) {
    case ViewKind::Initial:
      return "initial";
    case ViewKind::Climb:
      return "climb";
    case ViewKind::Grid:
      return "grid";
    case ViewKind::Sample:
      return "sample";
    case ViewKind::Rejected:
      return "rejected";
  }
  return "?";
}

bool parse(const std::string& word, ViewKind& out) {
  for (ViewKind k : {ViewKind::Initial, ViewKind::Climb, ViewKind::Grid, ViewKind::Sample, ViewKind::Rejected})
    if (word == toString(k)) {
      out = k;
      return true;
    }
  return false;
}

const char* toString(CaptureKind kind) { return kind == CaptureKind::Main ? "main" : "help"; }

double pathLength(const View& start, const std::vector<View>& waypoints) {
  double len = 0;
  Eigen::Vector3d prev = start.position_m;
  for (const auto& w : waypoints) {
    len += (w.position_m - prev).norm();
    prev = w.position_m;
  }
  return len;
}

PlanningContext::PlanningContext(const WorldModel& map, const CameraModel& camera, const TargetVolume& target,
                                 const Box3d& workspace, const UavModel& uav, std::uint64_t seed, int threads,
                                 const Budget& budget)
    : map_(&map),
      camera_(camera),
      target_(target),
      workspace_(workspace),
      uav_(uav),
      seed_(seed),
      threads_(threads < 1 ? 1 : threads),
      budget_(budget),
      uav_view_(uav.start) {}

namespace {
// FNV-1a of the stream's key mixed with the seed: independent, reproducible streams.
std::mt19937_64 streamFor(std::uint64_t seed, const std::string& key) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : key) h = (h ^ c) * 1099511628211ULL;
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(h), static_cast<std::uint32_t>(h >> 32)};
  return std::mt19937_64(seq);
}
std::string keyOf(const Plugin& owner, const std::string& stream) {
  return stream.empty() ? owner.name() : owner.name() + "/" + stream;
}
}  // namespace

PoseErrorModel positioningPreset(const std::string& name, double custom_position_sigma_m, double custom_yaw_sigma_deg) {
  if (name == "gps") return {0.03, deg2rad(1.0)};
  if (name == "mocap") return {0.001, deg2rad(0.1)};
  if (name == "none") return {};
  if (name == "custom") return {custom_position_sigma_m, deg2rad(custom_yaw_sigma_deg)};
  throw ConfigError("positioning '" + name + "': expected gps, mocap, none or custom");
}

void checkBudget(double needed, double limit, const std::string& what, const std::string& unit,
                 const std::string& limit_key, const std::string& advice) {
  if (needed <= limit) return;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, v >= 1e6 ? "%.3g" : "%.0f", v);
    return std::string(b);
  };
  throw ConfigError(what + " would need " + num(needed) + (unit.empty() ? "" : " " + unit) + ", more than budget." +
                    limit_key + " = " + num(limit) + "; " + advice);
}

std::mt19937_64 PlanningContext::rng(const Plugin& owner, const std::string& stream) const {
  return streamFor(seed_, keyOf(owner, stream));
}
std::uint64_t PlanningContext::seedFor(const Plugin& owner, const std::string& stream) const {
  return seedFor(keyOf(owner, stream));
}
std::uint64_t PlanningContext::seedFor(const std::string& key) const { return streamFor(seed_, key)(); }

int hardwareThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n ? static_cast<int>(n) : 1;
}

}  // namespace vantage
