// A shared library without the plugin entry point: loading it must fail
// with a clear message (tests/tools/cli_test.sh, case plugin).
extern "C" int some_other_function(void) { return 42; }
