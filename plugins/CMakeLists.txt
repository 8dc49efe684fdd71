# Plugins written in Python (the python scorer and initializer): Debian's python3 (not a python3
# earlier on PATH, e.g. pyenv's: its numpy is the one the user's module imports) embedded with
# pybind11. VANTAGE_PYTHON: AUTO builds them when pybind11 and Python are found.
set(VANTAGE_PYTHON AUTO CACHE STRING "Build the plugins written in Python and import vantage: AUTO, ON, OFF")
set_property(CACHE VANTAGE_PYTHON PROPERTY STRINGS AUTO ON OFF)
set(VANTAGE_WITH_PYTHON OFF CACHE INTERNAL "the Python plugins and module are built")
if(NOT VANTAGE_PYTHON STREQUAL "OFF")
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the python plugins embed")
  find_package(Python3 COMPONENTS Interpreter Development.Embed QUIET)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    message(STATUS "Python ${Python3_VERSION} (${Python3_EXECUTABLE}) with pybind11 ${pybind11_VERSION}: building the python plugins")
    set(VANTAGE_WITH_PYTHON ON CACHE INTERNAL "the Python plugins and module are built")
    # Extension modules (numpy) look up Python's C API in the global namespace, which a library
    # loaded with RTLD_LOCAL does not join: the plugins reopen libpython globally, by this name.
    get_target_property(_libpython Python3::Python IMPORTED_LOCATION)
    if(NOT _libpython)
      set(_libpython ${Python3_LIBRARIES})
    endif()
    get_filename_component(VANTAGE_LIBPYTHON ${_libpython} REALPATH)
  elseif(VANTAGE_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "VANTAGE_PYTHON=ON but pybind11 or Python 3 was not found (scripts/debian-packages.txt)")
  else()
    message(STATUS "pybind11 or Python 3 not found: the python plugins and import vantage are not built")
  endif()
endif()

# vantage_add_python_plugin(role name source): a plugin embedding Python (common/python_host.hpp).
function(vantage_add_python_plugin role name source)
  if(NOT VANTAGE_WITH_PYTHON)
    return()
  endif()
  vantage_add_plugin(${role} ${name} SOURCES ${source} LIBRARIES pybind11::embed ${CMAKE_DL_LIBS})
  target_include_directories(vantage_${role}_${name} PRIVATE ${PROJECT_SOURCE_DIR}/plugins/common)
  target_compile_definitions(vantage_${role}_${name} PRIVATE VANTAGE_LIBPYTHON="${VANTAGE_LIBPYTHON}")
endfunction()

# One folder per role, one sub-folder per plugin (STYLE.md §1).
foreach(role initializer scorer optimizer path_planner collision_checker executor modeler)
  file(GLOB plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/${role}/*)
  foreach(dir ${plugin_dirs})
    if(EXISTS ${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endforeach()
