set(VANTAGE_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_PREFIX}/${VANTAGE_PLUGIN_SUBDIR})
configure_file(include/vantage/version.hpp.in ${PROJECT_BINARY_DIR}/generated/vantage/version.hpp @ONLY)

add_library(vantage_core SHARED
  src/camera_model.cpp
  src/capture_log.cpp
  src/config.cpp
  src/distance_transform.cpp
  src/evaluation.cpp
  src/geometry.cpp
  src/io.cpp
  src/mission/evaluate.cpp
  src/mission/mission.cpp
  src/mission/outputs.cpp
  src/mission/roles.cpp
  src/mission/step.cpp
  src/mission/world.cpp
  src/nearest_points.cpp
  src/parameters.cpp
  src/plugin.cpp
  src/plugin_factory.cpp
  src/process_memory.cpp
  src/progress.cpp
  src/registry.cpp
  src/status.cpp
  src/view_ray_caster.cpp
  src/yaml_file.cpp
  src/world_model.cpp
  src/sim/depth_camera.cpp
  src/sim/mesh.cpp
  src/sim/scene.cpp)
# The git describe every run records, found at every build: taken when CMake configured, an
# incremental build after a pull or an edit recorded a stale one.
set(VANTAGE_BUILD_INFO ${PROJECT_BINARY_DIR}/generated/build_info.cpp)
set(VANTAGE_BUILD_INFO_ARGS -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/src/build_info.cpp.in
  -DOUT=${VANTAGE_BUILD_INFO} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${VANTAGE_BUILD_INFO_ARGS})  # so that it exists before the first build
add_custom_target(vantage_build_info COMMAND ${CMAKE_COMMAND} ${VANTAGE_BUILD_INFO_ARGS}
  BYPRODUCTS ${VANTAGE_BUILD_INFO} VERBATIM)
target_sources(vantage_core PRIVATE ${VANTAGE_BUILD_INFO})
add_dependencies(vantage_core vantage_build_info)
add_library(vantage::core ALIAS vantage_core)
set_target_properties(vantage_core PROPERTIES OUTPUT_NAME vantage_core EXPORT_NAME core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(vantage_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(vantage_core PRIVATE ${VANTAGE_WARNINGS})
target_link_libraries(vantage_core
  PUBLIC Eigen3::Eigen octomap octomath yaml-cpp Boost::headers Boost::filesystem spdlog::spdlog Threads::Threads
  PRIVATE embree assimp::assimp nlohmann_json::nlohmann_json nanoflann::nanoflann ${CMAKE_DL_LIBS})
# OctoMap's exported targets carry no include directory.
target_include_directories(vantage_core SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})

add_executable(vantage cli/main.cpp)
target_compile_options(vantage PRIVATE ${VANTAGE_WARNINGS})
target_link_libraries(vantage PRIVATE vantage_core vantage_experiments CLI11::CLI11 nlohmann_json::nlohmann_json)

install(TARGETS vantage_core vantage EXPORT vantageTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/vantage DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/generated/vantage/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vantage)
