# Two libraries that both define scorer 'test_constant'.
vantage_add_plugin(scorer test_constant_copy SOURCES ../good/good.cpp OUTPUT_DIR ${TEST_PLUGIN_ROOT}/duplicate NO_INSTALL)
vantage_add_plugin(scorer test_constant_again SOURCES ../good/good.cpp OUTPUT_DIR ${TEST_PLUGIN_ROOT}/duplicate NO_INSTALL)
