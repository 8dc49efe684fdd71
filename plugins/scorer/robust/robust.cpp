// A view that still scores well when the UAV arrives off target: the expected score (or a
// quantile of it) of the inner scorer over K pose samples from the executor's error model.
#include <algorithm>
#include <cmath>

#include "vantage/errors.hpp"
#include "vantage/roles/scorer.hpp"

namespace vantage::scorer {

class Robust : public Scorer {
 public:
  static void declareParameters(ParamBinder<Robust>& p) {
    p.plugin("inner", &Robust::inner_, "gaussian", "the scorer to make robust, with its parameters");
    p.add("samples", &Robust::samples_, "pose samples K per view (the same K offsets for every view)").range(1, 1000);
    p.choice("statistic", &Robust::use_quantile_, {{"mean", false}, {"quantile", true}},
             "mean of the K scores, or their quantile");
    p.add("quantile", &Robust::quantile_, "with statistic: quantile, e.g. 0.2 = a score 80 % of arrivals beat")
        .range(0, 1);
    p.add("position_sigma_m", &Robust::position_sigma_m_, "per-axis position error; < 0: the executor's error model")
        .withUnit("m");
    p.add("yaw_sigma_deg", &Robust::yaw_sigma_deg_, "yaw error; < 0: the executor's error model").withUnit("deg");
  }

  void configure(const PlanningContext& ctx) override {
    if (inner_->type() == "robust") throw ConfigError("robust: the inner scorer cannot be robust itself");
    PoseErrorModel model = ctx.poseErrorModel();
    if (position_sigma_m_ >= 0) model.position_sigma_m = position_sigma_m_;
    if (yaw_sigma_deg_ >= 0) model.yaw_sigma_rad = deg2rad(yaw_sigma_deg_);
    // Common random numbers: one set of K offsets from the run's seed, applied to every view, so
    // that scores of different views compare the same arrivals and do not depend on the batch.
    std::mt19937_64 rng = ctx.rng(*this);
    std::normal_distribution<double> g(0.0, 1.0);
    offsets_.clear();
    for (int k = 0; k < samples_; ++k) {
      const Eigen::Vector3d d = drawVector(g, rng);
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
      if (!use_quantile_) {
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
  int samples_ = 8;
  bool use_quantile_ = false;
  double quantile_ = 0.2, position_sigma_m_ = -1.0, yaw_sigma_deg_ = -1.0;
  std::vector<Offset> offsets_;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(robust, vantage::scorer::Robust,
                      "expected (or quantile) score of an inner scorer over K sampled arrival poses")
