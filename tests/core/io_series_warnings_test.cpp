// What a reader guessed while opening a series is said once per series (TimeSeries::warnings):
// CSV paths found by their file name beside the CSV (the shared viscous-fingers data.csv keeps
// its "run01/" paths), and the readers' per-file warnings, said once for all steps alike.
// Before, the by-name lookup was silent and the step files' warnings were dropped.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "tviv/core/io.hpp"

namespace tviv::test {
namespace {

namespace fs = std::filesystem;

void write_step(const fs::path& file, double shift) {
  Dataset d;
  d.grid = RegularGrid{{3, 3, 3}, {0, 0, 0}, {1, 1, 1}};
  DataArray f{"f", 1, {}};
  for (int n = 0; n < 27; ++n) f.values.push_back(n + shift);
  d.point_arrays = {f};
  write_dataset(file, d);
}

int count(const std::vector<std::string>& lines, const std::string& part) {
  int n = 0;
  for (const auto& l : lines) n += l.find(part) != std::string::npos;
  return n;
}

TEST(SeriesWarnings, CsvPathsFoundByNameBesideTheCsvAreOneWarning) {
  TempDir dir;
  for (int k = 0; k < 3; ++k) write_step(dir / ("s" + std::to_string(k) + ".vti"), k);
  fs::create_directories(dir / "here");
  fs::rename(dir / "s2.vti", dir / "here" / "s2.vti");
  // Two listed under a folder that does not exist (found by name), one where it is listed.
  write_text(dir / "data.csv", "Time,FILE\n1,run01/s0.vti\n2,run01/s1.vti\n3,here/s2.vti\n");
  const TimeSeries series = open_series({(dir / "data.csv").string()});
  ASSERT_EQ(series.step_count(), 3u);
  ASSERT_EQ(series.warnings().size(), 1u);
  const std::string& w = series.warnings()[0];
  EXPECT_NE(w.find("data.csv"), std::string::npos) << w;
  EXPECT_NE(w.find("2 of 3"), std::string::npos) << w;
  EXPECT_NE(w.find("run01/s0.vti -> " + (dir / "s0.vti").string()), std::string::npos) << w;
  EXPECT_EQ(w.find('\n'), std::string::npos);
  // Kept by a slice (render and --steps take one).
  EXPECT_EQ(series.slice(1, 2).warnings(), series.warnings());
}

TEST(SeriesWarnings, NoWarningWhenEveryPathIsWhereListed) {
  TempDir dir;
  for (int k = 0; k < 2; ++k) write_step(dir / ("s" + std::to_string(k) + ".vti"), k);
  write_text(dir / "data.csv", "Time,FILE\n1,s0.vti\n2,s1.vti\n");
  EXPECT_TRUE(open_series({(dir / "data.csv").string()}).warnings().empty());
}

// A .vti whose WholeExtent is larger than its one Piece: the reader reads the Piece and warns.
// Every step is such a file; the warning is said once, with the number of other steps.
TEST(SeriesWarnings, AStepReaderWarningIsSaidOnceForAllStepsAlike) {
  TempDir dir;
  std::vector<std::string> files;
  for (int k = 0; k < 4; ++k) {
    const fs::path f = dir / ("s" + std::to_string(k) + ".vti");
    write_step(f, k);
    std::string text = read_text(f);
    const std::string from = "WholeExtent=\"0 2 0 2 0 2\"";
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, from.size(), "WholeExtent=\"0 2 0 2 0 3\"");
    write_text(f, text);
    files.push_back(f.string());
  }
  const TimeSeries series = open_series(files);
  ASSERT_EQ(series.warnings().size(), 1u) << ::testing::PrintToString(series.warnings());
  const std::string& w = series.warnings()[0];
  EXPECT_EQ(w.rfind(files[0] + ": ", 0), 0u) << w;
  EXPECT_NE(w.find("WholeExtent 0 2 0 2 0 3"), std::string::npos) << w;
  EXPECT_NE(w.find("and in 3 more steps"), std::string::npos) << w;
  EXPECT_EQ(count(series.warnings(), "WholeExtent"), 1);
}

}  // namespace
}  // namespace tviv::test
