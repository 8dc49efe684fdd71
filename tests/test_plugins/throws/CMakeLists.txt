vantage_add_plugin(scorer test_throws SOURCES throws.cpp OUTPUT_DIR ${TEST_PLUGIN_ROOT}/throws NO_INSTALL)
vantage_add_plugin(modeler test_modeler_throws SOURCES modeler_throws.cpp OUTPUT_DIR ${TEST_PLUGIN_ROOT}/throws
                   NO_INSTALL)
vantage_add_plugin(scorer test_scorer_throws_later SOURCES scorer_throws_later.cpp
                   OUTPUT_DIR ${TEST_PLUGIN_ROOT}/throws NO_INSTALL)
vantage_add_plugin(collision_checker test_collision_throws SOURCES collision_throws.cpp
                   OUTPUT_DIR ${TEST_PLUGIN_ROOT}/throws NO_INSTALL)
