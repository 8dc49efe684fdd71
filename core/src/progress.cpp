#include "vantage/progress.hpp"

#include <spdlog/spdlog.h>

namespace vantage {

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() {
  if (reported_) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    spdlog::info("{}: {}/{} done in {:.1f} s", label_, done_.load(), total_, s);
  }
}

void Progress::advance(std::size_t n) {
  const std::size_t done = done_.fetch_add(n) + n;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::seconds(1)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (now - last_ < std::chrono::seconds(1)) return;
  last_ = now;
  reported_ = true;
  const double s = std::chrono::duration<double>(now - start_).count();
  const double frac = total_ ? double(done) / double(total_) : 0.0;
  const double left = frac > 0 ? s * (1.0 - frac) / frac : 0.0;
  spdlog::info("{}: {}/{} ({:.0f}%), {:.1f} s, ~{:.1f} s left", label_, done, total_, 100.0 * frac, s, left);
}

}  // namespace vantage
