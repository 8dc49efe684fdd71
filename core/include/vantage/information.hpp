#pragma once
// Per-voxel information measures shared by the information-gain scorers, the kernels the shipped
// scorers plug into the traversal (the benchmark uses the same ones), and the base class that
// wires a kernel into the traversal engine.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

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

/// f(p) remembered per probability: a map holds few distinct probabilities (0.5 for every unknown
/// cell, and the log-odds sums a few hits and misses reach), so a small cache keyed by p's bits
/// saves almost every exp() or log() (a one-entry memo still spent 7 % of the sweep in exp); exact.
struct ProbabilityMemo {
  static constexpr int kSlots = 16;
  // NaN's bits never equal a probability's: every slot starts empty.
  std::uint32_t key[kSlots] = {0x7fc00000u, 0x7fc00000u, 0x7fc00000u, 0x7fc00000u, 0x7fc00000u, 0x7fc00000u,
                               0x7fc00000u, 0x7fc00000u, 0x7fc00000u, 0x7fc00000u, 0x7fc00000u, 0x7fc00000u,
                               0x7fc00000u, 0x7fc00000u, 0x7fc00000u, 0x7fc00000u};
  double value[kSlots] = {};
  template <class F>
  double operator()(float p, F&& f) {
    std::uint32_t bits;
    std::memcpy(&bits, &p, sizeof bits);
    const std::uint32_t slot = (bits * 0x9E3779B1u) >> 28;  // Fibonacci hashing: the low mantissa bits vary most
    if (key[slot] != bits) {
      key[slot] = bits;
      value[slot] = f(p);
    }
    return value[slot];
  }
};

/// Thesis Eq. 4.4: g(p) = k / sqrt(2 pi sigma^2) exp(-(p - mu)^2 / (2 sigma^2)) summed over the
/// counted cells, memoised.
struct GaussianKernel {
  static constexpr bool kCountedOnly = true;
  static constexpr bool kSumsRuns = true;
  double mu = 0.5, a = 3.989422804014327, b = 50.0;  // defaults: mu 0.5, sigma 0.1, k 1
  ProbabilityMemo memo;
  static GaussianKernel make(double mu, double sigma, double k) {
    GaussianKernel g;
    g.mu = mu, g.a = k / std::sqrt(2.0 * kPi * sigma * sigma), g.b = 1.0 / (2.0 * sigma * sigma);
    return g;
  }
  void beginRay() {}
  double cell(std::size_t, float p, bool counted) {
    if (!counted) return 0.0;
    return memo(p, [this](float q) {
      const double d = double(q) - mu;
      return a * std::exp(-d * d * b);
    });
  }
  double endRay(bool) { return 0.0; }
  double finishView(double sum) { return sum; }
};

/// A gain declaring `static constexpr bool kSilentBeforeCounted = true` adds nothing for the
/// cells before a ray's first counted one, and nothing it adds later depends on them except
/// through the visibility.
template <class G, class = void>
struct SilentBeforeCounted : std::false_type {};
template <class G>
struct SilentBeforeCounted<G, std::void_t<decltype(G::kSilentBeforeCounted)>>
    : std::bool_constant<G::kSilentBeforeCounted> {};

/// The visibility-weighted gains of Isler et al. (ICRA 2016) and Delmerico et al. (2018): along a
/// ray the visibility of a cell is the product of visibilityFactor() over the cells before it;
/// `Gain` says what a cell adds given that visibility:
///   double operator()(std::size_t idx, float p, bool counted, double visibility);
///   void beginRay();   // per-ray state of the gain, if any
/// A gain silent before the counted cells (above) lets the engine leap through free or unknown
/// space in front of the target: there only the visibility changes, by factor^n.
template <class Gain>
struct VisibilityKernel {
  static constexpr bool kPassesUncounted = SilentBeforeCounted<Gain>::value;
  Gain gain;
  bool legacy = false;
  double visibility = 1.0;
  void beginRay() {
    visibility = 1.0;
    gain.beginRay();
  }
  double cell(std::size_t idx, float p, bool counted) {
    const double g = gain(idx, p, counted, visibility);
    visibility *= visibilityFactor(p, legacy);
    return g;
  }
  // pow against the walk's product of n equal factors: a relative difference of about n ulps.
  void pass(float p, int n) { visibility *= std::pow(visibilityFactor(p, legacy), n); }
  double endRay(bool) { return 0.0; }
  double finishView(double s) { return s; }
};

