find_package(GTest REQUIRED)
include(GoogleTest)

# Test plugins, each in a folder of its own so the registry can be pointed at one case.
set(TEST_PLUGIN_ROOT ${PROJECT_BINARY_DIR}/tests/plugins)
foreach(case good duplicate throws wrong_abi)
  add_subdirectory(test_plugins/${case})
endforeach()
# A library in the plugin folder that exports no plugin.
add_library(vantage_test_nosymbol MODULE test_plugins/nosymbol/nosymbol.cpp)
set_target_properties(vantage_test_nosymbol PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${TEST_PLUGIN_ROOT}/nosymbol)

# A plugin exported under the wrong role must not compile (the export macro's static_assert).
# Headers only, no link to vantage_core: building this target must never rebuild (and relink,
# under running tests) the libraries the other tests load.
add_library(vantage_test_wrong_role OBJECT EXCLUDE_FROM_ALL test_plugins/wrong_role/wrong_role.cpp)
target_include_directories(vantage_test_wrong_role PRIVATE
  $<TARGET_PROPERTY:vantage_core,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(vantage_test_wrong_role PRIVATE
  $<TARGET_PROPERTY:vantage_core,INTERFACE_COMPILE_DEFINITIONS>)
target_compile_features(vantage_test_wrong_role PRIVATE cxx_std_17)
add_test(NAME plugin.ExportedUnderTheWrongRoleDoesNotCompile
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target vantage_test_wrong_role)
set_tests_properties(plugin.ExportedUnderTheWrongRoleDoesNotCompile PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "NotAnOptimizer does not derive from vantage::Optimizer, the role it is exported as")

add_library(vantage_test_support STATIC support/test_support.cpp)
target_link_libraries(vantage_test_support PUBLIC vantage_core GTest::gtest)
target_include_directories(vantage_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(vantage_test_support PUBLIC
  VANTAGE_TEST_PLUGIN_DIR="${VANTAGE_BUILD_PLUGIN_DIR}"
  VANTAGE_TEST_PLUGIN_ROOT="${TEST_PLUGIN_ROOT}"
  VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VANTAGE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/core/data"
  VANTAGE_CLI="$<TARGET_FILE:vantage>")
target_compile_options(vantage_test_support PUBLIC ${VANTAGE_WARNINGS})

# vantage_test(<name> LABEL <unit|integration|slow> SOURCES ...)
function(vantage_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE vantage_test_support GTest::gtest_main)
  # Plugins must be built before a test loads them.
  add_dependencies(${name} vantage vantage_test_nosymbol)
  get_property(plugins GLOBAL PROPERTY VANTAGE_PLUGIN_TARGETS)
  if(plugins)
    add_dependencies(${name} ${plugins})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

vantage_test(test_core_unit LABEL unit SOURCES
  core/test_parameters.cpp core/test_camera.cpp core/test_target.cpp core/test_world_model.cpp
  core/test_occupancy_grid.cpp core/test_io.cpp core/test_scene.cpp core/test_view_ray_caster.cpp
  core/test_process_memory.cpp core/test_nearest_points.cpp)
target_link_libraries(test_core_unit PRIVATE nanoflann::nanoflann)  # the k-d tree NearestPoints is checked against
vantage_test(test_config LABEL unit SOURCES core/test_config.cpp)
vantage_test(test_registry LABEL unit SOURCES core/test_registry.cpp)
vantage_test(test_thesis_plugins LABEL unit SOURCES
  plugins/initializer/test_circular.cpp plugins/scorer/test_gaussian.cpp plugins/optimizer/test_hill_climb.cpp
  plugins/optimizer/test_exhaustive_grid.cpp plugins/collision_checker/test_octomap_clearance.cpp
  plugins/path_planner/test_circular_waypoints.cpp plugins/executor/test_sim_uav.cpp
  plugins/scorer/test_information_gain.cpp plugins/test_alternatives.cpp)
vantage_test(test_conformance LABEL unit SOURCES conformance/test_conformance.cpp)
vantage_test(test_modeler LABEL integration SOURCES plugins/modeler/test_pose_icp.cpp)
vantage_test(test_missions LABEL integration SOURCES integration/test_missions.cpp)
vantage_test(test_cli LABEL integration SOURCES integration/test_cli.cpp)
vantage_test(test_bad_inputs LABEL integration SOURCES integration/test_bad_inputs.cpp)
vantage_test(test_bench LABEL integration SOURCES integration/test_bench.cpp)
vantage_test(test_viewer LABEL integration SOURCES integration/test_viewer.cpp)
vantage_test(test_sweep LABEL integration SOURCES integration/test_sweep.cpp)
target_link_libraries(test_sweep PRIVATE SQLite::SQLite3 vantage_experiments)

if(VANTAGE_WITH_ROS)
  # Each test starts its own rosmaster (python3-rosmaster) and vantage ros-sim.
  vantage_test(test_ros LABEL integration SOURCES plugins/executor/ros/test_ros.cpp)
  add_dependencies(test_ros vantage-ros-sim)
  target_link_libraries(test_ros PRIVATE nlohmann_json::nlohmann_json)
endif()

add_subdirectory(fuzz)

# Every README parameter table equals what the plugin declares.
add_test(NAME docs.ParameterTablesMatchSchemas COMMAND ${PROJECT_SOURCE_DIR}/scripts/gen-docs --check)
set_tests_properties(docs.ParameterTablesMatchSchemas PROPERTIES LABELS unit
  ENVIRONMENT "VANTAGE_CLI=$<TARGET_FILE:vantage>")

# find_package(vantage) works for out-of-tree plugins (tests/consumer, the tutorial's plugin).
add_test(NAME install.ConsumerPluginBuildsAgainstInstalledVantage
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.ConsumerPluginBuildsAgainstInstalledVantage PROPERTIES LABELS integration TIMEOUT 600)

add_executable(test_reproduction integration/test_reproduction.cpp)
target_link_libraries(test_reproduction PRIVATE vantage_test_support GTest::gtest_main)
add_dependencies(test_reproduction vantage)
get_property(_plugins GLOBAL PROPERTY VANTAGE_PLUGIN_TARGETS)
add_dependencies(test_reproduction ${_plugins})
gtest_discover_tests(test_reproduction PROPERTIES LABELS slow DISCOVERY_TIMEOUT 60)

# The teaching labs (docs/labs/): each starter builds out of tree and fails its checker with a
# helpful message; the instructors' solution (tests/labs/labN/) passes it.
foreach(_lab "1;lab1-first-scorer;Hint: 16 rays each cross 4 never-observed cells"
             "3;lab3-optimizer;Hint: start from the best initial view and poll"
             "4;lab4-path-planner;Hint: check the goal with isFree first"
             "5;lab5-noise;Hint: a point of the cloud is in the camera's frame")
  list(GET _lab 0 _n)
  list(GET _lab 1 _folder)
  list(GET _lab 2 _expected)
  add_test(NAME labs.Lab${_n}StarterFailsSolutionPasses
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/labs/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${_n} ${_folder} ${_expected})
  set_tests_properties(labs.Lab${_n}StarterFailsSolutionPasses PROPERTIES LABELS integration TIMEOUT 900)
endforeach()

# The python plugins (plugins/scorer/python, plugins/initializer/python), where pybind11 and
# Debian's Python were found.
if(VANTAGE_WITH_PYTHON)
  add_test(NAME labs.Lab1PythonStarterFailsSolutionPasses
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/labs/run_python.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(labs.Lab1PythonStarterFailsSolutionPasses PROPERTIES LABELS integration TIMEOUT 900)
  vantage_test(test_python_scorer LABEL unit SOURCES plugins/scorer/python/test_python_scorer.cpp)
  target_link_libraries(test_python_scorer PRIVATE nlohmann_json::nlohmann_json)
  vantage_test(test_python_initializer LABEL unit SOURCES plugins/initializer/python/test_python_initializer.cpp)
endif()
add_test(NAME labs.Lab2ExperimentGradedFromTheStudentsOwnSweep
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/labs/run_experiment.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(labs.Lab2ExperimentGradedFromTheStudentsOwnSweep PROPERTIES LABELS integration TIMEOUT 900)

# `import vantage` (core/python), with Debian's python3; integration: it flies missions.
if(TARGET vantage_python)
  add_test(NAME python.VantageModule
    COMMAND /usr/bin/python3 -m unittest -v test_vantage_module
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/core/python)
  set_tests_properties(python.VantageModule PROPERTIES LABELS integration TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VANTAGE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
