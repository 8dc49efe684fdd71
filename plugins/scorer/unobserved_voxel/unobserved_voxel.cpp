// Isler et al. (ICRA 2016): the expected number of never-observed target cells that become visible.
#include "vantage/information.hpp"

namespace vantage::scorer {

class UnobservedVoxel : public VisibilityScorer<UnobservedVoxel> {
 public:
  static void declareParameters(ParamBinder<UnobservedVoxel>& p) {
    declareVisibility(p);
    declareRayParameters(p);
  }
  struct Gain {
    static constexpr bool kSilentBeforeCounted = true;
    void beginRay() {}
    double operator()(std::size_t, float p, bool counted, double vis) const {
      return counted && isUnknown(p) ? vis : 0.0;
    }
  };
  Gain gain() const { return {}; }
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(unobserved_voxel, vantage::scorer::UnobservedVoxel,
                      "Isler et al.: visibility-weighted count of never-observed target cells")
