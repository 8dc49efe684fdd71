vantage_add_plugin(initializer circular SOURCES circular.cpp)
