// Isler et al. (ICRA 2016): entropy of each reached target cell weighted by its visibility.
#include "vantage/information.hpp"

namespace vantage::scorer {

class OcclusionAware : public VisibilityScorer<OcclusionAware> {
 public:
  static void declareParameters(ParamBinder<OcclusionAware>& p) {
    declareVisibility(p);
    declareRayParameters(p);
  }
  VisibleEntropyGain gain() const { return {}; }
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(occlusion_aware, vantage::scorer::OcclusionAware,
                      "Isler et al.: visibility-weighted entropy of the reached target cells")
