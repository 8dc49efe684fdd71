// The tutorial's plugin (docs/writing-a-plugin.md), built out of tree.
#include <cmath>

#include "vantage/information.hpp"

namespace vantage::scorer {

class UnknownCount : public RayCastingScorer<UnknownCount> {
 public:
  static void declareParameters(ParamBinder<UnknownCount>& p) {
    p.add("unknown_band", &UnknownCount::band_, "|P - 0.5| below this counts as unknown").range(0, 0.5);
    declareRayParameters(p);  // occupied_threshold, ray_step_px, engine: the shared ray rules
  }
  auto kernel() const {
    const float band = band_;
    return voxelKernel([band](float p) { return std::abs(p - 0.5f) < band ? 1.0 : 0.0; });
  }

 private:
  float band_ = 0.02f;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(unknown_count, vantage::scorer::UnknownCount,
                      "number of never-observed target cells the rays reach")
