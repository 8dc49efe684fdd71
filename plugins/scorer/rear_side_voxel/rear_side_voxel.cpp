// Isler et al. (ICRA 2016): unknown cells directly in front of an occupied one, i.e. the rear
// side of a surface seen before from the other side.
#include "vantage/information.hpp"

namespace vantage::scorer {

class RearSideVoxel : public VisibilityScorer<RearSideVoxel> {
 public:
  static void declareParameters(ParamBinder<RearSideVoxel>& p) {
    declareVisibility(p);
    declareSurfaceThreshold(p);
    declareRayParameters(p);
  }
  struct Gain {
    static constexpr bool kSilentBeforeCounted = true;
    float surface;
    double prev_vis = 0.0;
    bool prev_unknown = false;  // the previous cell was unknown and counted
    void beginRay() { prev_unknown = false; }
    double operator()(std::size_t, float p, bool counted, double vis) {
      const double g = (p > surface && prev_unknown) ? prev_vis : 0.0;
      prev_unknown = counted && isUnknown(p);
      prev_vis = vis;
      return g;
    }
  };
  Gain gain() const { return {surface_}; }
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(rear_side_voxel, vantage::scorer::RearSideVoxel,
                      "Isler et al.: visibility-weighted count of unknown cells just in front of an occupied one")
