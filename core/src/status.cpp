#include "vantage/status.hpp"

#include <array>
#include <cstddef>

namespace vantage {

namespace {
// The words of each enum, in declaration order.
constexpr std::array<const char*, 2> kOptimizer = {"success", "no_valid_view"};
constexpr std::array<const char*, 4> kPlan = {"success", "blocked", "timeout", "invalid_goal"};
constexpr std::array<const char*, 3> kExecution = {"success", "aborted", "interrupted"};
constexpr std::array<const char*, 2> kModel = {"success", "failed"};
constexpr std::array<const char*, 3> kMission = {"success", "failed", "interrupted"};
constexpr std::array<const char*, 8> kTermination = {
    "none",          "max_views",   "min_gain",          "min_unknown_change",
    "no_valid_view", "plan_failed", "execution_aborted", "interrupted"};

template <class E, std::size_t N>
const char* word(const std::array<const char*, N>& words, E e) {
  const auto i = static_cast<std::size_t>(e);
  return i < N ? words[i] : "?";
}
template <class E, std::size_t N>
bool find(const std::array<const char*, N>& words, const std::string& w, E& out) {
  for (std::size_t i = 0; i < N; ++i)
    if (w == words[i]) {
      out = static_cast<E>(i);
      return true;
    }
  return false;
}
}  // namespace

const char* toString(OptimizerStatus s) { return word(kOptimizer, s); }
const char* toString(PlanStatus s) { return word(kPlan, s); }
const char* toString(ExecutionStatus s) { return word(kExecution, s); }
const char* toString(ModelStatus s) { return word(kModel, s); }
const char* toString(MissionStatus s) { return word(kMission, s); }
const char* toString(Termination t) { return word(kTermination, t); }

bool parse(const std::string& w, OptimizerStatus& out) { return find(kOptimizer, w, out); }
bool parse(const std::string& w, PlanStatus& out) { return find(kPlan, w, out); }
bool parse(const std::string& w, ExecutionStatus& out) { return find(kExecution, w, out); }
bool parse(const std::string& w, ModelStatus& out) { return find(kModel, w, out); }
bool parse(const std::string& w, MissionStatus& out) { return find(kMission, w, out); }
bool parse(const std::string& w, Termination& out) { return find(kTermination, w, out); }

}  // namespace vantage
