// A plugin whose configure() throws.
#include <stdexcept>

#include "vantage/roles/scorer.hpp"

namespace {
class Throws : public vantage::Scorer {
 public:
  static vantage::ParamSchema declareParameters() { return {}; }
  void configure(vantage::MissionContext&, const vantage::ParamSet&) override {
    throw std::runtime_error("calibration file missing");
  }
  void scoreBatch(const std::vector<vantage::View>&, std::vector<double>&) override {}
};
}  // namespace

VANTAGE_EXPORT_SCORER(test_throws, Throws, "test: throws in configure")
