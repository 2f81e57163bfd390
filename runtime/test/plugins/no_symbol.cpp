// A shared library that is not a tabv component: it has no tabv_component_v1 symbol. The loader
// must refuse it from its file, before loading it: its constructor (which marks the process
// environment) must not run.
#include <cstdlib>

extern "C" int tabv_test_not_a_component() { return 42; }

__attribute__((constructor)) static void mark_loaded() { setenv("TABV_TEST_NO_SYMBOL_LOADED", "1", 1); }
