vantage_add_plugin(executor replay SOURCES replay.cpp)
