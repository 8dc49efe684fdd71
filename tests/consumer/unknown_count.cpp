// The tutorial's plugin (docs/writing-a-plugin.md), built out of tree.
#include <cmath>

#include "vantage/context.hpp"
#include "vantage/roles/scorer.hpp"
#include "vantage/view_ray_caster.hpp"

namespace vantage::scorer {

class UnknownCount : public Scorer {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    s.addDouble("unknown_band", 0.02, "|P - 0.5| below this counts as unknown").range(0, 0.5);
    ViewRayCaster::declareParameters(s);  // occupied_threshold, ray_step_px, engine: the shared ray rules
    return s;
  }

  void configure(MissionContext& ctx, const ParamSet& p) override {
    ctx_ = &ctx;
    band_ = p.getDouble("unknown_band");
    caster_.configure(ctx.camera, p, ctx.target.box());
  }

  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    const float band = float(band_);
    caster_.scoreBatch(*ctx_->map, views, scores, ctx_->threads,
                       voxelKernel([band](float p) { return std::abs(p - 0.5f) < band ? 1.0 : 0.0; }));
  }

 private:
  MissionContext* ctx_ = nullptr;
  ViewRayCaster caster_;
  double band_ = 0.02;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(unknown_count, vantage::scorer::UnknownCount,
                      "number of never-observed target cells the rays reach")
