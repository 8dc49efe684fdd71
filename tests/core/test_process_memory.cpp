#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdio>
#include <cstdlib>

#include "vantage/process_memory.hpp"

using namespace vantage;

namespace {
constexpr std::size_t kMiB = std::size_t(1) << 20;

// The main arena's heap and the mapped blocks as glibc counts them, around one block.
struct BlockTrace {
  bool mapped;              // the block had a mapping of its own
  std::size_t heap_in_use;  // the heap's size while the block was held
  std::size_t heap_after;   // and after it was freed
};
BlockTrace allocateAndFree(std::size_t bytes) {
  const std::size_t blocks_before = mallinfo2().hblks;
  auto* p = static_cast<volatile char*>(std::malloc(bytes));
  p[0] = 1;  // a block no one touches may be left out by the compiler
  const struct mallinfo2 held = mallinfo2();
  std::free(const_cast<char*>(p));
  return {held.hblks > blocks_before, held.arena, mallinfo2().arena};
}
bool trimmed(const BlockTrace& t) { return t.heap_after + 8 * kMiB < t.heap_in_use; }

// The checks run in a process of their own: a death test re-executes this binary with the one
// test, so no block an earlier test freed can serve the 16 MiB in place of the heap's top. The
// process exits with the number of checks that failed, each printed.
int failed = 0;
void check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "failed: %s\n", what);
  ++failed;
}
#define EXPECT_IN_A_FRESH_PROCESS(checks)                                           \
  do {                                                                              \
    GTEST_FLAG_SET(death_test_style, "threadsafe");                                 \
    EXPECT_EXIT(((checks)(), std::exit(failed)), ::testing::ExitedWithCode(0), ""); \
  } while (0)

// glibc's starting thresholds (128 KiB each), fixed so that the sizes freed do not move them.
void glibcDefaults() {
  check(mallopt(M_MMAP_THRESHOLD, 128 * 1024) == 1, "mallopt(M_MMAP_THRESHOLD, 128 KiB)");
  check(mallopt(M_TRIM_THRESHOLD, 128 * 1024) == 1, "mallopt(M_TRIM_THRESHOLD, 128 KiB)");
}

// glibc's mallopt answers 1. An allocator in its place (ASan's answers 0) has neither its
// thresholds nor its counts, so there is nothing to check.
bool glibcAllocates() { return mallopt(M_MMAP_THRESHOLD, 128 * 1024) == 1; }

void keptByDefault() {
  glibcDefaults();
  check(allocateAndFree(16 * kMiB).mapped, "by default 16 MiB has a mapping of its own");
  check(mallopt(M_MMAP_THRESHOLD, int(kLargestHeapBlock)) == 1, "mallopt(M_MMAP_THRESHOLD, 32 MiB)");
  const BlockTrace heap = allocateAndFree(16 * kMiB);
  check(!heap.mapped, "below the mmap threshold 16 MiB comes from the heap");
  check(trimmed(heap), "with the default trim threshold the freed top goes back");

  glibcDefaults();
  const FreedMemorySettings set = keepFreedMemory(nullptr);
  check(set.trim_threshold && set.mmap_threshold, "keepFreedMemory(nullptr) sets both thresholds");
  const BlockTrace kept = allocateAndFree(16 * kMiB);
  check(!kept.mapped, "after keepFreedMemory 16 MiB comes from the heap");
  check(kept.heap_in_use >= 16 * kMiB && kept.heap_after == kept.heap_in_use, "and the heap keeps it when freed");
  check(allocateAndFree(64 * kMiB).mapped, "64 MiB, above the most glibc lets the heap hold, is mapped");
}

void mmapThresholdNamed() {
  glibcDefaults();
  const FreedMemorySettings set = keepFreedMemory("glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=131072");
  check(set.trim_threshold && !set.mmap_threshold, "an mmap_threshold tunable: only the trim threshold set");
  check(allocateAndFree(16 * kMiB).mapped, "so 16 MiB still has a mapping of its own");
}

void trimThresholdNamed() {
  glibcDefaults();
  const FreedMemorySettings set = keepFreedMemory("glibc.malloc.trim_threshold=131072");
  check(!set.trim_threshold && set.mmap_threshold, "a trim_threshold tunable: only the mmap threshold set");
  const BlockTrace heap = allocateAndFree(16 * kMiB);
  check(!heap.mapped, "16 MiB comes from the heap");
  check(trimmed(heap), "and its freed top goes back");
}
}  // namespace

TEST(ProcessMemory, ALargeBlockComesFromTheHeapAndStaysThereWhenFreed) {
  if (!glibcAllocates()) GTEST_SKIP() << "malloc is not glibc's here (a sanitizer's?): nothing of glibc's to check";
  EXPECT_IN_A_FRESH_PROCESS(keptByDefault);
}

TEST(ProcessMemory, AThresholdTheEnvironmentNamesIsLeftAsTheUserSetIt) {
  if (!glibcAllocates()) GTEST_SKIP() << "malloc is not glibc's here (a sanitizer's?): nothing of glibc's to check";
  EXPECT_IN_A_FRESH_PROCESS(mmapThresholdNamed);
  EXPECT_IN_A_FRESH_PROCESS(trimThresholdNamed);
}
