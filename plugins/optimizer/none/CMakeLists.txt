vantage_add_plugin(optimizer none SOURCES none.cpp)
