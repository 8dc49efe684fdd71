vantage_add_plugin(scorer gaussian SOURCES gaussian.cpp)
