// Isler et al. (ICRA 2016): the visibility-weighted entropy of the unknown cells a ray crosses
// right before it reaches an occupied cell (the rear side of a known surface).
#include "vantage/information.hpp"

namespace vantage::scorer {

class RearSideEntropy : public VisibilityScorer<RearSideEntropy> {
 public:
  static void declareParameters(ParamBinder<RearSideEntropy>& p) {
    declareVisibility(p);
    declareSurfaceThreshold(p);
    declareRayParameters(p);
  }
  struct Gain {
    static constexpr bool kSilentBeforeCounted = true;
    float surface;
    double run = 0.0;  // entropy of the current run of unknown counted cells
    void beginRay() { run = 0.0; }
    double operator()(std::size_t, float p, bool counted, double vis) {
      double g = 0.0;
      if (p > surface)
        g = run, run = 0.0;  // the run ends on a surface: it counts
      else if (counted && isUnknown(p))
        run += vis * occupancyEntropy(p);
      else
        run = 0.0;  // a known cell breaks the run
      return g;
    }
  };
  Gain gain() const { return {surface_}; }
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(rear_side_entropy, vantage::scorer::RearSideEntropy,
                      "Isler et al.: entropy of the unknown run in front of an occupied cell")
