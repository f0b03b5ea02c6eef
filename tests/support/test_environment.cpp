// Linked into every test program: makes TVIV_BIN, TVIV_SOURCE_DIR and TVIV_DATA_DIR available
// through the environment even when ctest did not pass them (gtest_discover_tests flattens a
// list-valued ENVIRONMENT property to its first entry). Values already in the environment win,
// so `TVIV_DATA_DIR=... ctest` still overrides the configured folder.
#include <cstdlib>

namespace {

const bool environment_ready = [] {
  ::setenv("TVIV_BIN", TVIV_TEST_BIN, 0);
  ::setenv("TVIV_SOURCE_DIR", TVIV_TEST_SOURCE_DIR, 0);
  ::setenv("TVIV_DATA_DIR", TVIV_TEST_DATA_DIR, 0);
  return true;
}();

}  // namespace
