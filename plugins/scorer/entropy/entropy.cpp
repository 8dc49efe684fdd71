// Shannon entropy of every reached target cell, with the ray rules of the thesis scorer.
#include "vantage/information.hpp"

namespace vantage::scorer {

class Entropy : public RayCastingScorer<Entropy> {
 public:
  static void declareParameters(ParamBinder<Entropy>& p) { declareRayParameters(p); }
  auto kernel() const {
    return voxelKernel([memo = ProbabilityMemo{}](float p) mutable { return memo(p, occupancyEntropy); });
  }
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(entropy, vantage::scorer::Entropy, "sum of the Shannon entropy of every reached target cell")
