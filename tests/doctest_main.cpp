// The one translation unit that compiles doctest's runner (it takes seconds: keep it alone).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
