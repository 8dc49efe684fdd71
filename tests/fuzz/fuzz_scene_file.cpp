// The scene-file loader (objects, primitives and meshes named by the file).
#include "fuzz_support.hpp"
#include "vantage/errors.hpp"
#include "vantage/sim/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vantage::fuzz::writeScratch("scene.yaml", data, size);
  try {
    vantage::sim::Scene scene = vantage::sim::loadSceneFile(path);
    scene.build();
  } catch (const vantage::Error&) {
  }
  return 0;
}
