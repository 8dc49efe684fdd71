# Experiment tooling, outside the core: sweeps (plan, database, runner, SLURM), reports and the
# benchmarks. The `vantage` command links it.
add_library(vantage_experiments SHARED
  src/bench.cpp
  src/report.cpp
  src/slurm.cpp
  src/sweep_database.cpp
  src/sweep_plan.cpp
  src/sweep_runner.cpp)
add_library(vantage::experiments ALIAS vantage_experiments)
set_target_properties(vantage_experiments PROPERTIES OUTPUT_NAME vantage_experiments EXPORT_NAME experiments
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(vantage_experiments PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(vantage_experiments PRIVATE ${VANTAGE_WARNINGS})
target_link_libraries(vantage_experiments PUBLIC vantage_core
  PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 spdlog::spdlog)

# The report's plotting script, found next to the executable (../share/vantage).
configure_file(plot_report.py ${PROJECT_BINARY_DIR}/share/vantage/plot_report.py COPYONLY)
install(FILES plot_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/vantage)
install(TARGETS vantage_experiments EXPORT vantageTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/vantage/experiments DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vantage FILES_MATCHING PATTERN "*.hpp")

add_subdirectory(benchmarks)
