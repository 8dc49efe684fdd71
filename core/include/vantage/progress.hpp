#pragma once
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace vantage {

/// Progress of a long stage: silent for the first second, then a log line about every second
/// ("scoring 12000/65856 (18%), 2.1 s, ~9.4 s left"). Thread-safe advance().
class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  void advance(std::size_t n = 1);

 private:
  std::string label_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
  bool reported_ = false;
};

}  // namespace vantage
