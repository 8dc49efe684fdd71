# Initializers written in Python (plugins/CMakeLists.txt: built where pybind11 and Debian's
# Python are found).
vantage_add_python_plugin(initializer python python_initializer.cpp)
