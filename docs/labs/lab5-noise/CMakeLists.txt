# Lab 5 builds out of tree against an installed Vantage:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where Vantage is installed>
#   cmake --build build
#   vantage lab check 5 --dir build        (or: ctest --test-dir build --output-on-failure)
cmake_minimum_required(VERSION 3.16)
project(vantage_lab5 LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(vantage 0.2 REQUIRED)
vantage_add_plugin(modeler lab_fuse SOURCES lab_fuse.cpp OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins NO_INSTALL)
enable_testing()
add_test(NAME lab5.check COMMAND vantage::vantage --log-level warn lab check 5 --dir ${CMAKE_BINARY_DIR})