/// Isler et al.'s occlusion-aware gain: the entropy of each counted cell times its visibility
/// (the `occlusion_aware` scorer; the benchmark's visibility-weighted kernel).
struct VisibleEntropyGain {
  static constexpr bool kSilentBeforeCounted = true;
  ProbabilityMemo entropy;
  void beginRay() {}
  double operator()(std::size_t, float p, bool counted, double vis) {
    return counted ? vis * entropy(p, occupancyEntropy) : 0.0;
  }
};

/// Base of ray-casting scorers (CRTP): binds the shared ray rules, configures the caster and
/// hands `Derived::kernel()` to it per batch. Optional hooks of Derived:
/// `configureKernel(context)` after the caster is set up, `prepare(grid)` once per snapshot for
/// side data (e.g. a distance field).
template <class Derived>
class RayCastingScorer : public Scorer {
 public:
  /// occupied_threshold, ray_step_px, engine: the ray rules of the thesis scorer.
  static void declareRayParameters(ParamBinder<Derived>& p) {
    p.add("occupied_threshold", &RayCastingScorer::occupied_threshold_,
          "a ray stops at the first cell with P above this (thesis T)")
        .range(0.5, 1.0);
    p.add("ray_step_px", &RayCastingScorer::ray_step_px_, "cast one ray per N x N pixels; 0 = camera.ray_step_px")
        .range(0, 1000)
        .withUnit("px");
    p.choice("engine", &RayCastingScorer::engine_,
             {{"fast", ViewRayCaster::Engine::Fast}, {"reference", ViewRayCaster::Engine::Reference}},
             "fast: map snapshot (dense; sparse past 1 GiB) + culling; reference: OctoMap key rays (for checking)");
  }
  /// For gains built on surfaces: the occupancy above which a cell is a (seen) surface. Lower than
  /// the ray-stopping threshold by default: one hit (P = 0.7) makes a surface, two stop rays.
  static void declareSurfaceThreshold(ParamBinder<Derived>& p) {
    p.add("surface_threshold", &RayCastingScorer::surface_,
          "a cell above this occupancy is surface (OctoMap's occupied)")
        .range(0.0, 1.0);
  }

  void configure(const PlanningContext& ctx) override {
    ctx_ = &ctx;
    caster_.configure(ctx.camera(), ray_step_px_, occupied_threshold_, ctx.target().box(), engine_);
    caster_.setMemoryBudget(ctx.budget().memory_mb);
    caster_.setClearance(clearanceFor<decltype(self().kernel())>());
    self().configureKernel(ctx);
  }

  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    caster_.prepare(ctx_->map(), views, ctx_->threads());
    if (caster_.generation() != prepared_) {
      // Only a scorer with side data per cell needs the dense snapshot (snapshot() says so where
      // the snapshot is sparse); the others score either.
      if constexpr (!std::is_same_v<decltype(&Derived::prepare), void (RayCastingScorer::*)(const OccupancyGrid&)>)
        self().prepare(caster_.snapshot(ctx_->map(), views, ctx_->threads()));
      prepared_ = caster_.generation();
    }
    caster_.scoreBatch(ctx_->map(), views, scores, ctx_->threads(), self().kernel());
  }

 protected:
  void configureKernel(const PlanningContext&) {}
  void prepare(const OccupancyGrid&) {}
  Derived& self() { return static_cast<Derived&>(*this); }
  const PlanningContext* ctx_ = nullptr;
  ViewRayCaster caster_;
  std::uint64_t prepared_ = ~std::uint64_t(0);
  double occupied_threshold_ = 0.8;
  int ray_step_px_ = 0;
  ViewRayCaster::Engine engine_ = ViewRayCaster::Engine::Fast;
  float surface_ = 0.5f;
};

/// Base of the visibility-weighted scorers: binds `visibility` and builds the kernel from
/// `Derived::gain()`.
template <class Derived>
class VisibilityScorer : public RayCastingScorer<Derived> {
 public:
  static void declareVisibility(ParamBinder<Derived>& p) {
    p.choice("visibility", &VisibilityScorer::legacy_, {{"paper", false}, {"legacy", true}},
             "visibility factor per cell: paper (1 - P) or legacy (P)");
  }
  auto kernel() const {
    using Gain = decltype(static_cast<const Derived*>(this)->gain());
    return VisibilityKernel<Gain>{static_cast<const Derived*>(this)->gain(), legacy_};
  }

 protected:
  bool legacy_ = false;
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
