// Replays the inputs the fuzzers found crashes with (tests/data/regressions/<target>/, each a
// minimized fuzz input made from project-written seeds), through the same harness code as the
// fuzz targets (fuzz/fuzz_inputs.hpp). Each must now be rejected with one InputError: no crash,
// no other exception type, no huge allocation. The table-cache inputs are replayed by
// tests/geometry/fuzz_regression_test.cpp (they need tviv_geometry).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <typeinfo>
#include <string>
#include <vector>

#include "../../fuzz/fuzz_inputs.hpp"
#include "test_support.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

fs::path regressions_dir() {
  const char* src = std::getenv("TVIV_SOURCE_DIR");
  return fs::path(src ? src : ".") / "tests" / "data" / "regressions";
}

// The committed inputs this test must replay (a regression lost from tests/data/regressions, or
// left unreplayed because its folder stopped matching a target, fails), and the folders replayed
// by other tests: table_cache and xit by tests/geometry/fuzz_regression_test.cpp (they need
// tviv_geometry), scene by tests/render/scene_test.cpp (tviv_render). A new folder must be added
// to one of the two lists.
const std::set<std::string> kCoreRegressions = {
    "nrrd/nan-dimension.nrrd", "nrrd/nan-size.nrrd", "vtk/huge-integer.vtk",
    "vts/huge-extent.vts"};
const std::set<std::string> kReplayedElsewhere = {"scene", "table_cache", "xit"};

// Every committed input of a core target, replayed. An exception other than InputError fails
// the test with its message; a memory error aborts the test binary (the sanitizer build shows it).
TEST(FuzzRegressions, EveryCommittedCoreInputIsACleanInputError) {
  const fs::path root = regressions_dir();
  ASSERT_TRUE(fs::is_directory(root)) << root << " missing (TVIV_SOURCE_DIR unset?)";
  std::set<std::string> replayed;
  for (const auto& dir : fs::directory_iterator(root)) {
    if (!dir.is_directory()) continue;
    const std::string target = dir.path().filename().string();
    for (const auto& input : fs::directory_iterator(dir.path())) {
      const std::string bytes = test::read_text(input.path());
      SCOPED_TRACE(input.path().string());
      try {
        if (!fuzz::feed(target, bytes)) {  // not a core target
          EXPECT_TRUE(kReplayedElsewhere.count(target))
              << "folder " << target << " is replayed by no test";
          break;
        }
        ADD_FAILURE() << "accepted; a committed crash input is malformed and must be rejected";
      } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not an InputError: " << typeid(e).name() << ": " << e.what();
      }
      replayed.insert(target + "/" + input.path().filename().string());
    }
  }
  RecordProperty("replayed", int(replayed.size()));
  EXPECT_GT(replayed.size(), 0u);
  EXPECT_EQ(replayed, kCoreRegressions);
}

}  // namespace
}  // namespace tviv
