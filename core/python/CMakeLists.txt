# `import vantage`: the compiled half (vantage._core, pybind11) and the package around it, for
# Debian's python3 (the one the python scorer embeds). Built with the python scorer
# (VANTAGE_PYTHON). In the build tree the package is build/python/vantage (PYTHONPATH=build/python);
# installed, <prefix>/lib/python3.X/dist-packages/vantage, where Debian's python3 looks for
# /usr/local (prefix /usr: lib/python3/dist-packages).
if(NOT VANTAGE_WITH_PYTHON)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
set(_pkg ${PROJECT_BINARY_DIR}/python/vantage)
pybind11_add_module(vantage_python MODULE bindings.cpp)
target_link_libraries(vantage_python PRIVATE vantage_core vantage_experiments yaml-cpp spdlog::spdlog)
target_compile_options(vantage_python PRIVATE ${VANTAGE_WARNINGS})
set_target_properties(vantage_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${_pkg})
configure_file(vantage/__init__.py ${_pkg}/__init__.py COPYONLY)

if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(VANTAGE_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "where the vantage package is installed")
else()
  set(VANTAGE_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
      CACHE STRING "where the vantage package is installed (relative to the prefix)")
endif()
file(RELATIVE_PATH _to_lib ${CMAKE_INSTALL_PREFIX}/${VANTAGE_PYTHON_INSTALL_DIR}/vantage
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(vantage_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_to_lib}")
install(TARGETS vantage_python LIBRARY DESTINATION ${VANTAGE_PYTHON_INSTALL_DIR}/vantage)
install(FILES vantage/__init__.py DESTINATION ${VANTAGE_PYTHON_INSTALL_DIR}/vantage)
