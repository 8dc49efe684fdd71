// Isler et al. (ICRA 2016): entropy of each reached target cell weighted by its visibility.
#include "vantage/information.hpp"

namespace vantage::scorer {

class OcclusionAware : public RayCastingScorer<OcclusionAware> {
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
      const double g = counted ? vis * occupancyEntropy(p) : 0.0;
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

VANTAGE_EXPORT_SCORER(occlusion_aware, vantage::scorer::OcclusionAware,
                      "Isler et al.: visibility-weighted entropy of the reached target cells")
