#pragma once
#include <vector>

#include "vantage/geometry.hpp"
#include "vantage/plugin.hpp"

namespace vantage {

/// Proposes the initial candidate views, once per mission (thesis §4.2). They also serve
/// path planners as safe waypoints (MissionContext::initial_views).
class Initializer : public Plugin {
 public:
  ~Initializer() override;
  /// Postcondition: at least one view.
  virtual std::vector<View> initialViews() = 0;
};

}  // namespace vantage
