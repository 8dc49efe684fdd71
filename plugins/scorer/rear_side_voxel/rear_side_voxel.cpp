// Isler et al. (ICRA 2016): unknown cells directly in front of an occupied one, i.e. the rear
// side of a surface seen before from the other side.
#include "vantage/information.hpp"

namespace vantage::scorer {

class RearSideVoxel : public RayCastingScorer<RearSideVoxel> {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    declareVisibility(s);
    declareSurfaceThreshold(s);
    declareRayParameters(s);
    return s;
  }
  void configureKernel(MissionContext&, const ParamSet& p) {
    legacy_ = legacyVisibility(p);
    surface_ = surfaceThreshold(p);
  }

  struct Kernel {
    bool legacy;
    float surface;
    double vis = 1.0, prev_vis = 0.0;
    bool prev_unknown = false;  // the previous cell was unknown and counted
    void beginRay() { vis = 1.0, prev_unknown = false; }
    double cell(std::size_t, float p, bool counted) {
      const double g = (p > surface && prev_unknown) ? prev_vis : 0.0;
      prev_unknown = counted && isUnknown(p);
      prev_vis = vis;
      vis *= visibilityFactor(p, legacy);
      return g;
    }
    double endRay(bool) { return 0.0; }
    double finishView(double s) { return s; }
  };
  Kernel kernel() const { return {legacy_, surface_}; }

 private:
  bool legacy_ = false;
  float surface_ = 0.5f;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(rear_side_voxel, vantage::scorer::RearSideVoxel,
                      "Isler et al.: visibility-weighted count of unknown cells just in front of an occupied one")
