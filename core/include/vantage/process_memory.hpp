#pragma once
// How a vantage process asks glibc to keep the memory it frees (docs/performance.md, "Tenth
// pass"). A mission frees and allocates again its snapshot, clouds, octree nodes and k-d trees
// every step; with glibc's defaults the heap's freed top goes back to the kernel and blocks above
// 128 KiB are mapped anew, and the kernel zeroes every page of it again on the next touch.
#include <cstddef>

namespace vantage {

/// What keepFreedMemory() set: a threshold the environment's GLIBC_TUNABLES already names is
/// left as the user set it.
struct FreedMemorySettings {
  bool trim_threshold = false;  ///< the heap's freed top is kept up to kKeptHeapTop
  bool mmap_threshold = false;  ///< blocks up to kLargestHeapBlock come from the heap, not mmap
};

/// The freed heap top kept (1 GiB: more than any mission's peak on the bundled scenes).
constexpr std::size_t kKeptHeapTop = std::size_t(1) << 30;
/// Blocks up to this size come from the heap (32 MiB, the most glibc allows on 64-bit).
constexpr std::size_t kLargestHeapBlock = std::size_t(32) << 20;

/// Sets glibc's trim and mmap thresholds for this process (mallopt), except where `glibc_tunables`
/// (the value of GLIBC_TUNABLES, or null) names one. For short-lived processes: what a process
/// frees is not returned to the system until it exits.
FreedMemorySettings keepFreedMemory(const char* glibc_tunables);

}  // namespace vantage
