// A scorer that scores its first batch (the step's own scoring of the initial views), then
// throws: the failure happens inside the optimizer's search, and must still be named as the
// scorer's.
#include <stdexcept>

#include "vantage/roles/scorer.hpp"

namespace {
class ScorerThrowsLater : public vantage::Scorer {
 public:
  static void declareParameters(vantage::ParamBinder<ScorerThrowsLater>&) {}
  void configure(const vantage::PlanningContext&) override {}
  void scoreBatch(const std::vector<vantage::View>& views, std::vector<double>& scores) override {
    if (batches_++ > 0) throw std::runtime_error("the GPU went away");
    for (std::size_t k = 0; k < views.size(); ++k) scores[k] = 1.0 + double(k);
  }

 private:
  int batches_ = 0;
};
}  // namespace

VANTAGE_EXPORT_SCORER(test_scorer_throws_later, ScorerThrowsLater, "test: throws from its second batch on")
