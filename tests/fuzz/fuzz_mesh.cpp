// The mesh loader: the first byte picks the format (PLY, OBJ, OFF, STL), the rest is the file.
#include "fuzz_support.hpp"
#include "vantage/errors.hpp"
#include "vantage/sim/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExtensions[] = {".ply", ".obj", ".off", ".stl"};
  const std::string path =
      vantage::fuzz::writeScratch(std::string("mesh") + kExtensions[data[0] % 4], data + 1, size - 1);
  try {
    (void)vantage::sim::loadMesh(path);
  } catch (const vantage::Error&) {
  }
  return 0;
}
