# NLopt's C++ package config (nlopt_cxx, target NLopt::nlopt_cxx): some algorithms fail with the
# plain C library. Debian installs it beside the C one, under cmake/nlopt_cxx.
find_path(VANTAGE_NLOPT_CXX_DIR NLoptConfig.cmake
  PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx lib/cmake/nlopt_cxx share/cmake/nlopt_cxx)
find_package(NLopt REQUIRED CONFIG PATHS ${VANTAGE_NLOPT_CXX_DIR} NO_DEFAULT_PATH)
vantage_add_plugin(optimizer nlopt SOURCES nlopt_optimizer.cpp LIBRARIES NLopt::nlopt_cxx)
