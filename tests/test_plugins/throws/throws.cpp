// A plugin whose configure() throws.
#include <stdexcept>

#include "vantage/roles/scorer.hpp"

namespace {
class Throws : public vantage::Scorer {
 public:
  static void declareParameters(vantage::ParamBinder<Throws>&) {}
  void configure(const vantage::PlanningContext&) override { throw std::runtime_error("calibration file missing"); }
  void scoreBatch(const std::vector<vantage::View>&, std::vector<double>&) override {}
};
}  // namespace

VANTAGE_EXPORT_SCORER(test_throws, Throws, "test: throws in configure")
