# One folder per role, one sub-folder per plugin (STYLE.md §1).
foreach(role initializer scorer optimizer path_planner collision_checker executor modeler)
  file(GLOB plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/${role}/*)
  foreach(dir ${plugin_dirs})
    if(EXISTS ${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endforeach()
