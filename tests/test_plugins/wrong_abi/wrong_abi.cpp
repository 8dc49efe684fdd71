// A plugin built against another core ABI (simulated by overriding the ABI number).
#include "vantage/version.hpp"
#undef VANTAGE_PLUGIN_ABI_VERSION
#define VANTAGE_PLUGIN_ABI_VERSION 999
#include "vantage/roles/scorer.hpp"

namespace {
class Old : public vantage::Scorer {
 public:
  static void declareParameters(vantage::ParamBinder<Old>&) {}
  void configure(const vantage::PlanningContext&) override {}
  void scoreBatch(const std::vector<vantage::View>&, std::vector<double>&) override {}
};
}  // namespace

VANTAGE_EXPORT_SCORER(test_wrong_abi, Old, "test: wrong ABI")
