// Delmerico et al. (Autonomous Robots 2018): unknown target cells weighted by their proximity to
// occupied cells, where the unseen surface most likely continues.
#include "vantage/information.hpp"

namespace vantage::scorer {

class ProximityCount : public VisibilityScorer<ProximityCount> {
 public:
  static void declareParameters(ParamBinder<ProximityCount>& p) {
    p.add("max_distance_m", &ProximityCount::d_max_,
          "unknown cells farther than this from any occupied cell count nothing")
        .range(1e-3, 10)
        .withUnit("m");
    declareVisibility(p);
    declareSurfaceThreshold(p);
    declareRayParameters(p);
  }
  void prepare(const OccupancyGrid& grid) { dist_ = distanceToOccupied(grid, surface_); }
  struct Gain {
    static constexpr bool kSilentBeforeCounted = true;
    float d_max;
    const float* dist;
    void beginRay() {}
    double operator()(std::size_t idx, float p, bool counted, double vis) const {
      if (counted && isUnknown(p) && idx != kNoCell && dist[idx] < d_max) return vis * (1.0 - dist[idx] / d_max);
      return 0.0;
    }
  };
  Gain gain() const { return {d_max_, dist_.data()}; }

 private:
  float d_max_ = 0.1f;
  std::vector<float> dist_;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(proximity_count, vantage::scorer::ProximityCount,
                      "Delmerico et al.: unknown target cells weighted by closeness to occupied cells")
