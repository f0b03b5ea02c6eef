// PieceCollectionWriter (io_vtk.hpp): pieces written as they come, indexed by one .pvd only when
// finished; an unfinished writer leaves nothing; a folder that is not a previous run's pieces is
// never replaced.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/io_vtk.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

// A one-tetrahedron dataset whose point array carries `k` (to tell the pieces apart).
Dataset piece(double k) {
  TetrahedralGrid g;
  g.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, k + 1}};
  g.tets = {{0, 1, 2, 3}};
  Dataset d;
  d.grid = g;
  d.point_arrays.push_back({"t", 1, {k, k, k, k}});
  return d;
}

std::size_t entries_in(const fs::path& folder) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++n;
  return n;
}

TEST(PieceCollection, FinishedCollectionIndexesEveryPieceAsAPart) {
  const test::TempDir tmp;
  {
    PieceCollectionWriter w(tmp / "out.pvd");
    for (int k = 0; k < 3; ++k) w.add(piece(k));
    EXPECT_FALSE(fs::exists(tmp / "out.pvd"));  // nothing indexed before finish
    w.finish();
  }
  const std::string pvd = test::read_text(tmp / "out.pvd");
  for (int k = 0; k < 3; ++k) {
    const std::string file = "out/piece_0000" + std::to_string(k) + ".vtu";
    EXPECT_NE(pvd.find("part=\"" + std::to_string(k) + "\" file=\"" + file + "\""), std::string::npos)
        << pvd;
    const Dataset back = read_dataset((tmp / file).string());
    ASSERT_EQ(back.point_arrays.size(), 1u);
    EXPECT_EQ(back.point_arrays[0].values[0], double(k));
  }
  EXPECT_EQ(entries_in(tmp.path()), 2u);  // out.pvd and out/, no temporary
  EXPECT_EQ(entries_in(tmp / "out"), 3u);
}

TEST(PieceCollection, UnfinishedCollectionLeavesNothing) {
  const test::TempDir tmp;
  {
    PieceCollectionWriter w(tmp / "out.pvd");
    w.add(piece(0));
    w.add(piece(1));
  }  // an error in a later pair: destroyed unfinished
  EXPECT_EQ(entries_in(tmp.path()), 0u);
}

TEST(PieceCollection, ARerunReplacesThePreviousPiecesOnly) {
  const test::TempDir tmp;
  {
    PieceCollectionWriter w(tmp / "out.pvd");
    for (int k = 0; k < 5; ++k) w.add(piece(k));
    w.finish();
  }
  {
    PieceCollectionWriter w(tmp / "out.pvd");
    for (int k = 0; k < 2; ++k) w.add(piece(10 + k));
    w.finish();
  }
  EXPECT_EQ(entries_in(tmp / "out"), 2u);  // no stale pieces 2..4 from the longer run
  EXPECT_EQ(read_dataset((tmp / "out/piece_00001.vtu").string()).point_arrays[0].values[0], 11.0);
}

TEST(PieceCollection, AFolderThatIsNotPiecesIsRefusedBeforeAnyWork) {
  const test::TempDir tmp;
  fs::create_directories(tmp / "out");
  test::write_text(tmp / "out" / "notes.txt", "mine");
  EXPECT_THROW(PieceCollectionWriter(tmp / "out.pvd"), InputError);
  EXPECT_EQ(test::read_text(tmp / "out" / "notes.txt"), "mine");
  EXPECT_EQ(entries_in(tmp.path()), 1u);
  EXPECT_THROW(PieceCollectionWriter(tmp / "out.vtu"), InputError);  // not a .pvd
  EXPECT_THROW(PieceCollectionWriter(tmp / "no" / "such" / "out.pvd"), InputError);
}

}  // namespace
}  // namespace tviv
