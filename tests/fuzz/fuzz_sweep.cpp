// The sweep-file loader. Runs are validated as configs; the per-run mission check (scene loading,
// plugin set-up) is off and the runs are capped, so that one input cannot take minutes.
#include "fuzz_support.hpp"
#include "vantage/errors.hpp"
#include "vantage/experiments/sweep_plan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vantage::fuzz::writeScratch("sweep.yaml", data, size);
  vantage::experiments::SweepLoadOptions options;
  options.check_missions = false;
  options.max_runs_cap = 64;
  try {
    (void)vantage::experiments::loadSweep(path, vantage::fuzz::registry(), options);
  } catch (const vantage::Error&) {
  }
  return 0;
}
