#pragma once
// What a build was made from, found when it is built (not when CMake configures, which an
// incremental build after a pull or an edit does not repeat), for every run's record.

namespace vantage {

/// `git describe --always --dirty` of the source tree at build time ("unknown" outside git).
const char* gitDescribe();

}  // namespace vantage
