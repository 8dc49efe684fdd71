// Thesis Algorithm 2 (§4.4): climb from the best initial view through the six axis neighbours.
#include <array>
#include <map>
#include <tuple>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/look_at.hpp"
#include "vantage/roles/optimizer.hpp"

namespace vantage::optimizer {

class HillClimb : public Optimizer {
 public:
  static void declareParameters(ParamBinder<HillClimb>& p) {
    p.add("step_m", &HillClimb::step_, "distance to the six adjacent views (thesis: 0.1)")
        .range(1e-3, 10)
        .withUnit("m");
    p.add("max_steps", &HillClimb::max_steps_, "upper bound on moves (a safety net; the climb ends at a local maximum)")
        .range(1, 100000);
    p.add("cache", &HillClimb::cache_, "remember every evaluated position and never score it twice (§4.4.1)");
    p.choice("orientation", &HillClimb::aim_, {{"seed", false}, {"target", true}},
             "a neighbour's yaw and tilt: the initial view's it climbs from (thesis) or turned to the target's centre");
  }

  void configure(const PlanningContext& ctx, Scorer& scorer, const CollisionChecker& collision) override {
    centre_ = ctx.target().box().center();
    scorer_ = &scorer;
    collision_ = &collision;
  }

  OptimizerResult optimize(const std::vector<View>& initial, const std::vector<double>& scores) override {
    OptimizerResult res;
    int seed = 0;
    for (std::size_t i = 1; i < scores.size(); ++i)
      if (scores[i] > scores[seed]) seed = int(i);
    const View& origin = initial[std::size_t(seed)];
    using Key = std::tuple<int, int, int>;  // lattice offset from the seed, in steps
    std::map<Key, double> known;            // score, or -1 when rejected
    Key cur{0, 0, 0};
    double cur_score = scores[seed];
    known[cur] = cur_score;
    // The start keeps the initial view's orientation either way: its score is the initial one's.
    auto viewAt = [&](const Key& k) {
      if (k == Key{0, 0, 0}) return origin;
      View v = origin;
      v.position_m += step_ * Eigen::Vector3d(std::get<0>(k), std::get<1>(k), std::get<2>(k));
      return aim_ ? lookAt(v.position_m, centre_) : v;
    };
    static const std::array<Key, 6> kMoves = {Key{1, 0, 0},  Key{-1, 0, 0}, Key{0, 1, 0},
                                              Key{0, -1, 0}, Key{0, 0, 1},  Key{0, 0, -1}};
    for (int s = 0; s < max_steps_; ++s) {
      std::vector<Key> keys;
      std::vector<View> batch;
      std::vector<std::pair<Key, double>> candidates;
      for (const Key& m : kMoves) {
        const Key k{std::get<0>(cur) + std::get<0>(m), std::get<1>(cur) + std::get<1>(m),
                    std::get<2>(cur) + std::get<2>(m)};
        auto it = known.find(k);
        if (cache_ && it != known.end()) {
          ++res.cache_hits;
          candidates.emplace_back(k, it->second);
          continue;
        }
        const View v = viewAt(k);
        if (!collision_->isFree(v.position_m)) {
          known[k] = -1.0;
          res.evaluated.push_back({v, 0.0, ViewKind::Rejected, seed});
          continue;
        }
        keys.push_back(k);
        batch.push_back(v);
      }
      std::vector<double> out(batch.size());
      if (!batch.empty()) scorer_->scoreBatch(batch, out);
      res.evaluations += batch.size();
      for (std::size_t i = 0; i < batch.size(); ++i) {
        known[keys[i]] = out[i];
        candidates.emplace_back(keys[i], out[i]);
        res.evaluated.push_back({batch[i], out[i], ViewKind::Climb, seed});
      }
      // Best neighbour; ties keep the first in the fixed move order, so the climb is deterministic.
      const std::pair<Key, double>* best = nullptr;
      for (const auto& c : candidates)
        if (!best || c.second > best->second) best = &c;
      if (!best || best->second <= cur_score) break;
      cur = best->first;
      cur_score = best->second;
    }
    res.best = viewAt(cur);
    res.best_score = cur_score;
    res.seed_index = seed;
    return res;
  }

 private:
  Scorer* scorer_ = nullptr;
  const CollisionChecker* collision_ = nullptr;
  double step_ = 0.1;
  int max_steps_ = 200;
  bool cache_ = true;
  bool aim_ = false;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
};

}  // namespace vantage::optimizer

VANTAGE_EXPORT_OPTIMIZER(
    hill_climb, vantage::optimizer::HillClimb,
    "thesis Algorithm 2: climb the six axis neighbours from the best initial view, with a score cache")
