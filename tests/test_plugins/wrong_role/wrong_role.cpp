// Must NOT compile: a scorer exported as an optimizer (tests/CMakeLists.txt checks the message).
#include "vantage/roles/optimizer.hpp"
#include "vantage/roles/scorer.hpp"

namespace {
class NotAnOptimizer : public vantage::Scorer {
 public:
  static void declareParameters(vantage::ParamBinder<NotAnOptimizer>&) {}
  void configure(const vantage::PlanningContext&) override {}
  void scoreBatch(const std::vector<vantage::View>&, std::vector<double>&) override {}
};
}  // namespace

VANTAGE_EXPORT_OPTIMIZER(test_wrong_role, NotAnOptimizer, "test: exported under the wrong role")
