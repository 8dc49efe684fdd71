vantage_add_plugin(scorer entropy SOURCES entropy.cpp)
