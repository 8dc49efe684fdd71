cmake_minimum_required(VERSION 3.16)
# C is needed as soon as anything links pcl_io/pcl_surface: VTK drags in MPI::MPI_C.
project(vantage VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests and benchmarks only when Vantage is the top-level project (as fmt/CLI11 do).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(VANTAGE_TOP_LEVEL ON)
else()
  set(VANTAGE_TOP_LEVEL OFF)
endif()
option(VANTAGE_BUILD_TESTS "Build the test suite" ${VANTAGE_TOP_LEVEL})

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# Plugins live beside the libraries in lib/vantage/plugins, in the build tree and once installed.
set(VANTAGE_PLUGIN_SUBDIR ${CMAKE_INSTALL_LIBDIR}/vantage/plugins)
set(VANTAGE_BUILD_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/vantage/plugins)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

set(VANTAGE_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# Sanitizers for the whole build, e.g. -DVANTAGE_SANITIZE=address,undefined (scripts/sanitize, CI).
set(VANTAGE_SANITIZE "" CACHE STRING "comma-separated -fsanitize= list for every target (empty: none)")
if(VANTAGE_SANITIZE)
  add_compile_options(-fsanitize=${VANTAGE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${VANTAGE_SANITIZE})
  if(VANTAGE_SANITIZE MATCHES "address")
    # Eigen stops trusting malloc's alignment under ASan and switches to its own aligned
    # allocator, while Debian's PCL and OctoMap (not instrumented) keep malloc: memory one side
    # allocates the other would free wrongly. The same definition on both sides: malloc's.
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()
# The instruction set every target is built for. "auto": x86-64-v2 (SSE4.2, POPCNT; every x86
# CPU since about 2009) where the compiler takes it and the machine building runs it, else the
# compiler's default. It makes floor() and the like single instructions: 7 % off the view sweep
# with the same numbers, since its vectors are the baseline's 128 bits (Eigen sums in the same
# order) and it has no FMA to contract products into (docs/performance.md, "Eleventh pass").
# Build for a machine other than this one with e.g. -DVANTAGE_ARCH=x86-64; "" leaves -march out.
set(VANTAGE_ARCH "auto" CACHE STRING "-march for every target: auto, a level (x86-64, x86-64-v2), or empty")
if(VANTAGE_ARCH STREQUAL "auto")
  set(VANTAGE_ARCH "")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v2")
    check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"sse4.2\") && __builtin_cpu_supports(\"popcnt\") && __builtin_cpu_supports(\"ssse3\") ? 0 : 1; }"
                          VANTAGE_RUNS_X86_64_V2)
    unset(CMAKE_REQUIRED_FLAGS)
    if(VANTAGE_RUNS_X86_64_V2)
      set(VANTAGE_ARCH "x86-64-v2")
    endif()
  endif()
endif()
if(VANTAGE_ARCH)
  add_compile_options(-march=${VANTAGE_ARCH})
  message(STATUS "Vantage: built for -march=${VANTAGE_ARCH} (VANTAGE_ARCH)")
else()
  message(STATUS "Vantage: built for the compiler's default instruction set (VANTAGE_ARCH)")
endif()
# libFuzzer targets (tests/fuzz), with clang: -DVANTAGE_FUZZ=ON.
option(VANTAGE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)

add_subdirectory(core)
include(VantagePlugin)
add_subdirectory(plugins)
add_subdirectory(experiments)
add_subdirectory(core/python)

if(VANTAGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# find_package(vantage) for out-of-tree plugins.
include(CMakePackageConfigHelpers)
install(EXPORT vantageTargets NAMESPACE vantage:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
configure_package_config_file(cmake/vantageConfig.cmake.in ${PROJECT_BINARY_DIR}/vantageConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vantageConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vantageConfig.cmake ${PROJECT_BINARY_DIR}/vantageConfigVersion.cmake
  cmake/VantagePlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)

# The teaching labs' folders (pages, starter code, configs), for students to copy (docs/labs/).
install(DIRECTORY docs/labs DESTINATION ${CMAKE_INSTALL_DATADIR}/vantage)
