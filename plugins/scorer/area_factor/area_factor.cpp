// Vasquez-Gomez et al. (2014): rate a view by how close the shares of rays that see known surface
// ("occupied") and the unknown boundary next to it ("occplane") come to desired shares.
#include "vantage/information.hpp"

namespace vantage::scorer {

namespace {
// The area factor: a cubic that rises from 0 at x = 0 to 1 at x = alpha (flat there), then falls
// to 0 at x = 1.
double areaFactor(double x, double alpha) {
  if (x <= alpha) return -2.0 * x * x * x / (alpha * alpha * alpha) + 3.0 * x * x / (alpha * alpha);
  const double a = alpha - 1.0, a3 = a * a * a;
  return (-2.0 * x * x * x + (3.0 * alpha + 3.0) * x * x - 6.0 * alpha * x + (3.0 * alpha - 1.0)) / a3;
}
}  // namespace

class AreaFactor : public RayCastingScorer<AreaFactor> {
 public:
  static void declareParameters(ParamBinder<AreaFactor>& p) {
    p.add("occupied_share", &AreaFactor::a_occ_, "desired share of rays that reach visible known surface (alpha_occ)")
        .range(0.01, 0.99);
    p.add("occplane_share", &AreaFactor::a_plane_,
          "desired share of rays that reach the unknown boundary (alpha_occplane)")
        .range(0.01, 0.99);
    p.add("occplane_distance_m", &AreaFactor::occplane_distance_m_,
          "unknown cells this close to an occupied one form the boundary; 0 = one cell diagonal")
        .range(0, 10)
        .withUnit("m");
    declareSurfaceThreshold(p);
    declareRayParameters(p);
  }
  void configureKernel(const PlanningContext& ctx) {
    plane_d_ = float(occplane_distance_m_ > 0 ? occplane_distance_m_ : std::sqrt(3.0) * ctx.map().resolution() + 1e-6);
  }
  void prepare(const OccupancyGrid& grid) { dist_ = distanceToOccupied(grid, surface_); }

  struct Kernel {
    float surface, plane_d;
    const float* dist;
    double a_occ, a_plane;
    double n_occ = 0, n_plane = 0, n_unobserved = 0;
    bool registered = false, prev_free = true;
    void beginRay() { registered = false, prev_free = true; }
    double cell(std::size_t idx, float p, bool counted) {
      if (registered) return 0.0;
      if (counted && isUnknown(p) && idx != kNoCell && dist[idx] <= plane_d) {
        n_plane += 1, registered = true;  // the unknown boundary next to known surface
      } else if (counted && p > surface) {
        if (prev_free) n_occ += 1;  // known surface, seen from free space (not from behind)
        registered = true;
      }
      prev_free = !isUnknown(p) && p <= surface;
      return 0.0;
    }
    double endRay(bool) {
      if (!registered) n_unobserved += 1;
      return 0.0;
    }
    double finishView(double) {
      const double n = n_occ + n_plane + n_unobserved;
      if (n == 0) return 0.0;
      return areaFactor(n_occ / n, a_occ) + areaFactor(n_plane / n, a_plane);
    }
  };
  Kernel kernel() const { return {surface_, plane_d_, dist_.data(), a_occ_, a_plane_}; }

 private:
  double a_occ_ = 0.2, a_plane_ = 0.8, occplane_distance_m_ = 0.0;
  float plane_d_ = 0.05f;
  std::vector<float> dist_;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(
    area_factor, vantage::scorer::AreaFactor,
    "Vasquez-Gomez et al.: area factors of the shares of rays seeing surface and its unknown boundary")
