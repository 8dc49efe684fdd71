vantage_add_plugin(optimizer hill_climb SOURCES hill_climb.cpp)
