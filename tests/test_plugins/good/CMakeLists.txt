vantage_add_plugin(scorer test_constant SOURCES good.cpp OUTPUT_DIR ${TEST_PLUGIN_ROOT}/good NO_INSTALL)
