# Experiment tooling, outside the core: sweeps (plan, database, runner, SLURM), reports and the
# benchmarks. The `vantage` command links it.
add_library(vantage_experiments SHARED
  src/bench.cpp
  src/labs.cpp
  src/report.cpp
  src/slurm.cpp
  src/sweep_database.cpp
  src/sweep_plan.cpp
  src/sweep_runner.cpp
  src/viewer.cpp)
add_library(vantage::experiments ALIAS vantage_experiments)
set_target_properties(vantage_experiments PROPERTIES OUTPUT_NAME vantage_experiments EXPORT_NAME experiments
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(vantage_experiments PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(vantage_experiments PRIVATE ${VANTAGE_WARNINGS})
target_link_libraries(vantage_experiments PUBLIC vantage_core
  PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 spdlog::spdlog)
# The live viewer's HTTP server: Debian's cpp-httplib is a compiled library, so its header must
# see the same feature flags as the build (pkg-config has them).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(vantage_experiments PRIVATE PkgConfig::HTTPLIB)

# The benchmarks' second peer (src/vdb_peer.cpp): OpenVDB 10 from Debian, which ships no CMake
# config of its own; its headers need Imath's and TBB's. A module of its own, which `vantage bench`
# loads on first use (makeVdbPeer): OpenVDB takes about 0.1 s to load, and every `vantage run` of
# a sweep paid it while linked. Its headers stay in this one translation unit (~30 s to compile).
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED)
find_library(OPENVDB_LIBRARY openvdb REQUIRED)
find_package(Imath CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
add_library(vantage_vdb_peer MODULE src/vdb_peer.cpp)
# Default visibility, not the plugins' hidden one: with hidden inlines the module's copy of a
# tree type's once-flag (OpenVDB's inline statics) parted from the library's name it guards, and
# openvdb::initialize() crashed.
set_target_properties(vantage_vdb_peer PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/vantage)
target_compile_options(vantage_vdb_peer PRIVATE ${VANTAGE_WARNINGS})
target_include_directories(vantage_vdb_peer SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR})
target_link_libraries(vantage_vdb_peer PRIVATE vantage_core ${OPENVDB_LIBRARY} Imath::Imath TBB::tbb)
add_dependencies(vantage_experiments vantage_vdb_peer)  # whatever builds the benchmarks builds their peer
install(TARGETS vantage_vdb_peer LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/vantage)

# The report's plotting script, found next to the executable (../share/vantage).
configure_file(plot_report.py ${PROJECT_BINARY_DIR}/share/vantage/plot_report.py COPYONLY)
install(FILES plot_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/vantage)

# The viewer's page and three.js (`vantage view`), found the same way. three.js comes from the npm
# registry, its version and sha256 pinned; fetched once into the build tree.
set(VANTAGE_THREE_VERSION 0.160.0)
set(VANTAGE_THREE_SHA256 1ee2f935c4f555814b388e87b5ef78a44856bd2e9d0feb88643a6e193fb42856)
set(_viewer ${PROJECT_BINARY_DIR}/share/vantage/viewer)
configure_file(viewer/view.html ${_viewer}/view.html COPYONLY)
configure_file(viewer/report.html ${_viewer}/report.html COPYONLY)
set(_three ${PROJECT_BINARY_DIR}/_deps/three-${VANTAGE_THREE_VERSION})
if(NOT EXISTS ${_three}/package/build/three.module.min.js)
  file(DOWNLOAD https://registry.npmjs.org/three/-/three-${VANTAGE_THREE_VERSION}.tgz ${_three}.tgz
       EXPECTED_HASH SHA256=${VANTAGE_THREE_SHA256} STATUS _three_status)
  list(GET _three_status 0 _three_code)
  if(_three_code EQUAL 0)
    file(ARCHIVE_EXTRACT INPUT ${_three}.tgz DESTINATION ${_three}
         PATTERNS package/build/three.module.min.js package/examples/jsm/controls/OrbitControls.js package/LICENSE)
  else()
    message(WARNING "three.js ${VANTAGE_THREE_VERSION} could not be fetched (${_three_status}): vantage view will say so")
  endif()
endif()
if(EXISTS ${_three}/package/build/three.module.min.js)
  configure_file(${_three}/package/build/three.module.min.js ${_viewer}/three.module.min.js COPYONLY)
  configure_file(${_three}/package/examples/jsm/controls/OrbitControls.js ${_viewer}/OrbitControls.js COPYONLY)
  configure_file(${_three}/package/LICENSE ${_viewer}/three-LICENSE COPYONLY)
  install(FILES ${_viewer}/three.module.min.js ${_viewer}/OrbitControls.js ${_viewer}/three-LICENSE
          DESTINATION ${CMAKE_INSTALL_DATADIR}/vantage/viewer)
endif()
install(FILES viewer/view.html viewer/report.html DESTINATION ${CMAKE_INSTALL_DATADIR}/vantage/viewer)
install(TARGETS vantage_experiments EXPORT vantageTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/vantage/experiments DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vantage FILES_MATCHING PATTERN "*.hpp")

add_subdirectory(benchmarks)
