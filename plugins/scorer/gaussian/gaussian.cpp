// Thesis Eq. 4.4: every target cell a ray reaches adds a Gaussian of its occupancy probability.
#include "vantage/information.hpp"

namespace vantage::scorer {

class Gaussian : public RayCastingScorer<Gaussian> {
 public:
  static void declareParameters(ParamBinder<Gaussian>& p) {
    p.add("mu", &Gaussian::mu_, "mean of the Gaussian: the occupancy that is worth most (unknown)").range(0, 1);
    p.add("sigma", &Gaussian::sigma_, "standard deviation of the Gaussian (thesis sigma0)").range(1e-4, 10);
    p.add("k", &Gaussian::k_, "scale of g(x); the printed constant is garbled, only relative scores matter")
        .range(1e-9, 1e9);
    declareRayParameters(p);
  }
  GaussianKernel kernel() const { return GaussianKernel::make(mu_, sigma_, k_); }

 private:
  double mu_ = 0.5, sigma_ = 0.1, k_ = 1.0;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(gaussian, vantage::scorer::Gaussian,
                      "thesis Eq. 4.4: sum of a Gaussian of each reached target cell's occupancy")
