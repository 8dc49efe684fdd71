// A modeller whose build() throws: the flight is flown, then modelling fails.
#include <stdexcept>

#include "vantage/roles/modeler.hpp"

namespace {
class ModelerThrows : public vantage::Modeler {
 public:
  static void declareParameters(vantage::ParamBinder<ModelerThrows>&) {}
  void configure(const vantage::PlanningContext&) override {}
  vantage::ModelResult build(const std::vector<vantage::Capture>&, const std::string&) override {
    throw std::runtime_error("the disk is full");
  }
};
}  // namespace

VANTAGE_EXPORT_MODELER(test_modeler_throws, ModelerThrows, "test: throws in build")
