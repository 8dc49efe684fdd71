#pragma once
#include <vector>

#include "vantage/context.hpp"
#include "vantage/geometry.hpp"
#include "vantage/plugin.hpp"

namespace vantage {

/// Scores views by the information they would gain about the target on the current map.
/// Batches let a scorer snapshot the map once and spread views over threads.
class Scorer : public Plugin {
 public:
  ~Scorer() override;
  /// All set-up; the parameters are already in the bound members. `context` outlives the plugin.
  virtual void configure(const PlanningContext& context) = 0;
  /// Precondition: scores.size() == views.size(). Scores are >= 0 and only their relative value
  /// matters. Deterministic: the same map and views give the same scores whatever the threads.
  virtual void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) = 0;

  double score(const View& view) {
    std::vector<double> s(1);
    scoreBatch({view}, s);
    return s[0];
  }
};
template <>
struct RoleOf<Scorer> {
  static constexpr Role value = Role::Scorer;
};

}  // namespace vantage
