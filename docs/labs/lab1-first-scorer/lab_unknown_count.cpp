// Lab 1, part 1: score a view by the number of never-observed target cells its rays reach.
// Read README.md first. Build, then grade: vantage lab check 1 --dir build
#include "vantage/information.hpp"

namespace vantage::scorer {

class LabUnknownCount : public RayCastingScorer<LabUnknownCount> {
 public:
  // The shared ray rules (occupied_threshold T, ray_step_px, engine) are this scorer's parameters.
  static void declareParameters(ParamBinder<LabUnknownCount>& p) { declareRayParameters(p); }

  // RayCastingScorer casts the view's rays through the map and calls this kernel for every target
  // cell a ray reaches, with the cell's occupancy probability p; the view's score is the sum.
  auto kernel() const {
    return voxelKernel([](float p) {
      // TODO(lab 1): return 1.0 when the cell was never observed, 0.0 otherwise.
      (void)p;
      return 0.0;
    });
  }
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(lab_unknown_count, vantage::scorer::LabUnknownCount,
                      "lab 1: number of never-observed target cells the rays reach")
