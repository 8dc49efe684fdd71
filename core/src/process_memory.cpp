#include "vantage/process_memory.hpp"

#include <string>  // before the test of __GLIBC__, which a C library header defines
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace vantage {

FreedMemorySettings keepFreedMemory(const char* glibc_tunables) {
  FreedMemorySettings set;
#ifdef __GLIBC__
  const std::string tunables = glibc_tunables ? glibc_tunables : "";
  const auto named = [&](const char* key) { return tunables.find(key) != std::string::npos; };
  // mallopt fixes each threshold: glibc stops moving them with the sizes it sees freed.
  if (!named("glibc.malloc.trim_threshold=")) set.trim_threshold = mallopt(M_TRIM_THRESHOLD, int(kKeptHeapTop)) == 1;
  if (!named("glibc.malloc.mmap_threshold="))
    set.mmap_threshold = mallopt(M_MMAP_THRESHOLD, int(kLargestHeapBlock)) == 1;
#else
  (void)glibc_tunables;
#endif
  return set;
}

}  // namespace vantage
