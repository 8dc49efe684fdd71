#pragma once
#include <string>
#include <vector>

#include "vantage/context.hpp"
#include "vantage/geometry.hpp"
#include "vantage/plugin.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/scorer.hpp"
#include "vantage/status.hpp"

namespace vantage {

/// Why a view was evaluated (views.csv column `kind`).
enum class ViewKind { Initial, Climb, Grid, Sample, Rejected };
const char* toString(ViewKind kind);
bool parse(const std::string& word, ViewKind& out);  ///< toString's word back; false when it is none

struct EvaluatedView {
  View view;
  double score = 0.0;
  ViewKind kind = ViewKind::Initial;
  int seed_index = -1;  ///< initial view this one was derived from
};

struct OptimizerResult {
  OptimizerStatus status = OptimizerStatus::Success;
  std::string message;
  View best;
  double best_score = 0.0;
  int seed_index = -1;                   ///< the initial view the best one grew from (planners use it)
  std::vector<EvaluatedView> evaluated;  ///< every view scored or rejected, initial views excluded
  std::size_t evaluations = 0;           ///< scorer calls (views) made by the optimizer
  std::size_t cache_hits = 0;            ///< evaluations saved by remembering scores
};

/// Index of the highest score (the first of equal ones); -1 when empty.
inline int bestIndex(const std::vector<double>& scores) {
  int best = scores.empty() ? -1 : 0;
  for (std::size_t i = 1; i < scores.size(); ++i)
    if (scores[i] > scores[best]) best = int(i);
  return best;
}

/// Improves on the scored initial views (thesis §4.4).
class Optimizer : public Plugin {
 public:
  ~Optimizer() override;
  /// `scorer` and `collision` are the mission's (they outlive the plugin).
  virtual void configure(const PlanningContext& context, Scorer& scorer, const CollisionChecker& collision) = 0;
  /// Precondition: initial.size() == initial_scores.size() > 0.
  virtual OptimizerResult optimize(const std::vector<View>& initial, const std::vector<double>& initial_scores) = 0;
};
template <>
struct RoleOf<Optimizer> {
  static constexpr Role value = Role::Optimizer;
};

}  // namespace vantage
