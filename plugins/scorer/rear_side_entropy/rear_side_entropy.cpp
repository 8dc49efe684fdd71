// Isler et al. (ICRA 2016): the visibility-weighted entropy of the unknown cells a ray crosses
// right before it reaches an occupied cell (the rear side of a known surface).
#include "vantage/information.hpp"

namespace vantage::scorer {

class RearSideEntropy : public RayCastingScorer<RearSideEntropy> {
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
    double vis = 1.0, run = 0.0;  // entropy of the current run of unknown counted cells
    void beginRay() { vis = 1.0, run = 0.0; }
    double cell(std::size_t, float p, bool counted) {
      double g = 0.0;
      if (p > surface) g = run, run = 0.0;                // the run ends on a surface: it counts
      else if (counted && isUnknown(p)) run += vis * occupancyEntropy(p);
      else run = 0.0;                                     // a known cell breaks the run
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

VANTAGE_EXPORT_SCORER(rear_side_entropy, vantage::scorer::RearSideEntropy,
                      "Isler et al.: entropy of the unknown run in front of an occupied cell")
