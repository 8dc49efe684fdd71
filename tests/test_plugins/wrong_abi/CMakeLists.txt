vantage_add_plugin(scorer test_wrong_abi SOURCES wrong_abi.cpp OUTPUT_DIR ${TEST_PLUGIN_ROOT}/wrong_abi NO_INSTALL)
