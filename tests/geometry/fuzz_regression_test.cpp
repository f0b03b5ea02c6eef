// Replays the table-cache inputs the fuzzer found crashes with (tests/data/regressions/
// table_cache/), through the same harness code as fuzz_table_cache (checksum fixed up; the
// committed files already carry a valid checksum). Each must be rejected with an InputError.
#include <gtest/gtest.h>

#include <filesystem>
#include <typeinfo>
#include <string>

#include "../../fuzz/fuzz_table_cache_input.hpp"
#include "../../fuzz/fuzz_xit_input.hpp"
#include "test_support.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

fs::path table_cache_regressions() {
  const char* src = std::getenv("TVIV_SOURCE_DIR");
  return fs::path(src ? src : ".") / "tests" / "data" / "regressions" / "table_cache";
}

void expect_input_error(const fs::path& input) {
  SCOPED_TRACE(input.string());
  try {
    fuzz::feed_table_cache(test::read_text(input));
    ADD_FAILURE() << "accepted; a committed crash input is malformed and must be rejected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("input.tvlc"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << typeid(e).name() << ": " << e.what();
  }
}

// 300 bytes claiming 2^60 entries for a 61-vertex "cube" isosurface table: the reader reserved
// the claimed count before checking it against the bytes left (allocation-size-too-big under
// ASan; std::length_error or bad_alloc in a plain build).
TEST(FuzzRegressions, TableCacheHugeEntryCount) {
  expect_input_error(table_cache_regressions() / "huge-entry-count.tvlc");
}

TEST(FuzzRegressions, EveryCommittedTableCacheInputIsACleanInputError) {
  ASSERT_TRUE(fs::is_directory(table_cache_regressions()));
  for (const auto& input : fs::directory_iterator(table_cache_regressions()))
    expect_input_error(input.path());
}

// .xit inputs (tests/data/regressions/xit/), through fuzz_xit's harness. huge-simplex-count.xit:
// an entry announcing 2^63 - 1 simplices; the reader multiplied the count by S + 1 before
// comparing it with the numbers present (signed overflow, UBSan; a plain build happened to
// reject it). Each must be an InputError naming the file.
TEST(FuzzRegressions, EveryCommittedXitInputIsACleanInputError) {
  const fs::path dir = table_cache_regressions().parent_path() / "xit";
  ASSERT_TRUE(fs::is_directory(dir));
  int replayed = 0;
  for (const auto& input : fs::directory_iterator(dir)) {
    SCOPED_TRACE(input.path().string());
    try {
      fuzz::feed_xit(test::read_text(input.path()));
      ADD_FAILURE() << "accepted; a committed crash input is malformed and must be rejected";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("input.xit"), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << typeid(e).name() << ": " << e.what();
    }
    ++replayed;
  }
  EXPECT_GT(replayed, 0);
}

}  // namespace
}  // namespace tviv
