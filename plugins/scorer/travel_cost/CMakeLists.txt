vantage_add_plugin(scorer travel_cost SOURCES travel_cost.cpp)
