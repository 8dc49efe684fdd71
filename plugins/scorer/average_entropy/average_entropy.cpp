// Kriegel et al. (2015): the average entropy per cell over the rays that end on a surface.
#include "vantage/information.hpp"

namespace vantage::scorer {

class AverageEntropy : public RayCastingScorer<AverageEntropy> {
 public:
  static void declareParameters(ParamBinder<AverageEntropy>& p) {
    declareSurfaceThreshold(p);
    declareRayParameters(p);
  }
  struct Kernel {
    float surface;
    double ray_h = 0.0, total_h = 0.0;
    std::size_t ray_n = 0, total_n = 0;
    bool done = false;
    void beginRay() { ray_h = 0.0, ray_n = 0, done = false; }
    double cell(std::size_t, float p, bool counted) {
      if (done) return 0.0;
      if (counted) ray_h += occupancyEntropy(p), ++ray_n;
      if (p > surface) {  // the ray reaches a surface: its cells count, up to and with the surface
        total_h += ray_h, total_n += ray_n;
        done = true;
      }
      return 0.0;
    }
    double endRay(bool) { return 0.0; }
    double finishView(double) { return total_n ? total_h / double(total_n) : 0.0; }
  };
  Kernel kernel() const { return {surface_}; }
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(average_entropy, vantage::scorer::AverageEntropy,
                      "Kriegel et al.: mean entropy per cell of the rays that end on a surface")
