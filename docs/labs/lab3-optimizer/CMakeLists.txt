# Lab 3 builds out of tree against an installed Vantage:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where Vantage is installed>
#   cmake --build build
#   vantage lab check 3 --dir build        (or: ctest --test-dir build --output-on-failure)
cmake_minimum_required(VERSION 3.16)
project(vantage_lab3 LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(vantage 0.2 REQUIRED)
vantage_add_plugin(optimizer lab_compass_search SOURCES lab_compass_search.cpp OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins NO_INSTALL)
enable_testing()
add_test(NAME lab3.check COMMAND vantage::vantage --log-level warn lab check 3 --dir ${CMAKE_BINARY_DIR})
