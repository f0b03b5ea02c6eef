// Messages found wrong in earlier sessions: `tviv info` showed nothing of what a reader changed
// or skipped (Dataset::warnings), and writing a series into a missing folder named the first
// step file (x_0000.vti) instead of the .pvd the user typed, and a series failing part way left
// the step files already written.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "test_support.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;
using test::run_tviv;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// A legacy unstructured grid with one tetrahedron and one triangle: the reader keeps the
// tetrahedron and skips the triangle (cells of dimension below 3), with a warning.
const char* const kTetAndTriangle =
    "# vtk DataFile Version 3.0\nwarnings\nASCII\nDATASET UNSTRUCTURED_GRID\n"
    "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 9\n4 0 1 2 3\n3 0 1 2\n"
    "CELL_TYPES 2\n10\n5\nPOINT_DATA 4\nSCALARS f float 1\nLOOKUP_TABLE default\n0 1 2 3\n";

TEST(CliMessages, InfoPrintsTheReadersWarnings) {
  test::TempDir dir;
  test::write_text(dir / "mixed.vtk", kTetAndTriangle);
  const auto r = run_tviv("info " + quoted(dir / "mixed.vtk"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("mixed.vtk: warning: skipped 1 cells of dimension below 3"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("1 cells"), std::string::npos) << "the tetrahedron is kept: " << r.out;

  const auto j = run_tviv("info --json --quiet " + quoted(dir / "mixed.vtk"));
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_TRUE(j.err.empty()) << "--quiet: the warnings are in the JSON: " << j.err;
  const auto parsed = nlohmann::json::parse(j.out);
  ASSERT_EQ(parsed["warnings"].size(), 1u) << j.out;
  EXPECT_NE(parsed["warnings"][0].get<std::string>().find("VTK_TRIANGLE"), std::string::npos) << j.out;
}

TEST(CliMessages, InfoOnAFileWithoutWarningsPrintsNone) {
  test::TempDir dir;
  std::string clean = kTetAndTriangle;
  clean.replace(clean.find("CELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10\n5\n"),
                std::string("CELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10\n5\n").size(),
                "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n");
  test::write_text(dir / "tet.vtk", clean);
  const auto r = run_tviv("info --json " + quoted(dir / "tet.vtk"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["warnings"].empty()) << r.out;
}

TEST(CliMessages, SeriesIntoAMissingFolderNamesThePvd) {
  test::TempDir dir;
  const auto r = run_tviv("synth ramp -o " + quoted(dir / "no" / "such" / "x.pvd"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("no/such/x.pvd: output folder"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("_0000"), std::string::npos) << "names a step file: " << r.err;
}

TEST(CliMessages, ASeriesFailingPartWayLeavesNoStepFile) {
  test::TempDir in, out;
  const std::string head = "# vtk DataFile Version 3.0\ns\nASCII\nDATASET STRUCTURED_POINTS\n"
                           "DIMENSIONS 2 2 2\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\n"
                           "SCALARS f float 1\nLOOKUP_TABLE default\n";
  test::write_text(in / "a.vtk", head + "0 1 2 3 4 5 6 7\n");
  test::write_text(in / "b.vtk", head + "0 1 2 3 4 5 6 7\n");
  test::write_text(in / "c.vtk", head + "0 1 nan 3 4 5 6 7\n");
  test::write_text(in / "s.csv", "Time,FILE\n0,a.vtk\n1,b.vtk\n2,c.vtk\n");
  const auto r = run_tviv("convert " + quoted(in / "s.csv") + " " + quoted(out / "x.pvd"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("c.vtk"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(out.path())) << "steps 0 and 1 were left behind";
  // And the same series without the NaN is written whole (the removal is for failures only).
  test::write_text(in / "c.vtk", head + "0 1 2 3 4 5 6 7\n");
  const auto ok = run_tviv("convert " + quoted(in / "s.csv") + " " + quoted(out / "x.pvd"));
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  for (const char* f : {"x.pvd", "x_0000.vti", "x_0001.vti", "x_0002.vti"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

}  // namespace
}  // namespace tviv
