// A shared library that is not a tabv component: it has no tabv_component_v1 symbol.
extern "C" int tabv_test_not_a_component() { return 42; }
