// The thesis' validation set (§5.2.1): an N x N x N grid around every initial view, best of all.
#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/progress.hpp"
#include "vantage/roles/look_at.hpp"
#include "vantage/roles/optimizer.hpp"

namespace vantage::optimizer {

class ExhaustiveGrid : public Optimizer {
 public:
  static void declareParameters(ParamBinder<ExhaustiveGrid>& p) {
    p.add("n", &ExhaustiveGrid::n_, "grid points per axis around each initial view (thesis: 14)").range(1, 200);
    p.add("step_m", &ExhaustiveGrid::step_, "grid spacing (thesis: 0.1)").range(1e-3, 10).withUnit("m");
    p.choice("orientation", &ExhaustiveGrid::aim_, {{"seed", false}, {"target", true}},
             "a grid view's yaw and tilt: its initial view's (thesis) or turned to the target's centre");
    p.add("batch", &ExhaustiveGrid::batch_, "views per scorer call (bounds memory; any size gives the same scores)")
        .range(1, 1000000);
  }

  void configure(const PlanningContext& ctx, Scorer& scorer, const CollisionChecker& collision) override {
    centre_ = ctx.target().box().center();
    scorer_ = &scorer;
    collision_ = &collision;
    const double views = double(ctx.initialViews().size()) * n_ * n_ * n_;
    const std::string what = "exhaustive_grid (" + std::to_string(ctx.initialViews().size()) + " initial views x " +
                             std::to_string(n_) + "^3)";
    checkBudget(views, ctx.budget().max_views_per_step, what, "views per step", "max_views_per_step",
                "lower optimizer.n or the initializer's n");
    checkBudget(views * double(sizeof(EvaluatedView)) / (1 << 20), ctx.budget().memory_mb, what, "MiB of views",
                "memory_mb", "lower optimizer.n or the initializer's n");
  }

  OptimizerResult optimize(const std::vector<View>& initial, const std::vector<double>& scores) override {
    OptimizerResult res;
    std::vector<EvaluatedView> grid;
    grid.reserve(initial.size() * n_ * n_ * n_);
    // Offsets -floor(n/2) .. n-1-floor(n/2) steps (-7..6 for n = 14): the initial view and the
    // hill-climbing lattice around it are grid points, so the grid bounds hill climbing's search.
    const int c = n_ / 2;
    for (std::size_t k = 0; k < initial.size(); ++k)
      for (int iz = 0; iz < n_; ++iz)
        for (int iy = 0; iy < n_; ++iy)
          for (int ix = 0; ix < n_; ++ix) {
            View v = initial[k];
            v.position_m += step_ * Eigen::Vector3d(ix - c, iy - c, iz - c);
            if (aim_) v = lookAt(v.position_m, centre_);
            const bool ok = collision_->isFree(v.position_m);
            grid.push_back({v, 0.0, ok ? ViewKind::Grid : ViewKind::Rejected, int(k)});
          }
    std::vector<View> batch;
    std::vector<std::size_t> index;
    std::vector<double> out;
    Progress progress("exhaustive_grid: scoring", grid.size());
    auto flush = [&] {
      out.assign(batch.size(), 0.0);
      scorer_->scoreBatch(batch, out);
      for (std::size_t i = 0; i < batch.size(); ++i) grid[index[i]].score = out[i];
      res.evaluations += batch.size();
      progress.advance(batch.size());
      batch.clear();
      index.clear();
    };
    for (std::size_t i = 0; i < grid.size(); ++i) {
      if (grid[i].kind == ViewKind::Rejected) continue;
      batch.push_back(grid[i].view);
      index.push_back(i);
      if (batch.size() == batch_) flush();
    }
    if (!batch.empty()) flush();
    const EvaluatedView* best = nullptr;
    for (const auto& g : grid)
      if (g.kind != ViewKind::Rejected && (!best || g.score > best->score)) best = &g;
    if (!best) {
      res.status = OptimizerStatus::NoValidView;
      res.message = "every grid view collides";
      int seed = 0;
      for (std::size_t i = 1; i < scores.size(); ++i)
        if (scores[i] > scores[seed]) seed = int(i);
      res.best = initial[seed];
      res.seed_index = seed;
    } else {
      res.best = best->view;
      res.best_score = best->score;
      res.seed_index = best->seed_index;
    }
    res.evaluated = std::move(grid);
    return res;
  }

 private:
  Scorer* scorer_ = nullptr;
  const CollisionChecker* collision_ = nullptr;
  int n_ = 14;
  double step_ = 0.1;
  std::size_t batch_ = 4096;
  bool aim_ = false;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
};

}  // namespace vantage::optimizer

VANTAGE_EXPORT_OPTIMIZER(exhaustive_grid, vantage::optimizer::ExhaustiveGrid,
                         "thesis validation set: N^3 grid around every initial view, best of all")
