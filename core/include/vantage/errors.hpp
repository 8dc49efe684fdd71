#pragma once
// Typed errors for configuration and loading problems (STYLE.md §7). Algorithm outcomes are
// returned as statuses, never thrown.
#include <stdexcept>
#include <string>

namespace vantage {

/// Base of every error Vantage throws; what() is one complete, user-facing message.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Invalid configuration: what() carries "file:line:column: key.path: problem".
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A plugin could not be found, loaded, or configured.
class PluginError : public Error {
 public:
  using Error::Error;
};

/// A file could not be read or written (mesh, map, output).
class IoError : public Error {
 public:
  using Error::Error;
};

}  // namespace vantage
