#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

int main(int argc, char** argv) {
  doctest::Context context;
#ifdef GRL_REQUIRE_ALL_TESTS
  // A test case marked doctest::skip() is neither listed (so ctest never registers it) nor
  // run; under GRL_REQUIRE_ALL_TESTS (the presets) it is listed and run like any other.
  context.setOption("no-skip", true);
#endif
  context.applyCommandLine(argc, argv);
  return context.run();
}
