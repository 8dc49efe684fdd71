#pragma once
#include <vector>

#include "vantage/context.hpp"
#include "vantage/geometry.hpp"
#include "vantage/plugin.hpp"

namespace vantage {

/// Proposes the initial candidate views, once per mission (thesis §4.2). They also serve path
/// planners as safe waypoints (PlanningContext::initialViews()).
class Initializer : public Plugin {
 public:
  ~Initializer() override;
  virtual void configure(const PlanningContext& context) = 0;
  /// Postcondition: at least one view, all finite.
  virtual std::vector<View> initialViews() = 0;
};
template <>
struct RoleOf<Initializer> {
  static constexpr Role value = Role::Initializer;
};

}  // namespace vantage
