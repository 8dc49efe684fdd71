#pragma once
// Per-voxel information measures shared by the information-gain scorers, and the base class
// that wires a kernel into the traversal engine.
#include <cmath>

#include "vantage/context.hpp"
#include "vantage/distance_transform.hpp"
#include "vantage/roles/scorer.hpp"
#include "vantage/view_ray_caster.hpp"

namespace vantage {

/// Shannon entropy of a cell's occupancy, in bits: H(p) = -p log2 p - (1 - p) log2 (1 - p).
inline double occupancyEntropy(float p) {
  if (p <= 0.0f || p >= 1.0f) return 0.0;
  const double q = p;
  return -(q * std::log2(q) + (1.0 - q) * std::log2(1.0 - q));
}

/// Never observed: exactly the prior 0.5 (an observed cell's log-odds is almost never exactly 0).
inline bool isUnknown(float p) { return p == 0.5f; }

/// The factor a traversed cell applies to the visibility of the cells behind it. `paper`
/// (Isler et al. 2016, Delmerico et al. 2018): the probability that the cell is free, 1 - P.
/// `legacy`: P itself, as a widely used reference implementation multiplies.
inline double visibilityFactor(float p, bool legacy) { return legacy ? double(p) : 1.0 - double(p); }

/// Base of ray-casting scorers (CRTP): declares the shared ray rules, configures the caster and
/// hands `Derived::kernel()` to it per batch. `Derived::prepare(grid)` runs once per snapshot for
/// side data (e.g. a distance field).
template <class Derived>
class RayCastingScorer : public Scorer {
 public:
  static void declareRayParameters(ParamSchema& s) { ViewRayCaster::declareParameters(s); }
  /// For gains built on surfaces: the occupancy above which a cell is a (seen) surface. Lower than
  /// the ray-stopping threshold by default: one hit (P = 0.7) makes a surface, two stop rays.
  static void declareSurfaceThreshold(ParamSchema& s) {
    s.addDouble("surface_threshold", 0.5, "a cell above this occupancy is surface (OctoMap's occupied)").range(0.0, 1.0);
  }
  float surfaceThreshold(const ParamSet& p) const { return float(p.getDouble("surface_threshold")); }
  /// For visibility-weighted gains: `paper` (1 - P per cell before) or `legacy` (P).
  static void declareVisibility(ParamSchema& s) {
    s.addString("visibility", "paper", "visibility factor per cell: paper (1 - P) or legacy (P)").oneOf({"paper", "legacy"});
  }
  static bool legacyVisibility(const ParamSet& p) { return p.getString("visibility") == "legacy"; }

  void configure(MissionContext& ctx, const ParamSet& p) override {
    ctx_ = &ctx;
    caster_.configure(ctx.camera, p, ctx.target.box());
    self().configureKernel(ctx, p);
  }

  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    const OccupancyGrid& grid = caster_.snapshot(*ctx_->map, views);
    if (caster_.generation() != prepared_) {
      self().prepare(grid);
      prepared_ = caster_.generation();
    }
    caster_.scoreBatch(*ctx_->map, views, scores, ctx_->threads, self().kernel());
  }

 protected:
  void prepare(const OccupancyGrid&) {}
  Derived& self() { return static_cast<Derived&>(*this); }
  MissionContext* ctx_ = nullptr;
  ViewRayCaster caster_;
  std::uint64_t prepared_ = ~std::uint64_t(0);
};

/// Distance (m) from every cell of `grid` to the nearest cell with P > `occupied`, capped.
inline std::vector<float> distanceToOccupied(const OccupancyGrid& grid, float occupied) {
  const std::size_t n = std::size_t(grid.nx()) * grid.ny() * grid.nz();
  std::vector<float> d(n);
  for (int z = 0; z < grid.nz(); ++z)
    for (int y = 0; y < grid.ny(); ++y)
      for (int x = 0; x < grid.nx(); ++x) d[grid.index(x, y, z)] = grid.at(x, y, z) > occupied ? 0.0f : kNoObstacle;
  squaredDistanceTransform(d, grid.nx(), grid.ny(), grid.nz());
  const float res = float(grid.resolution());
  for (auto& v : d) v = std::sqrt(v) * res;
  return d;
}

}  // namespace vantage
