// A view that still scores well when the UAV arrives off target: the expected score (or a
// quantile of it) of the inner scorer over K pose samples from the executor's error model.
#include <algorithm>
#include <cmath>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/registry.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/roles/scorer.hpp"

namespace vantage::scorer {

class Robust : public Scorer {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    s.addPlugin("inner", int(Role::Scorer), "gaussian", "the scorer to make robust, with its parameters");
    s.addInt("samples", 8, "pose samples K per view (the same K offsets for every view)").range(1, 1000);
    s.addString("statistic", "mean", "mean of the K scores, or their quantile").oneOf({"mean", "quantile"});
    s.addDouble("quantile", 0.2, "with statistic: quantile, e.g. 0.2 = a score 80 % of arrivals beat").range(0, 1);
    s.addDouble("position_sigma_m", -1.0, "per-axis position error; < 0: the executor's error model").withUnit("m");
    s.addDouble("yaw_sigma_deg", -1.0, "yaw error; < 0: the executor's error model").withUnit("deg");
    return s;
  }

  void configure(MissionContext& ctx, const ParamSet& p) override {
    if (!ctx.registry) throw PluginError("robust needs the plugin registry to build its inner scorer");
    const NestedPlugin& inner = p.getPlugin("inner");
    if (inner.type == "robust") throw ConfigError("robust: the inner scorer cannot be robust itself");
    inner_ = ctx.registry->create<Scorer>(Role::Scorer, inner.type);
    configurePlugin(*inner_, Role::Scorer, ctx, inner.params);
    PoseErrorModel model = ctx.executor ? ctx.executor->poseErrorModel() : PoseErrorModel{};
    if (p.getDouble("position_sigma_m") >= 0) model.position_sigma_m = p.getDouble("position_sigma_m");
    if (p.getDouble("yaw_sigma_deg") >= 0) model.yaw_sigma_rad = deg2rad(p.getDouble("yaw_sigma_deg"));
    quantile_ = p.getString("statistic") == "quantile" ? p.getDouble("quantile") : -1.0;
    // Common random numbers: one set of K offsets from the run's seed, applied to every view, so
    // that scores of different views compare the same arrivals and do not depend on the batch.
    std::mt19937_64 rng = ctx.rng("scorer.robust");
    std::normal_distribution<double> g(0.0, 1.0);
    offsets_.clear();
    for (long long k = 0; k < p.getInt("samples"); ++k) {
      const Eigen::Vector3d d(g(rng), g(rng), g(rng));
      offsets_.push_back({model.position_sigma_m * d, model.yaw_sigma_rad * g(rng)});
    }
  }

  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    const std::size_t K = offsets_.size();
    std::vector<View> samples;
    samples.reserve(views.size() * K);
    for (const View& v : views)
      for (const auto& o : offsets_) {
        View s = v;
        s.position_m += o.position;
        s.yaw_rad = wrapAngle(s.yaw_rad + o.yaw);
        samples.push_back(s);
      }
    std::vector<double> out(samples.size());
    inner_->scoreBatch(samples, out);
    std::vector<double> k_scores(K);
    for (std::size_t i = 0; i < views.size(); ++i) {
      std::copy(out.begin() + i * K, out.begin() + (i + 1) * K, k_scores.begin());
      if (quantile_ < 0) {
        double sum = 0;
        for (double s : k_scores) sum += s;
        scores[i] = sum / double(K);
      } else {
        // Linear interpolation between order statistics (type 7, as numpy's default).
        std::sort(k_scores.begin(), k_scores.end());
        const double h = quantile_ * double(K - 1);
        const std::size_t lo = std::size_t(std::floor(h)), hi = std::min(K - 1, lo + 1);
        scores[i] = k_scores[lo] + (h - double(lo)) * (k_scores[hi] - k_scores[lo]);
      }
    }
  }

 private:
  struct Offset {
    Eigen::Vector3d position;
    double yaw;
  };
  std::shared_ptr<Scorer> inner_;
  std::vector<Offset> offsets_;
  double quantile_ = -1.0;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(robust, vantage::scorer::Robust,
                      "expected (or quantile) score of an inner scorer over K sampled arrival poses")
