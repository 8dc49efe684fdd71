// Lab 1, the instructors' solution, part 2: the Shannon entropy of the target cells the rays reach.
#include <cmath>

#include "vantage/information.hpp"

namespace vantage::scorer {

class LabEntropy : public RayCastingScorer<LabEntropy> {
 public:
  static void declareParameters(ParamBinder<LabEntropy>& p) { declareRayParameters(p); }
  auto kernel() const {
    // H(p) = -p log2 p - (1 - p) log2 (1 - p), in bits; 0 at p = 0 and p = 1 (the limit), in double.
    return voxelKernel([](float p) {
      const double q = p;
      if (q <= 0.0 || q >= 1.0) return 0.0;
      return -(q * std::log2(q) + (1.0 - q) * std::log2(1.0 - q));
    });
  }
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(lab_entropy, vantage::scorer::LabEntropy,
                      "lab 1: sum of the Shannon entropy of the target cells the rays reach")
