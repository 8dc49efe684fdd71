// The config loader with --set overrides: the input is a config, then optional lines
// "--set key=value" after a line "%%".
#include <sstream>

#include "fuzz_support.hpp"
#include "vantage/config.hpp"
#include "vantage/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t split = text.find("\n%%\n");
  std::vector<vantage::Override> overrides;
  if (split != std::string::npos) {
    std::istringstream lines(text.substr(split + 4));
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("--set ", 0) == 0) {
        try {
          overrides.push_back(vantage::parseOverride(line.substr(6)));
        } catch (const vantage::Error&) {
        }
      }
  }
  try {
    const auto cfg = vantage::parseConfig(text.substr(0, split), "fuzz.yaml", vantage::fuzz::registry(), overrides);
    (void)cfg.resolved();
  } catch (const vantage::Error&) {
  }
  return 0;
}
