# OMPL 1.5.2 exports only OMPL_INCLUDE_DIRS / OMPL_LIBRARIES (no target); included as SYSTEM.
find_package(ompl REQUIRED)
vantage_add_plugin(path_planner ompl SOURCES ompl_planner.cpp LIBRARIES ${OMPL_LIBRARIES})
target_include_directories(vantage_path_planner_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
