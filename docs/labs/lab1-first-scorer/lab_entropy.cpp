// Lab 1, part 2: score a view by the Shannon entropy of the target cells its rays reach.
// Read README.md first. Build, then grade: vantage lab check 1 --dir build
#include <cmath>

#include "vantage/information.hpp"

namespace vantage::scorer {

class LabEntropy : public RayCastingScorer<LabEntropy> {
 public:
  static void declareParameters(ParamBinder<LabEntropy>& p) { declareRayParameters(p); }

  auto kernel() const {
    return voxelKernel([](float p) {
      // TODO(lab 1): return the entropy H(p) of the cell in bits (README.md, equation 2).
      // Do not call vantage::occupancyEntropy: write the equation yourself.
      (void)p;
      return 0.0;
    });
  }
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(lab_entropy, vantage::scorer::LabEntropy,
                      "lab 1: sum of the Shannon entropy of the target cells the rays reach")
