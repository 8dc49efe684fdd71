vantage_add_plugin(initializer view_sphere SOURCES view_sphere.cpp)
