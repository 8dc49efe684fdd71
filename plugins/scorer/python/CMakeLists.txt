# Scorers written in Python (numpy), run by an interpreter embedded with pybind11 (see
# plugins/CMakeLists.txt: built where pybind11 and Debian's Python are found).
vantage_add_python_plugin(scorer python python_scorer.cpp)
