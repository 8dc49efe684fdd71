# The ROS 1 executor and `vantage ros-sim` (docs/real-uav.md). Built when Debian's ROS packages
# are found (VANTAGE_ROS=AUTO); VANTAGE_ROS=ON makes their absence an error, OFF skips them.
set(VANTAGE_ROS AUTO CACHE STRING "Build the ROS executor: AUTO (when found), ON, OFF")
set_property(CACHE VANTAGE_ROS PROPERTY STRINGS AUTO ON OFF)
if(VANTAGE_ROS STREQUAL "OFF")
  return()
endif()
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(VANTAGE_ROS_PC IMPORTED_TARGET roscpp tf2_ros sensor_msgs geometry_msgs)
endif()
# rosbag's pkg-config file names pluginlib, whose Debian package has none: link it directly.
find_library(VANTAGE_ROSBAG_LIB rosbag)
find_library(VANTAGE_ROSBAG_STORAGE_LIB rosbag_storage)
if(NOT VANTAGE_ROS_PC_FOUND OR NOT VANTAGE_ROSBAG_LIB OR NOT VANTAGE_ROSBAG_STORAGE_LIB)
  if(VANTAGE_ROS STREQUAL "ON")
    message(FATAL_ERROR "VANTAGE_ROS=ON but ROS 1 was not found (scripts/debian-packages.txt lists its packages)")
  endif()
  message(STATUS "ROS 1 not found: the ros executor and vantage ros-sim are not built")
  return()
endif()
message(STATUS "ROS 1 found (roscpp ${VANTAGE_ROS_PC_roscpp_VERSION}): building the ros executor and vantage ros-sim")
set(VANTAGE_WITH_ROS ON CACHE INTERNAL "the ros executor is built")

# Debian's rosbag/bag.h includes pluginlib, packaged in ROS 2's layout (one folder per package
# under /usr/include): name those folders.
set(VANTAGE_ROSBAG_INCLUDES "")
foreach(hdr pluginlib/class_loader.hpp class_loader/multi_library_class_loader.hpp rcpputils/shared_library.hpp
            rcutils/logging_macros.h ament_index_cpp/get_package_prefix.hpp)
  string(MAKE_C_IDENTIFIER ${hdr} var)
  get_filename_component(pkg ${hdr} DIRECTORY)
  find_path(VANTAGE_INC_${var} ${hdr} PATH_SUFFIXES ${pkg})
  if(VANTAGE_INC_${var})
    list(APPEND VANTAGE_ROSBAG_INCLUDES ${VANTAGE_INC_${var}})
  endif()
endforeach()

vantage_add_plugin(executor ros SOURCES ros_executor.cpp
  LIBRARIES PkgConfig::VANTAGE_ROS_PC ${VANTAGE_ROSBAG_LIB} ${VANTAGE_ROSBAG_STORAGE_LIB})
target_include_directories(vantage_executor_ros SYSTEM PRIVATE ${VANTAGE_ROSBAG_INCLUDES})

# A program of its own, so that `vantage` itself links no ROS library; `vantage ros-sim` runs it.
add_executable(vantage-ros-sim ros_sim.cpp)
target_link_libraries(vantage-ros-sim PRIVATE vantage_core CLI11::CLI11 PkgConfig::VANTAGE_ROS_PC)
target_compile_options(vantage-ros-sim PRIVATE ${VANTAGE_WARNINGS})
set_target_properties(vantage-ros-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS vantage-ros-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
