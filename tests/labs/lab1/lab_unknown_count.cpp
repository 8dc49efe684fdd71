// Lab 1, the instructors' solution, part 1: the never-observed target cells a view's rays reach.
#include "vantage/information.hpp"

namespace vantage::scorer {

class LabUnknownCount : public RayCastingScorer<LabUnknownCount> {
 public:
  static void declareParameters(ParamBinder<LabUnknownCount>& p) { declareRayParameters(p); }
  auto kernel() const {
    // A never-observed cell holds the prior exactly (P = 0.5, log-odds 0); any observation moves it.
    return voxelKernel([](float p) { return p == 0.5f ? 1.0 : 0.0; });
  }
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(lab_unknown_count, vantage::scorer::LabUnknownCount,
                      "lab 1: number of never-observed target cells the rays reach")
