vantage_add_plugin(scorer area_factor SOURCES area_factor.cpp)
