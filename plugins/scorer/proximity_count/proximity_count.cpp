// Delmerico et al. (Autonomous Robots 2018): unknown target cells weighted by their proximity to
// occupied cells, where the unseen surface most likely continues.
#include "vantage/information.hpp"

namespace vantage::scorer {

class ProximityCount : public RayCastingScorer<ProximityCount> {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    s.addDouble("max_distance_m", 0.1, "unknown cells farther than this from any occupied cell count nothing")
        .range(1e-3, 10).withUnit("m");
    declareVisibility(s);
    declareSurfaceThreshold(s);
    declareRayParameters(s);
    return s;
  }
  void configureKernel(MissionContext&, const ParamSet& p) {
    legacy_ = legacyVisibility(p);
    d_max_ = float(p.getDouble("max_distance_m"));
    surface_ = surfaceThreshold(p);
  }
  void prepare(const OccupancyGrid& grid) { dist_ = distanceToOccupied(grid, surface_); }

  struct Kernel {
    bool legacy;
    float d_max;
    const float* dist;
    double vis = 1.0;
    void beginRay() { vis = 1.0; }
    double cell(std::size_t idx, float p, bool counted) {
      double g = 0.0;
      if (counted && isUnknown(p) && idx != kNoCell && dist[idx] < d_max) g = vis * (1.0 - dist[idx] / d_max);
      vis *= visibilityFactor(p, legacy);
      return g;
    }
    double endRay(bool) { return 0.0; }
    double finishView(double s) { return s; }
  };
  Kernel kernel() const { return {legacy_, d_max_, dist_.data()}; }

 private:
  bool legacy_ = false;
  float d_max_ = 0.1f, surface_ = 0.5f;
  std::vector<float> dist_;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(proximity_count, vantage::scorer::ProximityCount,
                      "Delmerico et al.: unknown target cells weighted by closeness to occupied cells")
