#include "file_param.hpp"

TABV_REGISTER_COMPONENT(tabv::test::FileParam, "tabv::test::FileParam")
