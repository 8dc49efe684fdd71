// Isler et al. (ICRA 2016): the expected number of never-observed target cells that become visible.
#include "vantage/information.hpp"

namespace vantage::scorer {

class UnobservedVoxel : public RayCastingScorer<UnobservedVoxel> {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    declareVisibility(s);
    declareRayParameters(s);
    return s;
  }
  void configureKernel(MissionContext&, const ParamSet& p) { legacy_ = legacyVisibility(p); }

  struct Kernel {
    bool legacy;
    double vis = 1.0;
    void beginRay() { vis = 1.0; }
    double cell(std::size_t, float p, bool counted) {
      const double g = counted && isUnknown(p) ? vis : 0.0;
      vis *= visibilityFactor(p, legacy);
      return g;
    }
    double endRay(bool) { return 0.0; }
    double finishView(double s) { return s; }
  };
  Kernel kernel() const { return {legacy_}; }

 private:
  bool legacy_ = false;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(unobserved_voxel, vantage::scorer::UnobservedVoxel,
                      "Isler et al.: visibility-weighted count of never-observed target cells")
