// A shared library in a plugin folder that exports no Vantage plugin.
extern "C" int vantage_test_not_a_plugin() { return 42; }
