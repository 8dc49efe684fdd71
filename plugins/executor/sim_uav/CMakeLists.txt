vantage_add_plugin(executor sim_uav SOURCES sim_uav.cpp)
