find_package(fcl REQUIRED)  # Debian's FCL is built with OctoMap support (fcl/geometry/octree/octree.h)
vantage_add_plugin(collision_checker fcl SOURCES fcl_checker.cpp LIBRARIES fcl)
