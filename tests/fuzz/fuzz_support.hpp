#pragma once
// Shared by the libFuzzer targets: the build's plugin registry, a scratch folder, and the rule
// every target checks: bad input ends in a vantage::Error (or a clean return), never a crash, a
// hang, another exception type or a leak.
#include <cstdint>
#include <fstream>
#include <string>

#include "vantage/registry.hpp"

namespace vantage::fuzz {

inline const PluginRegistry& registry() {
  static const PluginRegistry r({VANTAGE_FUZZ_PLUGIN_DIR});
  return r;
}

/// A file with `data` in this process's scratch folder, named `name`.
inline std::string writeScratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/vantage-fuzz.XXXXXX";
    return std::string(::mkdtemp(tmpl));
  }();
  std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

}  // namespace vantage::fuzz
