# An out-of-tree plugin project built against an INSTALLED Vantage (find_package), as a user's
# lab would build theirs. The plugin is the one of docs/writing-a-plugin.md.
cmake_minimum_required(VERSION 3.16)
project(vantage_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(vantage 0.2 REQUIRED)
vantage_add_plugin(scorer unknown_count SOURCES unknown_count.cpp OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
