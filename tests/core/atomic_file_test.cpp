#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, WritesWholeFile) {
  test::TempDir dir;
  write_file_atomically(dir / "a.txt", [](std::ostream& os) { os << "hello"; });
  EXPECT_EQ(test::read_text(dir / "a.txt"), "hello");
}

TEST(AtomicFile, FailureLeavesNoFileAndNoTemporary) {
  test::TempDir dir;
  test::write_text(dir / "keep.txt", "old");
  EXPECT_THROW(write_file_atomically(dir / "keep.txt",
                                     [](std::ostream& os) {
                                       os << "partial";
                                       throw std::runtime_error("writer failed");
                                     }),
               std::runtime_error);
  EXPECT_EQ(test::read_text(dir / "keep.txt"), "old");
  EXPECT_THROW(write_file_atomically(dir / "new.txt",
                                     [](std::ostream&) { throw std::runtime_error("x"); }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "new.txt"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);  // only keep.txt: no temporary left behind
}

TEST(AtomicFile, MissingFolderIsAnInputErrorNamingTheFile) {
  test::TempDir dir;
  try {
    write_file_atomically(dir / "no/such/folder/out.vti", [](std::ostream& os) { os << "x"; });
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("out.vti"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tviv
