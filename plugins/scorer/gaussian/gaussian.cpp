// Thesis Eq. 4.4: every target cell a ray reaches adds a Gaussian of its occupancy probability.
#include <cmath>

#include "vantage/context.hpp"
#include "vantage/roles/scorer.hpp"
#include "vantage/view_ray_caster.hpp"
#include "vantage/world_model.hpp"

namespace vantage::scorer {

class Gaussian : public Scorer {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    s.addDouble("mu", 0.5, "mean of the Gaussian: the occupancy that is worth most (unknown)").range(0, 1);
    s.addDouble("sigma", 0.1, "standard deviation of the Gaussian (thesis sigma0)").range(1e-4, 10);
    s.addDouble("k", 1.0, "scale of g(x); the printed constant is garbled, only relative scores matter").range(1e-9, 1e9);
    ViewRayCaster::declareParameters(s);
    return s;
  }

  void configure(MissionContext& ctx, const ParamSet& p) override {
    ctx_ = &ctx;
    mu_ = p.getDouble("mu");
    const double sigma = p.getDouble("sigma");
    scale_ = p.getDouble("k") / std::sqrt(2.0 * kPi * sigma * sigma);
    inv_two_var_ = 1.0 / (2.0 * sigma * sigma);
    caster_.configure(ctx.camera, p, ctx.target.box());
  }

  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    caster_.scoreBatch(*ctx_->map, views, scores, ctx_->threads, Kernel{mu_, scale_, inv_two_var_});
  }

 private:
  // g(p) with a one-entry memo: consecutive cells of a ray mostly share their probability (all
  // unknown cells are 0.5), so most exp() calls are saved; exact, not an approximation.
  struct Kernel {
    static constexpr bool kCountedOnly = true;
    double mu, a, b;
    float last_p = -1.0f;
    double last_g = 0.0;
    void beginRay() {}
    double cell(std::size_t, float p, bool counted) {
      if (!counted) return 0.0;
      if (p != last_p) {
        const double d = double(p) - mu;
        last_p = p;
        last_g = a * std::exp(-d * d * b);
      }
      return last_g;
    }
    double endRay(bool) { return 0.0; }
    double finishView(double sum) { return sum; }
  };

  MissionContext* ctx_ = nullptr;
  ViewRayCaster caster_;
  double mu_ = 0.5, scale_ = 1.0, inv_two_var_ = 50.0;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(gaussian, vantage::scorer::Gaussian,
                      "thesis Eq. 4.4: sum of a Gaussian of each reached target cell's occupancy")
