vantage_add_plugin(scorer robust SOURCES robust.cpp)
